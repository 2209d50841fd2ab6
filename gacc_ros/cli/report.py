"""`gacc report RESULTS --out DIR`: Figures 6-9, Table 6 beside the paper's, the significance
table and the specialization fractions of an experiment grid (sections 5, 6).

    gacc report runs/local/results.csv --out docs/results
    gacc report runs/local --out docs/results --bench benchmarks/out/experiment.json

RESULTS is a grid's results.csv (or the grid's folder). --bench adds the projected wall time of
the paper's full grid from benchmarks/bench_experiment.py's measurements.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from gacc_ros.cli import _args as A


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("report", help="figures, Table 6 and statistics of an experiment grid",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("results", type=Path, metavar="RESULTS", help="results.csv of gacc experiment (or its folder)")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="report folder")
    p.add_argument("--paper", type=Path, default=None, metavar="FILE", help="the paper's numbers [config/paper_table6.yaml]")
    p.add_argument("--bench", type=Path, default=None, metavar="FILE", help="benchmarks/out/experiment.json")
    A.add_force(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from gacc_ros.analysis.report.make import make_report
    from gacc_ros.errors import ConfigError

    from gacc_ros.validation.files import check_out_dir

    table = args.results / "results.csv" if args.results.is_dir() else args.results
    kept = args.results.is_dir() and (args.results / "runs").is_dir()  # a grid's kept results folder
    if not table.exists() and not kept:
        raise ConfigError(f"{args.results}: no results table ({table}); a report reads the results of "
                          "`gacc experiment`, e.g. `gacc experiment --config config/experiment_tiny.yaml "
                          "--out runs/tiny` (under a minute), then `gacc report runs/tiny --out DIR`")
    if args.bench is not None and not args.bench.exists():
        raise ConfigError(f"{args.bench}: no such benchmark file")
    check_out_dir(args.out)
    A.check_replacing([args.out / "report.md"], args.force)
    command = "gacc " + " ".join(shlex.quote(a) for a in sys.argv[1:]) if Path(sys.argv[0]).name == "gacc" else None
    path = make_report(args.results, args.out, args.paper, args.bench, command=command)
    print(f"report: {path}")
    return 0
