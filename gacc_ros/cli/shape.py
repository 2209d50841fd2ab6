"""`gacc shape --out DIR`: the shaping phase (section 4.2): CONE on shape-1 .. shape-7 in
order, each task starting from the previous task's fittest controller. Writes
DIR/shaped_controller.json, which `gacc evolve --shaped` takes (4.4).

As strict as `gacc evolve`: DIR/shaping.json keeps the seed and parameters of the first
session; `--resume` continues the run in DIR with them (a --seed or parameter flag that
contradicts them, or a task checkpoint that does not match them, is refused), and a folder
that holds a shaping run is never started afresh without --force, which deletes that run's
files (task folders, shaped controller, shaping.json) and nothing else.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

from gacc_ros import params as P
from gacc_ros.cli import _args as A
from gacc_ros.cli.evolve import add_param_flags, given_params, params_from_args
from gacc_ros.errors import ConfigError
from gacc_ros.evolution.rundir import SHAPING as RECORD
from gacc_ros.validation.files import check_out_dir, read_text

FORMAT_VERSION = 1


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("shape", help="run the shaping phase (4.2) and write the shaped controller",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="shaping directory")
    p.add_argument("--seed", type=A.seed, default=None, metavar="S", help="shaping seed [0]")
    p.add_argument("--workers", type=A.workers, default=1, metavar="W")
    p.add_argument("--params", default=None, metavar="FILE", help="YAML parameter file")
    p.add_argument("--resume", action="store_true", help="continue the shaping run in --out")
    p.add_argument("--force", action="store_true", help="replace the shaping run that --out DIR already holds")
    p.add_argument("--quiet", action="store_true")
    add_param_flags(p)
    p.set_defaults(func=run, generations=None, on_interrupt=interrupted)


def interrupted(args: argparse.Namespace) -> str | None:
    """After Ctrl-C: the command that continues the shaping run."""
    return f"continue with: gacc shape --out {args.out} --resume" if (args.out / RECORD).exists() else None


def run(args: argparse.Namespace) -> int:
    from gacc_ros.evolution.shaping import SHAPED_FILENAME, run_shaping, shaping_params, task_folders, tasks_of
    from gacc_ros.io.atomic import write_atomic

    check_out_dir(args.out)
    held = _held(args.out)
    if args.resume:
        if args.force:
            raise ConfigError("--force replaces a shaping run; it cannot be combined with --resume")
        if not held:
            raise ConfigError(f"--resume: {args.out} holds no shaping run to continue")
        seed, params = _check_resume(args)
        if _complete(args.out, params, seed):
            print(f"the shaping run in {args.out} is already complete (all {len(task_folders(args.out, params, seed))} tasks); "
                  f"nothing was run; shaped controller: {args.out / SHAPED_FILENAME}")
            return 0
    else:
        if held and not args.force:
            raise ConfigError(f"--out {args.out}: holds a shaping run ({', '.join(p.name for p in held)}); "
                              f"continue it with --resume or replace it with --force")
        seed, params = args.seed or 0, params_from_args(args)
        P.check_size(shaping_params(params), 2, "command line")  # shape-1 has the most robots
        for path in held:
            shutil.rmtree(path) if path.is_dir() else path.unlink()
        write_atomic(args.out / RECORD, json.dumps({"format_version": FORMAT_VERSION, "seed": seed,
                                                    "params": params}, indent=1) + "\n")
    if not args.quiet:
        tasks = tasks_of(params)
        print(f"gacc shape: CONE on {len(tasks)} shaping tasks ({tasks[0]} .. {tasks[-1]}), "
              f"{shaping_params(params)['shaping_generations']} generations each, "
              f"{params['shaping_restarts']} restart(s), seed {seed}, into {args.out}"
              + (" (resumed)" if args.resume else ""), file=sys.stderr, flush=True)
    run_shaping(args.out, params, seed, workers=args.workers, resume=args.resume, progress=not args.quiet)
    print(f"shaped controller: {args.out / SHAPED_FILENAME}")
    return 0


def _complete(out: Path, params: dict, seed: int) -> bool:
    """Whether every task of every restart has run its generations and the shaped controller is written."""
    from gacc_ros.evolution.rundir import RunDir
    from gacc_ros.evolution.shaping import SHAPED_FILENAME, shaping_params, task_folders

    if not (out / SHAPED_FILENAME).exists():
        return False
    want = shaping_params(params)["shaping_generations"]
    for sub, _, _ in task_folders(out, params, seed):
        if not RunDir(sub).checkpoint.exists() or RunDir(sub).record().done < want:
            return False
    return True


def _held(out: Path) -> list[Path]:
    """The files of a shaping run in `out` (what --force deletes): any task folder, restart
    folder and record a run of any settings writes."""
    from gacc_ros.evolution.shaping import SHAPED_FILENAME, TASKS, task_dir

    tasks = [task_dir(out, k, task) for k, task in enumerate(TASKS)]
    paths = [out / RECORD, *tasks, *sorted(out.glob("restart[0-9]*")), out / SHAPED_FILENAME]
    return [p for p in paths if p.exists() or p.is_symlink()]


def _record(out: Path) -> tuple[int, dict] | None:
    """(seed, parameters) of shaping.json, checked; None if a run of an older version lacks it."""
    path = out / RECORD
    if not path.exists():
        return None
    try:
        doc = json.loads(read_text(path, "shaping record"))
    except ValueError:
        raise ConfigError(f"{path}: not valid JSON") from None
    if not isinstance(doc, dict) or set(doc) != {"format_version", "seed", "params"}:
        raise ConfigError(f"{path}: not a shaping record (format_version, seed, params)")
    if doc["format_version"] != FORMAT_VERSION or isinstance(doc["format_version"], bool):
        raise ConfigError(f"{path}: format_version {doc['format_version']!r}, this gacc_ros reads {FORMAT_VERSION}")
    seed = doc["seed"]
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= P.MAX_SEED:
        raise ConfigError(f"{path}: 'seed' must be a whole number in [0, {P.MAX_SEED}], got {seed!r}")
    if not isinstance(doc["params"], dict):
        raise ConfigError(f"{path}: 'params' must be a mapping")
    return seed, P.recorded(doc["params"], f"{path}: stored parameters")


def _check_resume(args) -> tuple[int, dict]:
    """The seed and parameters to continue with; refused where the flags or a task's checkpoint
    contradict the run in --out."""
    where = f"--resume (the shaping run in {args.out})"
    stored = _record(args.out)
    if stored is None:  # no record: the flags must say what the checkpoints hold
        seed, params = args.seed or 0, params_from_args(args)
    else:
        seed, params = stored
        if args.seed is not None and args.seed != seed:
            raise ConfigError(f"--seed {args.seed} contradicts {where}: it has seed {seed}")
        for key, value in given_params(args).items():
            if value != params[key]:
                raise ConfigError(f"parameter '{key}' = {value} contradicts {where}: it has {params[key]}")
    from gacc_ros.evolution.rundir import RunDir
    from gacc_ros.evolution.shaping import task_folders, task_robots, task_spec

    for sub, task, task_seed in task_folders(args.out, params, seed):
        if RunDir(sub).checkpoint.exists():
            RunDir(sub).record().compatible_with(task_spec(params, task, task_robots(task), task_seed))
    return seed, params
