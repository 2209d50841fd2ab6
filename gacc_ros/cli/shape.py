"""`gacc shape --out DIR`: the shaping phase (section 4.2): CONE on shape-1 .. shape-7 in
order, each task starting from the previous task's fittest controller. Writes
DIR/shaped_controller.json, which `gacc evolve --shaped` takes (4.4)."""

from __future__ import annotations

import argparse
from pathlib import Path

from gacc_ros.cli.evolve import add_param_flags, params_from_args
from gacc_ros.cli import _args as A
from gacc_ros.validation.files import check_out_dir


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("shape", help="run the shaping phase (4.2) and write the shaped controller",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="shaping directory")
    p.add_argument("--seed", type=A.seed, default=0, metavar="S")
    p.add_argument("--workers", type=A.workers, default=1, metavar="W")
    p.add_argument("--params", default=None, metavar="FILE", help="YAML parameter file")
    p.add_argument("--resume", action="store_true", help="continue a killed shaping run in --out")
    p.add_argument("--quiet", action="store_true")
    add_param_flags(p)
    p.set_defaults(func=run, generations=None)


def run(args: argparse.Namespace) -> int:
    from gacc_ros.evolution.shaping import SHAPED_FILENAME, run_shaping

    params = params_from_args(args)
    check_out_dir(args.out)
    run_shaping(args.out, params, args.seed, workers=args.workers, resume=args.resume, progress=not args.quiet)
    print(f"shaped controller: {args.out / SHAPED_FILENAME}")
    return 0
