"""`gacc study --out DIR`: can specialization emerge in this world? (docs/interpretations.md
I-3b, I-9a, I-17). Writes DIR/world_study.md with its CSV/JSON and pictures:

    gacc study --out docs/results/world --weights runs/a_only/best_team.json \\
        --runs cone=runs/cone cone-1=runs/cone1 cone-2=runs/cone2 cone-3=runs/cone3

- reachability of the type B settings, random networks and mutants of --weights, both readings;
- the heuristic team's placements and refused attempts per environment, both rules;
- S and label distributions of random, hand-written and --weights/--runs teams, both readings;
- the CONE metric logs of --runs (GDM/SDM fractions, inter-population recombinations, GST, SST);
- the reference strategies (the 6.2 heuristic and the division of labour of 5.1 and 6.1 written
  in) per environment and team, as DIR/reference.csv and DIR/reference.md. On their own:

    gacc study --out docs/results/reference --reference-only --reference-envs 4 9 \\
        --reference-team-sizes 20 50 --reference-lifetimes 5
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from pathlib import Path

from gacc_ros.cli import _args as A
from gacc_ros.errors import ConfigError

METRICS = ("best", "mean", "gst", "sst", "inter", "sdm_similar", "gdm_similar")  # numbers or null in a log line


def register(subparsers) -> None:
    p = subparsers.add_parser("study", help="measure whether specialization can emerge (type reach, rule, S)",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, required=True, metavar="DIR")
    A.add_force(p)
    A.add_renamed(p, "--weights", "--team", dest="team", type=Path, default=None, metavar="FILE",
                  help="a team whose mutants to test (weights file)")
    p.add_argument("--runs", nargs="*", default=None, metavar="NAME=DIR", help="run directories (generations.jsonl, best_team.json)")
    p.add_argument("--env", default="4")
    A.add_renamed(p, "--team-size", "--robots", dest="robots", type=A.team, default=20, metavar="N",
                  help="team size [20; at most 1000]")
    p.add_argument("--lifetimes", type=A.lifetimes, default=20, metavar="L",
                   help="lifetimes per S distribution and reachability [20; at most 10000]")
    p.add_argument("--reference-only", action="store_true", help="only the reference strategies' table")
    p.add_argument("--reference-envs", nargs="+", default=["4", "9"], metavar="ENV", help="environments [4 9]")
    A.add_renamed(p, "--reference-team-sizes", "--reference-teams", dest="reference_teams", nargs="+", type=A.team,
                  default=[20, 50], metavar="N", help="team sizes [20 50]")
    p.add_argument("--reference-lifetimes", type=A.lifetimes, default=5, metavar="L",
                   help="lifetimes per row, seeds 0..L-1 [5]")
    p.add_argument("--reference-epochs", type=A.param("epochs"), default=10, metavar="E", help="epochs a lifetime [10]")
    p.add_argument("--reference-iterations", type=A.param("iterations"), default=1000, metavar="I",
                   help="iterations an epoch [1000]")
    p.add_argument("--reference-drop-reading", type=A.param("drop_reading"), default=0, metavar="R",
                   help="what a drop leaves (I-9b): 0 a closed gripper, 1 an open one [0]; a grid's reading, to set "
                        "its references beside it")
    p.add_argument("--waiters", type=A.real(0.0, 1.0, open_low=True), default=0.1, metavar="SHARE",
                   help="the share of an H2 team that waits in the zone, at least one robot [0.1]")
    p.set_defaults(func=run)


def _runs(specs: list[str]) -> dict[str, Path]:
    from gacc_ros.evolution.rundir import LOG, read_log

    out = {}
    for item in specs:
        name, sep, path = item.partition("=")
        if not sep or not name:
            raise ConfigError(f"--runs: expected NAME=DIR, got {item!r}")
        if not (Path(path) / LOG).is_file():
            raise ConfigError(f"--runs {name}: {path} has no {LOG}")
        try:
            read_log(Path(path) / LOG, numbers=METRICS)
        except ConfigError as exc:
            raise ConfigError(f"--runs {name}: {exc}") from None
        out[name] = Path(path)
    return out




def _check_reference(args) -> None:
    from gacc_ros.task import environments

    known = environments.gacc_names()
    for flag, values in (("--reference-envs", args.reference_envs), ("--reference-team-sizes", args.reference_teams)):
        if len(set(values)) != len(values):
            raise ConfigError(f"{flag}: {' '.join(map(str, values))} repeats a value "
                              "(each is one table row per strategy)")
    if args.reference_only:  # the reference table reads neither: refuse rather than ignore them
        for flag, given in (("--weights", args.team is not None), ("--runs", args.runs is not None)):
            if given:
                raise ConfigError(f"{flag}: not read with --reference-only (the reference strategies are hand-written "
                                  "teams); leave it out, or drop --reference-only")
    for env in args.reference_envs:
        if env not in known:
            raise ConfigError(f"--reference-envs: {env!r} is not a construction environment; known: {', '.join(known)}")
    for n in args.reference_teams:
        A.check_batch(n, args.reference_lifetimes, "--reference-lifetimes")


def _reference(args) -> str:
    """The reference strategies measured, DIR/reference.csv and .md written; the markdown section."""
    from gacc_ros import params as P
    from gacc_ros.analysis.studies import world_page
    from gacc_ros.analysis.studies import world_study as ws

    params = P.merge(P.defaults(), {"epochs": args.reference_epochs, "iterations": args.reference_iterations,
                                    "drop_reading": args.reference_drop_reading}, "study")
    print("study: reference strategies ...", file=sys.stderr, flush=True)
    rows = ws.reference(params, args.reference_envs, args.reference_teams, args.reference_lifetimes,
                        share=args.waiters)
    return world_page.write_reference(args.out, rows, args.reference_lifetimes, args.reference_epochs,
                                      args.reference_iterations, args.reference_drop_reading)


def run(args) -> int:
    from gacc_ros import params as P
    from gacc_ros.analysis.studies import world_page
    from gacc_ros.analysis.studies import world_study as ws
    from gacc_ros.evolution.rundir import BEST_TEAM, LOG
    from gacc_ros.io import weights as wio
    from gacc_ros.io.atomic import writing

    from gacc_ros.task import environments
    from gacc_ros.validation.files import check_out_dir

    A.check_batch(args.robots, args.lifetimes, "--lifetimes")
    environments.get(str(args.env))
    check_out_dir(args.out)
    A.check_replacing([args.out / "reference.md"] if args.reference_only else
                      [args.out / "world_study.md", args.out / "world_study.json"], args.force)
    _check_reference(args)
    if args.reference_only:
        with writing(args.out):
            args.out.mkdir(parents=True, exist_ok=True)
        _reference(args)
        print(f"study: {args.out / 'reference.md'}")
        return 0
    runs = _runs(args.runs or [])
    base = wio.load(args.team)[0] if args.team else None
    with writing(args.out):
        args.out.mkdir(parents=True, exist_ok=True)
    params = P.merge(P.defaults(), {"epochs": 2, "iterations": 1000}, "study")
    teams = {f"team {args.team.name}": base} if base is not None else {}
    for name, path in runs.items():
        if (path / BEST_TEAM).is_file():
            teams[f"fittest {name} team"] = wio.load(path / BEST_TEAM)[0]
    print("study: reachability ...", file=sys.stderr, flush=True)
    reach = ws.reachability(params, args.env, args.robots, args.lifetimes, base_team=base)
    print("study: assembly rule ...", file=sys.stderr, flush=True)
    binding = ws.rule_binding(params)
    print("study: S and labels ...", file=sys.stderr, flush=True)
    dist = ws.s_distribution(params, args.env, args.robots, args.lifetimes, teams=teams)
    logs = {name: ws.metric_log(path / LOG) for name, path in runs.items()}
    data = {"reachability": reach, "rule_binding": binding, "s_distribution": dist, "metric_logs": logs}
    command = "gacc " + " ".join(shlex.quote(a) for a in sys.argv[1:]) if Path(sys.argv[0]).name == "gacc" else "gacc study"
    world_page.write_world_study(args.out, data, args.env, args.robots, command, _reference(args))
    print(f"study: {args.out / 'world_study.md'}")
    return 0
