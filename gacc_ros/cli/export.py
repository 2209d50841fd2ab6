"""`gacc export RUN_DIR [--robot i] [--out FILE]`: write a deployable weights file.

RUN_DIR is an evolution run directory holding best_team.json (gacc_ros.io.weights), or a
team weights file itself. With --robot, one robot's controller is written (for
robot_controller on a real robot, docs/deploy.md); without it, the whole team.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from gacc_ros.errors import WeightsError
from gacc_ros.evolution.rundir import BEST_TEAM
from gacc_ros.io import weights as wio
from gacc_ros.params import MAX_TEAM
from gacc_ros.cli._args import add_force, check_replacing, integer
from gacc_ros.validation.files import check_out_file

# Fields load() adds from the file header; save_* writes them again itself.
_HEADER_FIELDS = ("kind", "format_version", "gacc_ros_version", "network")


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("export", help="export an evolved team or one robot's controller as a weights file",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir", metavar="RUN_DIR", help=f"run directory (holding {BEST_TEAM}) or a team weights file")
    p.add_argument("--robot", type=integer(0, MAX_TEAM - 1), default=None, metavar="I", help="export only robot I's controller (0-based)")
    p.add_argument("--out", type=Path, default=None, metavar="FILE",
                   help="output file (default: RUN_DIR/robot_I.json, or RUN_DIR/team.json without --robot)")
    add_force(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    source = Path(args.run_dir)
    team_file = source / BEST_TEAM if source.is_dir() else source
    if source.is_dir() and not team_file.exists():
        raise WeightsError(f"{source}: run directory has no {BEST_TEAM}")
    folder = source if source.is_dir() else source.parent
    weights, meta = wio.load(team_file, robot=args.robot)
    if meta["kind"] != "team":
        raise WeightsError(f"{team_file}: is a single controller, not a team; nothing to export")
    out = args.out or (folder / "team.json" if args.robot is None else folder / f"robot_{args.robot}.json")
    check_out_file(out, "--out", (".json",))
    check_replacing([out], args.force)
    for key in _HEADER_FIELDS:
        meta.pop(key, None)
    meta["source"] = str(team_file)
    if args.robot is None:
        wio.save_team(out, weights, meta)
        print(f"wrote team of {weights.shape[0]} robots to {out}")
    else:
        wio.save_controller(out, weights, meta)
        print(f"wrote robot {args.robot}'s controller to {out}")
    return 0
