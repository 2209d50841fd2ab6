"""`gacc evolve`: evolve a team with CONE, MESP, CCGA or a CONE ablation (sections 2.4, 4.4, 6.3).

    gacc evolve --method cone --env 4 --team 20 --generations 10 --seed 1 --out runs/cone
    gacc evolve --resume runs/cone          # continue a killed run, bit-identical

Every Table 1 parameter has a flag (--mutation-prob 0.05, ...); --params FILE reads YAML
first, flags override it. --shaped FILE starts every population from burst-mutated copies
of a shaped controller (4.4; `gacc shape` writes one).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from gacc_ros import params as P
from gacc_ros.errors import ConfigError

SKIP = {"generations"}  # has its own flag below


def add_param_flags(parser: argparse.ArgumentParser) -> None:
    """One flag per params.SPECS entry, e.g. --mutation-prob; None means 'not given'."""
    group = parser.add_argument_group("parameters (Table 1; defaults in gacc_ros/params.py)")
    for key, spec in P.SPECS.items():
        if key in SKIP:
            continue
        flag = "--" + key.replace("_", "-")
        names = [flag, "--population"] if key == "genotypes_per_population" else [flag]
        group.add_argument(*names, dest=f"p_{key}", type=spec.kind, default=None, metavar=spec.kind.__name__.upper(),
                           help=f"{spec.doc} [{spec.default}; {spec.low}..{spec.high}]".replace("%", "%%"))


def params_from_args(args: argparse.Namespace) -> dict:
    overrides = {k[2:]: v for k, v in vars(args).items() if k.startswith("p_") and v is not None}
    if getattr(args, "generations", None) is not None:
        overrides["generations"] = args.generations
    return P.load(args.params, **overrides)


def register(subparsers: argparse._SubParsersAction) -> None:
    from gacc_ros.evolution import registry

    p = subparsers.add_parser("evolve", help="evolve a robot team (CONE, MESP, CCGA, CONE-1/2/3)",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--method", choices=registry.names(), default=None)
    p.add_argument("--env", default=None, help="environment 1-10 (Table 3) or a shaping task shape-1..7")
    p.add_argument("--team", type=int, default=None, metavar="N", help="team size (robots = populations)")
    p.add_argument("--generations", type=int, default=None, metavar="G", help="generations [Table 1: 100]")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="run seed: fixes the whole run")
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="run directory")
    p.add_argument("--workers", type=int, default=1, metavar="W", help="evaluation processes")
    p.add_argument("--params", default=None, metavar="FILE", help="YAML parameter file")
    p.add_argument("--shaped", default=None, metavar="FILE", help="shaped controller (or team: robot 0) to start from")
    p.add_argument("--resume", type=Path, default=None, metavar="DIR", help="continue the run in DIR")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.add_argument("--no-bag", action="store_true", help="do not record an MCAP bag into DIR/bag")
    p.add_argument("--record-every", type=int, default=1, metavar="K",
                   help="record the fittest team's lifetime at full resolution every K generations (0: never)")
    p.add_argument("--record-epochs", type=int, default=1, metavar="E", help="epochs of each recorded lifetime")
    add_param_flags(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from gacc_ros.evolution.run import best_team_path, run_evolution

    if args.workers < 1:
        raise ConfigError(f"--workers must be at least 1, got {args.workers}")
    if args.resume is not None:
        recorder = _recorder(args, args.resume, *_settings(args.resume))
        try:
            res = run_evolution(None, None, None, None, None, args.resume, args.generations, workers=args.workers,
                                resume=True, progress=not args.quiet, on_generation=_hook(recorder))
        finally:
            _close(recorder)
        out = args.resume
    else:
        missing = [f for f in ("method", "env", "team", "out") if getattr(args, f) is None]
        if missing:
            raise ConfigError("missing " + ", ".join("--" + f for f in missing) + " (or give --resume DIR)")
        if args.team < 1:
            raise ConfigError(f"--team must be at least 1, got {args.team}")
        if args.seed < 0:
            raise ConfigError(f"--seed must be non-negative, got {args.seed}")
        params = params_from_args(args)
        init = None
        if args.shaped:
            from gacc_ros.io import weights as wio

            init, _ = wio.load(args.shaped, robot=0)
        recorder = _recorder(args, args.out, args.method, str(args.env), args.team, params, args.seed)
        try:
            res = run_evolution(args.method, str(args.env), args.team, params, args.seed, args.out,
                                int(params["generations"]), workers=args.workers, progress=not args.quiet,
                                init_controller=init, on_generation=_hook(recorder))
        finally:
            _close(recorder)
        out = args.out
    print(f"{res['method']} on env {res['env']}, {res['team_size']} robots, {len(res['log'])} generations: "
          f"fittest team fitness {res['best_fitness']:.4f}")
    print(f"outputs: {best_team_path(out)}, {Path(out) / 'generations.jsonl'}, {Path(out) / 'checkpoint.npz'}")
    if recorder is not None:
        print(f"bag: {recorder.bag.dir}")
    return 0


def _settings(run_dir: Path):
    import json

    from gacc_ros.evolution.run import CHECKPOINT, load_checkpoint

    run = json.loads(str(load_checkpoint(Path(run_dir) / CHECKPOINT)["run"]))
    return run["method"], run["env"], run["team_size"], run["params"], run["seed"]


def _recorder(args, out: Path, method, env, team, params, seed):
    """A bag in DIR/bag (DIR/bag_2, ... for resumed sessions), unless --no-bag."""
    if args.no_bag:
        return None
    from gacc_ros.recording.recorder import EvolutionRecorder

    if args.record_every < 0 or args.record_epochs < 1:
        raise ConfigError("--record-every must be >= 0 and --record-epochs >= 1")
    bag, k = Path(out) / "bag", 1
    while bag.exists():
        k += 1
        bag = Path(out) / f"bag_{k}"
    return EvolutionRecorder(bag, method, env, team, params, seed, args.record_every, args.record_epochs)


def _hook(recorder):
    return None if recorder is None else recorder.on_generation


def _close(recorder):
    if recorder is not None:
        recorder.close()
