"""`gacc evolve`: evolve a team with CONE, MESP, CCGA or a CONE ablation (sections 2.4, 4.4, 6.3).

    gacc evolve --method cone --env 4 --team 20 --generations 10 --seed 1 --out runs/cone
    gacc evolve --resume runs/cone          # continue a killed run, bit-identical

Every Table 1 parameter has a flag (--mutation-prob 0.05, ...); --params FILE reads YAML
first, flags override it. --shaped FILE starts every population from burst-mutated copies
of a shaped controller (4.4; `gacc shape` writes one).

--live streams the run to Foxglove over WebSocket (docs/view.md): each generation's summary and
fittest team at once, and each recorded lifetime (--record-every) played at --live-rate times
simulated time; with --no-bag the lifetimes are still recorded, for the view only.

The progress line: gen G/total; best, mean: the fittest and the mean team's blocks placed per
epoch; GST, SST: CONE's genotype and specialization similarity thresholds (2.3); inter, intra:
children bred between and within populations.

A resumed run keeps the settings stored in its checkpoint and the recording settings of its
first session: a flag that contradicts them is refused; only --generations may differ (it
extends or shortens what is left) and --workers (it never changes a result). A directory that
holds a run is never started afresh without --force, which deletes that run's files first.
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

from gacc_ros import params as P
from gacc_ros.errors import ConfigError
from gacc_ros.cli import _args as A
from gacc_ros.cli import _live
from gacc_ros.validation.files import check_out_dir

SKIP = {"generations"}  # has its own flag below
LIVE_RATE = 10.0  # a 100 s lifetime (1000 iterations of 0.1 s) in 10 s
RUN_FILES = ("checkpoint.npz", "generations.jsonl", "best_team.json", "recording.json")


def add_param_flags(parser: argparse.ArgumentParser) -> None:
    """One flag per params.SPECS entry, e.g. --mutation-prob; None means 'not given'."""
    group = parser.add_argument_group("parameters (Table 1; defaults in gacc_ros/params.py)")
    for key, spec in P.SPECS.items():
        if key in SKIP:
            continue
        flag = "--" + key.replace("_", "-")
        names = [flag, "--population"] if key == "genotypes_per_population" else [flag]
        group.add_argument(*names, dest=f"p_{key}", type=A.param(key), default=None, metavar=spec.kind.__name__.upper(),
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


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("evolve", help="evolve a robot team (CONE, MESP, CCGA, CONE-1/2/3)",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--method", choices=A.METHODS, default=None)
    p.add_argument("--env", default=None, help="environment 1-10 (Table 3) or a shaping task shape-1..7")
    p.add_argument("--team", type=A.team, default=None, metavar="N", help=f"team size (robots = populations; at most {P.MAX_TEAM})")
    p.add_argument("--generations", type=A.generations, default=None, metavar="G", help="generations [Table 1: 100]")
    p.add_argument("--seed", type=A.seed, default=None, metavar="S", help="run seed: fixes the whole run [0]")
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="run directory")
    p.add_argument("--workers", type=A.workers, default=1, metavar="W", help="evaluation processes (at most 4 per core, 64)")
    p.add_argument("--params", default=None, metavar="FILE", help="YAML parameter file")
    p.add_argument("--shaped", default=None, metavar="FILE", help="shaped controller (or team: robot 0) to start from")
    p.add_argument("--resume", type=Path, default=None, metavar="DIR", help="continue the run in DIR")
    p.add_argument("--force", action="store_true", help="replace the run that --out DIR already holds")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.add_argument("--no-bag", action="store_true", help="do not record an MCAP bag into DIR/bag")
    p.add_argument("--record-every", type=A.integer(0, 100000), default=None, metavar="K",
                   help="record the fittest team's lifetime at full resolution every K generations (0: never) [1]")
    p.add_argument("--record-epochs", type=A.integer(1, 1000), default=None, metavar="E",
                   help="epochs of each recorded lifetime [1]")
    p.add_argument("--live", action="store_true", help="stream the run to Foxglove over WebSocket (docs/view.md)")
    p.add_argument("--live-rate", type=A.real(0.0, 1e6, open_low=True), default=None, metavar="R",
                   help=f"with --live: play recorded lifetimes at R x simulated time [{LIVE_RATE:g}]")
    _live.add_flags(p)
    add_param_flags(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from gacc_ros.evolution.run import best_team_path, run_evolution
    from gacc_ros.recording import bag_resume

    if args.resume is not None:
        run_info, settings = _check_resume(args)
        out, target = args.resume, args.generations or run_info["generations"]
        recorder = live = None
        bag = settings["bag"] and not args.no_bag
        if (bag or args.live) and len(run_info["log"]) < target:
            live = _live_feed(args, run_info["params"])
            recorder = _recorder(out, run_info["method"], run_info["env"], run_info["team_size"],
                                 run_info["params"], run_info["seed"], settings, bag, live)
        hook = None if recorder is None else bag_resume.resumed_hook(recorder, out, run_info["log"])
        try:
            res = run_evolution(None, None, None, None, None, out, args.generations, workers=args.workers,
                                resume=True, progress=not args.quiet, on_generation=hook)
        except BaseException:
            _close(recorder, live, finish=False)
            raise
        _close(recorder, live)
    else:
        params, init, settings = _check_fresh(args)
        out = args.out
        live = _live_feed(args, params)
        if args.force:
            _remove_run(out)
        seed = args.seed or 0
        bag_resume.save_settings(out, settings)
        recorder = (_recorder(out, args.method, str(args.env), args.team, params, seed, settings, settings["bag"], live)
                    if settings["bag"] or live else None)
        try:
            res = run_evolution(args.method, str(args.env), args.team, params, seed, out,
                                int(params["generations"]), workers=args.workers, progress=not args.quiet,
                                init_controller=init, on_generation=None if recorder is None else recorder.on_generation)
        except BaseException:
            _close(recorder, live, finish=False)
            raise
        _close(recorder, live)
    print(f"{res['method']} on env {res['env']}, {res['team_size']} robots, {len(res['log'])} generations: "
          f"fittest team fitness {res['best_fitness']:.4f}")
    print(f"outputs: {best_team_path(out)}, {Path(out) / 'generations.jsonl'}, {Path(out) / 'checkpoint.npz'}")
    if recorder is not None and recorder.bag_dir is not None:
        print(f"bag: {recorder.bag_dir}")
    return 0


def _check_fresh(args):
    """Everything a new run needs, checked before anything is written."""
    from gacc_ros.task import environments

    missing = [f for f in ("method", "env", "team", "out") if getattr(args, f) is None]
    if missing:
        raise ConfigError("missing " + ", ".join("--" + f for f in missing) + " (or give --resume DIR)")
    params = params_from_args(args)
    spec = environments.get(str(args.env))
    if spec.robots is not None and spec.robots != args.team:
        raise ConfigError(f"--env {args.env} is a shaping task for {spec.robots} robot(s), not --team {args.team}")
    P.check_size(params, args.team, "command line")
    init = None
    if args.shaped:
        from gacc_ros.io import weights as wio

        init, _ = wio.load(args.shaped, robot=0)
    check_out_dir(args.out)
    held = [f for f in RUN_FILES if (args.out / f).exists()] + [b.name for b in _bags(args.out)]
    if held and not args.force:
        raise ConfigError(f"--out {args.out}: holds a run ({', '.join(held)}); continue it with --resume "
                          f"{args.out} or replace it with --force")
    settings = {"bag": not args.no_bag, "record_every": 1 if args.record_every is None else args.record_every,
                "record_epochs": args.record_epochs or 1}
    return params, init, settings


def _check_resume(args):
    """The run to resume, and its recording settings; flags that contradict them are refused."""
    from gacc_ros.recording.bag_resume import load_settings
    from gacc_ros.evolution.checkpoint import read

    if args.force:
        raise ConfigError("--force replaces a run; it cannot be combined with --resume")
    if args.out is not None and args.out.resolve() != args.resume.resolve():
        raise ConfigError(f"--out {args.out} contradicts --resume {args.resume}; give only --resume DIR")
    if not args.resume.is_dir():
        raise ConfigError(f"--resume {args.resume}: no such run directory")
    run_info, _ = read(args.resume)
    where = f"--resume {args.resume}"
    stored = {"method": run_info["method"], "env": run_info["env"], "team": run_info["team_size"],
              "seed": run_info["seed"]}
    for flag, value in stored.items():
        mine = getattr(args, flag)
        if mine is not None and str(mine) != str(value):
            raise ConfigError(f"--{flag} {mine} contradicts the run being resumed ({where} has {flag} {value})")
    if args.shaped:
        raise ConfigError(f"--shaped starts a new run; it cannot change the run being resumed ({where})")
    for key, value in given_params(args).items():
        if key != "generations" and value != run_info["params"][key]:
            raise ConfigError(f"parameter '{key}' = {value} contradicts the run being resumed "
                              f"({where} has {run_info['params'][key]})")
    if args.generations is not None and args.generations < len(run_info["log"]):
        raise ConfigError(f"--generations {args.generations}: the run in {args.resume} has already done "
                          f"{len(run_info['log'])}")
    settings = load_settings(args.resume) or {"bag": True, "record_every": 1, "record_epochs": 1}
    for key in ("record_every", "record_epochs"):
        mine = getattr(args, key)
        if mine is not None and mine != settings[key]:
            raise ConfigError(f"--{key.replace('_', '-')} {mine} contradicts the run being resumed "
                              f"({where} records with {settings[key]})")
    return run_info, settings


def _bags(out: Path) -> list[Path]:
    from gacc_ros.recording.bag_resume import bag_dirs

    return bag_dirs(out) if out.is_dir() else []


def _remove_run(out: Path) -> None:
    """--force: delete the files of the run in `out` (nothing else in the folder)."""
    for name in RUN_FILES:
        (out / name).unlink(missing_ok=True)
    for bag in _bags(out):
        shutil.rmtree(bag)


def _recorder(out: Path, method, env, team, params, seed, settings, bag: bool = True, live=None):
    """A bag in DIR/bag (DIR/bag_2, ... for resumed sessions) unless not `bag`; `live` also gets it all."""
    from gacc_ros.recording.recorder import EvolutionRecorder

    path, k = Path(out) / "bag", 1
    while path.exists():
        k += 1
        path = Path(out) / f"bag_{k}"
    return EvolutionRecorder(path if bag else None, method, env, team, params, seed, settings["record_every"],
                             settings["record_epochs"], live=live)


def _live_feed(args, params: dict):
    """--live: the view started (its port taken, its address printed) before the run begins."""
    if not args.live:
        if args.live_rate is not None:
            raise ConfigError("--live-rate applies to --live only")
        return None
    from gacc_ros.view.player import LiveFeed

    return LiveFeed(_live.start(args, "evolve", params), args.live_rate or LIVE_RATE)


def _close(recorder, live=None, finish: bool = True):
    """Close the bag; a live view first plays what is left (finish) or stops at once (an error)."""
    try:
        if live is not None:
            if finish:
                print("gacc evolve: the live view plays the last recorded lifetime to its end (Ctrl-C stops it)",
                      flush=True)
            live.close(finish=finish)
    finally:
        if recorder is not None:
            recorder.close()
