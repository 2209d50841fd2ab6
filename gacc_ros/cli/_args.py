"""Command-line values: argparse types that refuse what is not exactly a number in range.

`integer(low, high)` and `real(low, high)` are argparse `type=` callables: "4.7", "1e3",
"true", "nan", "inf" and out-of-range values are refused by argparse itself, before any work,
as `gacc CMD: error: argument --flag: ...`. OneLineParser prints that single line (and a
pointer to --help) instead of the usage block.
"""

from __future__ import annotations

import argparse
import difflib
import math
import re
import sys
from typing import Callable

from gacc_ros import params as P


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit status 2.

    An unknown flag is reported by the subcommand it was given to, with the closest flag
    that subcommand has. A positional that `bag_after_list` made optional is taken from the
    end of the list flag that swallowed it (`--topics A B BAG`)."""

    trailing: tuple[str, str] | None = None  # (positional dest, list-flag dest)

    def error(self, message: str):
        print(f"{self.prog}: error: {' '.join(message.split())} (see {self.prog} --help)", file=sys.stderr)
        raise SystemExit(2)

    def parse_known_args(self, args=None, namespace=None):
        namespace, extras = super().parse_known_args(args, namespace)
        if self.trailing is not None:
            dest, listed = self.trailing
            values = getattr(namespace, listed, None)
            if getattr(namespace, dest, None) is None:
                if not values or len(values) < 2:
                    self.error(f"the following arguments are required: {dest}")
                setattr(namespace, dest, values.pop())
        return namespace, extras

    def parse_args(self, args=None, namespace=None):
        namespace, extras = self.parse_known_args(args, namespace)
        if extras:
            sub = self._chosen_subparser(namespace)
            (sub or self).error(f"unrecognized arguments: {' '.join(extras)}{(sub or self).suggest(extras)}")
        return namespace

    def _chosen_subparser(self, namespace):
        for action in self._subparsers._group_actions if self._subparsers else ():
            chosen = getattr(namespace, action.dest, None)
            if isinstance(action, argparse._SubParsersAction) and chosen in action.choices:
                return action.choices[chosen]
        return None

    def suggest(self, extras: list[str]) -> str:
        """'; did you mean --generations?' for the first unknown flag that is close to a known one."""
        known = [o for a in self._actions if a.help is not argparse.SUPPRESS for o in a.option_strings]
        for word in extras:
            if word.startswith("-"):
                close = difflib.get_close_matches(word.split("=")[0], known, n=1, cutoff=0.6)
                if close:
                    return f"; did you mean {close[0]}?"
        return ""


def bag_after_list(parser: OneLineParser, dest: str, listed: str) -> None:
    """Let the positional `dest` (added with nargs='?') follow the nargs='+' flag `listed`."""
    parser.trailing = (dest, listed)


def _bounds(low, high) -> str:
    if high is None:
        return f">= {low}"
    return f"in [{low}, {high}]"


def integer(low: int | None = None, high: int | Callable[[], int] | None = None, name: str = "whole number"):
    """A base-10 integer (no sign tricks beyond '-', no float spelling) in [low, high]."""
    def convert(text: str) -> int:
        if not re.fullmatch(r"-?[0-9]{1,25}", text.strip()):
            raise argparse.ArgumentTypeError(f"must be a {name}, got {text!r}")
        value = int(text)
        hi = high() if callable(high) else high
        if (low is not None and value < low) or (hi is not None and value > hi):
            raise argparse.ArgumentTypeError(f"{value} must be {_bounds(low if low is not None else -math.inf, hi)}")
        return value

    convert.__name__ = "int"
    return convert


def real(low: float | None = None, high: float | None = None, open_low: bool = False):
    """A finite decimal number in [low, high] ((low, high] with open_low)."""
    def convert(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
        if low is not None and (value < low or (open_low and value == low)):
            raise argparse.ArgumentTypeError(f"{value:g} must be {'>' if open_low else '>='} {low:g}")
        if high is not None and value > high:
            raise argparse.ArgumentTypeError(f"{value:g} must be <= {high:g}")
        return value

    convert.__name__ = "float"
    return convert


def param(key: str):
    """The type of a params.SPECS flag: exact kind, finite, within the spec's range."""
    spec = P.SPECS[key]
    check = integer(int(spec.low), int(spec.high)) if spec.kind is int else real(spec.low, spec.high)

    def convert(text: str):
        try:
            return check(str(P.named(key, text)))
        except argparse.ArgumentTypeError as exc:
            raise argparse.ArgumentTypeError(f"{exc} ({key}: {spec.doc})") from None

    convert.__name__ = check.__name__
    return convert


