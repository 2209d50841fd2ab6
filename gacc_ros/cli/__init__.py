"""The `gacc` command line. Each module in this package adds one subcommand.

A module defines ``register(subparsers)``, which adds its parser and sets ``func`` to a
callable taking the parsed arguments and returning an exit code, and may set ``on_interrupt``,
a callable taking them that says, after Ctrl-C, how to continue (one clause, or None). Modules are found by name,
so adding a subcommand never edits this file.

Bad input (a GaccError, or an argument argparse refuses) is one line on stderr and exit
status 2, and so is an OS fault on a write (a full disk, a file-size limit, a read-only or
forbidden folder), naming the file. Anything else is a bug: its traceback goes to a log file (GACC_LOG_DIR, else the
temp folder) and stderr gets one line with its path, exit status 1.
"""

from __future__ import annotations

import argparse
import datetime as dt
import importlib
import os
import pkgutil
import sys
import tempfile
import traceback
from pathlib import Path

from gacc_ros import __version__
from gacc_ros.errors import GaccError, WriteError
from gacc_ros.io.atomic import FAULTS, write_error
from gacc_ros.cli._args import OneLineParser


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="gacc", description="Evolve, run and inspect GACC robot teams.")
    parser.add_argument("--version", action="version", version=f"gacc_ros {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        if hasattr(module, "register"):
            module.register(sub)
    return parser


def crash_log(command: str) -> Path:
    """Write the current exception's traceback to a new log file; return its path."""
    folder = Path(os.environ.get("GACC_LOG_DIR") or tempfile.gettempdir())
    stamp = dt.datetime.now(dt.timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    text = f"gacc_ros {__version__}: gacc {' '.join(sys.argv[1:])}\n{traceback.format_exc()}"
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(prefix=f"gacc-{command}-{stamp}-", suffix=".log", dir=folder)
    except OSError:
        fd, name = tempfile.mkstemp(prefix=f"gacc-{command}-{stamp}-", suffix=".log")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    return Path(name)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or an argument refused in one line
        return int(exc.code or 0)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        code = int(args.func(args) or 0)
        sys.stdout.flush()  # here, so that a reader gone early is the BrokenPipeError below
        return code
    except GaccError as exc:
        print(f"gacc {args.command}: error: {' '.join(str(first_fault(exc)).split())}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into `head` and the like: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # so the exit's flush cannot fail again
        return 0
    except OSError as exc:
        if exc.errno not in FAULTS:  # not the system refusing a file: a bug, below
            return internal_error(args.command, exc)
        print(f"gacc {args.command}: error: {os_fault(exc, getattr(args, 'out', None))}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        hint = getattr(args, "on_interrupt", None)
        tail = hint(args) if hint is not None else None
        print(f"gacc {args.command}: interrupted" + (f"; {tail}" if tail else ""), file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001 - the last resort: a bug, never a bare traceback
        return internal_error(args.command, exc)


def internal_error(command: str, exc: BaseException) -> int:
    log = crash_log(command)
    print(f"gacc {command}: internal error: {type(exc).__name__}: {' '.join(str(exc).split())[:200]} "
          f"(traceback in {log})", file=sys.stderr)
    return 1


def first_fault(exc: GaccError) -> GaccError:
    """The first WriteError of the chain that led to exc: closing a bag after a full disk
    stopped a checkpoint may fail too, and the first file is the one to name."""
    first, seen = exc, exc.__context__
    while seen is not None:
        if isinstance(seen, WriteError):
            first = seen
        seen = seen.__context__
    return first


def os_fault(exc: OSError, out) -> str:
    """One line for an OS fault raised where no writer named its file (a library writing in
    place): the file if the error has it, else the command's output."""
    where = exc.filename or (f"--out {out}" if out is not None else "an output file")
    return ' '.join(str(write_error(where, exc)).split())


if __name__ == "__main__":
    sys.exit(main())
