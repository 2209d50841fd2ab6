"""`gacc experiment --config FILE`: the experiment grid (methods x environments x team sizes x
runs) as Ray tasks, each run evolved, tested (4.5) and lesioned (6.2); one tidy results.csv.

    gacc experiment --config config/experiment_tiny.yaml --out runs/tiny
    gacc experiment --config config/experiment_local.yaml --out runs/local --num-cpus 2
    gacc experiment --config grid.yaml --address ray://head:10001 --out /shared/runs/grid

Rerunning the same command resumes: finished runs are skipped, a killed run continues from its
checkpoint. The config format is in gacc_ros/experiment/grid.py and docs/experiments.md.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from gacc_ros.cli._args import integer
from gacc_ros.validation.files import check_out_dir


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("experiment", help="run an experiment grid on Ray (resumable)", description=__doc__,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", required=True, metavar="FILE", help="grid YAML (config/experiment_*.yaml)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="output folder [config 'out', else runs/<name>]")
    p.add_argument("--address", default=None, metavar="ADDR", help="an existing Ray cluster (default: a local instance)")
    p.add_argument("--num-cpus", type=integer(1, 4096), default=None, metavar="N", help="CPUs of the local Ray instance [all]")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from gacc_ros.experiment.grid import load_config, run_grid

    cfg = load_config(args.config)
    out = check_out_dir(args.out or Path(cfg.out or f"runs/{cfg.name}"))
    res = run_grid(cfg, out, address=args.address, num_cpus=args.num_cpus, quiet=args.quiet)
    print(f"{res['results']}: {res['ran']} runs ran, {res['skipped']} skipped (already done), "
          f"{len(res['failed'])} failed")
    for spec, why in res["failed"]:
        print(f"failed: {spec.key}: {why}")
    return 1 if res["failed"] or res["missing"] else 0