# What the columns of an evolution's progress line mean (gacc demo prints it above them).
PROGRESS = ("progress: gen G/total; best, mean: the fittest and the mean team's blocks placed per epoch; "
            "GST, SST: CONE's genotype and specialization similarity thresholds (2.3; '-' without them); "
            "inter, intra: children bred between and within populations; s/gen; ETA")

# The method registry's names (gacc_ros.evolution.registry.names(), which tests/test_startup.py
# compares with this), here so that building the parser does not compile the kernels.
METHODS = ("cone", "mesp", "ccga", "cone-1", "cone-2", "cone-3")

# The flags every subcommand shares, with their documented maxima (docs/limits.md).
team = integer(1, P.MAX_TEAM)
workers = integer(1, P.max_workers)
lifetimes = integer(1, P.MAX_LIFETIMES)
seed = integer(0, P.MAX_SEED)
generations = integer(1, int(P.SPECS["generations"].high))


def check_batch(team_size: int, lifetimes: int, flag: str) -> None:
    """One command evaluates at most params.MAX_GENOTYPES robot-lifetimes at once (its memory)."""
    from gacc_ros.errors import ConfigError

    if team_size * lifetimes > P.MAX_GENOTYPES:
        raise ConfigError(f"{flag} {lifetimes}: {lifetimes} lifetimes x {team_size} robots = "
                          f"{lifetimes * team_size} robot-lifetimes, more than the limit of {P.MAX_GENOTYPES}")


def add_renamed(parser, flag: str, *older: str, **kwargs) -> None:
    """`flag`, shown in --help, and its older spellings: they still parse into the same dest,
    so no earlier command breaks, but --help and the close-match hint show only `flag`."""
    action = parser.add_argument(flag, **kwargs)
    same = {k: v for k, v in kwargs.items() if k in ("type", "nargs", "metavar", "choices")}
    for name in older:
        parser.add_argument(name, dest=action.dest, default=argparse.SUPPRESS, help=argparse.SUPPRESS, **same)


def add_force(parser) -> None:
    parser.add_argument("--force", action="store_true", help="replace the outputs an earlier run of this command left")


def check_replacing(paths, force: bool, flag: str = "--out") -> None:
    """One rule for every command: outputs that exist are replaced only with --force."""
    from pathlib import Path

    from gacc_ros.errors import ConfigError

    held = [Path(p) for p in paths if Path(p).exists()]
    if held and not force:
        raise ConfigError(f"{flag} {held[0].parent}: holds earlier outputs ({', '.join(p.name for p in held)}); "
                          f"replace them with --force or choose another {flag}")


# ---------------------------------------------------------------- Table 1 flags

SKIP = {"generations"}  # a flag of its own in each command


def add_param_flags(parser: argparse.ArgumentParser) -> None:
    """One flag per params.SPECS entry, e.g. --mutation-prob; None means 'not given'."""
    group = parser.add_argument_group("parameters (Table 1; defaults in gacc_ros/params.py)")
    for key, spec in P.SPECS.items():
        if key in SKIP:
            continue
        flag = "--" + key.replace("_", "-")
        names = [flag, "--population"] if key == "genotypes_per_population" else [flag]
        group.add_argument(*names, dest=f"p_{key}", type=param(key), default=None, metavar=spec.kind.__name__.upper(),
                           help=f"{spec.doc} [{spec.default}; {spec.low}..{spec.high}]".replace("%", "%%"))


def _flag_params(args: argparse.Namespace) -> dict:
    overrides = {k[2:]: v for k, v in vars(args).items() if k.startswith("p_") and v is not None}
    if getattr(args, "generations", None) is not None:
        overrides["generations"] = args.generations
    return overrides


def given_params(args: argparse.Namespace) -> dict:
    """The parameters the command line sets: its flags and --params FILE (not the defaults)."""
    given = P.merge({}, P.load_section(args.params), str(args.params)) if args.params else {}
    return {**given, **_flag_params(args)}


def params_from_args(args: argparse.Namespace) -> dict:
    return P.load(args.params, **_flag_params(args))
