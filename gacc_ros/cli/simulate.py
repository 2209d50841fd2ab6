"""`gacc simulate`: run team lifetimes and report fitness, S and labels (sections 3, 2.2, 3.4).

    gacc simulate --env 1 --team-size 50 --controller heuristic --seed 3 --png arena.png
    gacc simulate --env 4 --team-size 20 --controller runs/demo/best_team.json
    gacc simulate --env 4 --team-size 20 --controller heuristic --world batch --lifetimes 20

With --lifetimes L, seeds S .. S+L-1 are run and the mean and standard deviation of the
fitness are reported (a reference for evolved teams' test phases).
"""

from __future__ import annotations

import argparse
import difflib
from pathlib import Path

import numpy as np

from gacc_ros import params as P
from gacc_ros.errors import ConfigError
from gacc_ros.cli import _args as A
from gacc_ros.validation.files import check_out_file


def register(subparsers) -> None:
    p = subparsers.add_parser("simulate", help="run one team lifetime", description=__doc__,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--env", required=True, help="environment 1-10 or shape-1..7")
    A.add_renamed(p, "--team-size", "--team", dest="team", type=A.team, default=None, metavar="N",
                  help="team size (default: the weights file's team)")
    p.add_argument("--controller", default="heuristic", help="heuristic, sensed (the heuristic with the robot's own sensors), random, "
                   "dropper, fetcher, waiter (the reference strategies, gacc study --reference-only), or a weights file")
    p.add_argument("--seed", type=A.seed, default=0)
    p.add_argument("--lifetimes", type=A.lifetimes, default=1, metavar="L", help="lifetimes, seeds S..S+L-1 [1]")
    p.add_argument("--epochs", type=A.param("epochs"), default=None)
    p.add_argument("--iterations", type=A.param("iterations"), default=None)
    p.add_argument("--world", choices=("batch", "pymunk"), default="pymunk",
                   help="pymunk: the reference physics; batch: the fast world")
    p.add_argument("--params", default=None, metavar="FILE", help="YAML parameter file")
    p.add_argument("--png", type=Path, default=None, metavar="FILE", help="draw the final arena")
    A.add_force(p)
    p.set_defaults(func=run)


def _team(args) -> tuple[np.ndarray, int]:
    from gacc_ros.core import layout

    if args.controller in layout.CONTROLLER_KINDS:
        if not args.team or args.team < 1:
            raise ConfigError(f"--team-size N (at least 1) is needed with the {args.controller} controller")
        return np.zeros((args.team, 4, 24)), layout.CONTROLLER_KINDS[args.controller]
    from gacc_ros.io import weights as wio

    if not Path(args.controller).exists() and not args.controller.endswith(".json") and "/" not in args.controller:
        close = difflib.get_close_matches(args.controller, list(layout.CONTROLLER_KINDS), n=1)
        hint = f"did you mean '{close[0]}'? " if close else ""
        raise ConfigError(f"--controller {args.controller}: no such controller or weights file; {hint}"
                          f"the built-in ones: {', '.join(layout.CONTROLLER_KINDS)}")
    team, _ = wio.load(args.controller)
    team = team[None] if team.ndim == 2 else team
    if args.team and args.team != len(team):
        if len(team) != 1:
            raise ConfigError(f"{args.controller}: holds {len(team)} controllers, not --team-size {args.team}")
        team = np.repeat(team, args.team, axis=0)  # one controller cloned over the team
    return team, layout.KIND_NETWORK


def _robots(n: int) -> str:
    return f"{n} robot" + ("" if n == 1 else "s")


def run(args) -> int:
    from gacc_ros.task import environments

    params = P.load(args.params, epochs=args.epochs, iterations=args.iterations)
    environments.get(args.env)
    if args.png is not None:
        check_out_file(args.png, "--png", (".png",))
        A.check_replacing([args.png], args.force, "--png")
    team, kind = _team(args)
    A.check_batch(len(team), args.lifetimes, "--lifetimes")
    from gacc_ros.core import specialization as spec  # after the checks: these compile the world
    from gacc_ros.evaluation import make_evaluator
    ev = make_evaluator(args.env, len(team), params, kind=args.world)
    if ev.team_size != len(team):
        raise ConfigError(f"environment {args.env} is a shaping task for {ev.team_size} robot(s)")
    who = f"env {args.env}, {_robots(len(team))}, {args.controller} controller, {args.world} world"
    if args.lifetimes > 1:
        L = args.lifetimes
        result = ev.evaluate(np.repeat(team[None], L, axis=0), args.seed + np.arange(L), kinds=kind)
        f = result.fitness
        print(f"{who}, seeds {args.seed}..{args.seed + L - 1}: "
              f"fitness {f.mean():.3f} +- {f.std(ddof=1):.3f} (min {f.min():.3f}, max {f.max():.3f}) over {L} lifetimes")
        return 0
    final = {}
    result = ev.evaluate(team[None], np.array([args.seed]), kinds=kind,
                         on_epoch=lambda e, start, rec: final.update(state=rec.final))
    s = result.specialization()[0]
    names = [spec.label_name(x) for x in spec.labels(result.behaviour[0], s, params["specialization_threshold"])]
    print(f"{who}, seed {args.seed}: fitness {result.fitness[0]:.3f} "
          f"(blocks placed per epoch: {', '.join(str(v) for v in result.placed[0])})")
    for i, (si, name) in enumerate(zip(s, names)):
        print(f"  robot {i:3d}  S {si:.3f}  {name}")
    counts = {n: names.count(n) for n in dict.fromkeys(names)}
    print(f"summary: {result.fitness[0]:.3f} blocks placed per epoch by {_robots(len(team))} "
          f"({', '.join(f'{k} {v}' for k, v in counts.items())}) in the {args.world} world")
    if args.png:
        from gacc_ros.analysis.render import render_png, world_of

        world = world_of(final["state"], 0, ev.cfg)
        render_png({**world, "fitness": float(result.placed[0, -1]), "env": args.env,
                    "step": params["iterations"]}, args.png,
                   title=f"env {args.env}, {args.controller}, seed {args.seed}: final arena")
        print(f"arena: {args.png}")
    return 0
