"""`gacc shape --out DIR`: the shaping phase (section 4.2): CONE on shape-1 .. shape-7 in
order, each task starting from the previous task's fittest controller. Writes
DIR/shaped_controller.json, which `gacc evolve --shaped` takes (4.4).

As strict as `gacc evolve`: DIR/shaping.json keeps the seed and parameters of the first
session; `--resume` continues the run in DIR with them (a --seed or parameter flag that
contradicts them, or a task checkpoint that does not match them, is refused;
evolution/shaping_dir.py), and a folder that holds a shaping run is never started afresh
without --force, which deletes that run's files (task folders, shaped controller,
shaping.json) and nothing else.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from gacc_ros.cli import _args as A
from gacc_ros.errors import ConfigError
from gacc_ros.evolution.rundir import SHAPED, SHAPING
from gacc_ros.validation.files import check_out_dir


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
    A.add_param_flags(p)
    p.set_defaults(func=run, generations=None, on_interrupt=interrupted)


def interrupted(args: argparse.Namespace) -> str | None:
    """After Ctrl-C: the command that continues the shaping run."""
    return f"continue with: gacc shape --out {args.out} --resume" if (args.out / SHAPING).exists() else None


def run(args: argparse.Namespace) -> int:
    from gacc_ros.evolution import shaping_dir
    from gacc_ros.evolution.shaping import run_shaping, shaping_params, task_folders, tasks_of

    check_out_dir(args.out)
    held = shaping_dir.held(args.out)
    if args.resume:
        if args.force:
            raise ConfigError("--force replaces a shaping run; it cannot be combined with --resume")
        if not held:
            raise ConfigError(f"--resume: {args.out} holds no shaping run to continue")
        seed, params = shaping_dir.resume_settings(args.out, args.seed, A.given_params(args),
                                                   lambda: A.params_from_args(args))
        if shaping_dir.complete(args.out, params, seed):
            print(f"the shaping run in {args.out} is already complete (all {len(task_folders(args.out, params, seed))} tasks); "
                  f"nothing was run; shaped controller: {args.out / SHAPED}")
            return 0
    else:
        if held and not args.force:
            raise ConfigError(f"--out {args.out}: holds a shaping run ({', '.join(p.name for p in held)}); "
                              f"continue it with --resume or replace it with --force")
        seed, params = args.seed or 0, A.params_from_args(args)
        shaping_dir.start_fresh(args.out, seed, params)
    if not args.quiet:
        tasks = tasks_of(params)
        print(f"gacc shape: CONE on {len(tasks)} shaping tasks ({tasks[0]} .. {tasks[-1]}), "
              f"{shaping_params(params)['shaping_generations']} generations each, "
              f"{params['shaping_restarts']} restart(s), seed {seed}, into {args.out}"
              + (" (resumed)" if args.resume else ""), file=sys.stderr, flush=True)
    run_shaping(args.out, params, seed, workers=args.workers, resume=args.resume, progress=not args.quiet)
    print(f"shaped controller: {args.out / SHAPED}")
    return 0
