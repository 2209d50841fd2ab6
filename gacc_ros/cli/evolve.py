"""`gacc evolve`: evolve a team with CONE, MESP, CCGA or a CONE ablation (sections 2.4, 4.4, 6.3).

    gacc evolve --method cone --env 4 --team-size 20 --generations 10 --seed 1 --out runs/cone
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
import sys
from pathlib import Path

from gacc_ros import params as P
from gacc_ros.errors import ConfigError
from gacc_ros.cli import _args as A
from gacc_ros.cli import _live
from gacc_ros.evolution.rundir import CHECKPOINT, LOG
from gacc_ros.validation.files import check_out_dir

LIVE_RATE = 10.0  # a 100 s lifetime (1000 iterations of 0.1 s) in 10 s


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("evolve", help="evolve a robot team (CONE, MESP, CCGA, CONE-1/2/3)",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--method", choices=A.METHODS, default=None)
    p.add_argument("--env", default=None, help="environment 1-10 (Table 3) or a shaping task shape-1..7")
    A.add_renamed(p, "--team-size", "--team", dest="team", type=A.team, default=None, metavar="N",
                  help=f"team size (robots = populations; at most {P.MAX_TEAM})")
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
    p.add_argument("--record-epochs", type=A.integer(1, int(P.SPECS["epochs"].high)), default=None, metavar="E",
                   help="epochs of each recorded lifetime [1]")
    p.add_argument("--live", action="store_true", help="stream the run to Foxglove over WebSocket (docs/view.md)")
    p.add_argument("--live-rate", type=A.real(0.0, 1e6, open_low=True), default=None, metavar="R",
                   help=f"with --live: play recorded lifetimes at R x simulated time [{LIVE_RATE:g}]")
    _live.add_flags(p)
    A.add_param_flags(p)
    p.set_defaults(func=run, on_interrupt=interrupted)


def interrupted(args: argparse.Namespace) -> str | None:
    """After Ctrl-C: the command that continues the run, and its fittest team so far."""
    out = getattr(args, "resume", None) or args.out
    if out is None or not (Path(out) / CHECKPOINT).exists():
        return None
    from gacc_ros.evolution.run import best_team_path

    best = best_team_path(out)
    kept = f"; the fittest team so far: {best}" if best.exists() else ""
    return f"continue with: gacc evolve --resume {out}{kept}"


def run(args: argparse.Namespace) -> int:
    if args.resume is None and args.env is not None:
        from gacc_ros.task import environments

        environments.get(str(args.env))  # before the kernels are imported: a typo answers at once
    from gacc_ros.evolution.run import best_team_path
    from gacc_ros.recording import session

    if args.resume is not None:
        resumable = _check_resume(args)
        live = None
        if args.live and not resumable.opened.complete(args.generations):
            live = _live_feed(args, resumable.run["params"])
        res = session.resume(resumable, args.generations, bag=not args.no_bag, workers=args.workers,
                             progress=not args.quiet, live=live)
        out = args.resume
        if res["already_complete"]:
            print(f"the run in {out} was already complete ({len(res['log'])} of {res['generations']} generations); "
                  f"nothing was run (--generations G continues it to G)")
    else:
        spec, recording = _check_fresh(args)
        out = args.out
        live = _live_feed(args, spec.params)
        if args.force:
            session.remove_run(out)
        res = session.start(spec, out, recording, workers=args.workers, progress=not args.quiet, live=live)
    print(f"{res['method']} on env {res['env']}, {res['team_size']} robots, {len(res['log'])} generations: "
          f"fittest team fitness {res['best_fitness']:.4f}")
    print(f"outputs: {best_team_path(out)}, {Path(out) / LOG}, {Path(out) / CHECKPOINT}")
    if res["bag_dir"] is not None:
        print(f"bag: {res['bag_dir']}")
    return 0


def _check_fresh(args):
    """Everything a new run needs, checked before anything is written."""
    from gacc_ros.evolution.start import RunSpec
    from gacc_ros.recording import session

    flags = {"method": "--method", "env": "--env", "team": "--team-size", "out": "--out"}
    missing = [flag for dest, flag in flags.items() if getattr(args, dest) is None]
    if missing:
        raise ConfigError("missing " + ", ".join(missing) + " (or give --resume DIR)")
    params = A.params_from_args(args)
    init = None
    if args.shaped:
        from gacc_ros.io import weights as wio

        init, _ = wio.load(args.shaped, robot=0)
    spec = RunSpec(args.method, str(args.env), args.team, params, args.seed or 0, init_controller=init,
                   source="command line")
    check_out_dir(args.out)
    held = session.held(args.out)
    if held and not (args.out / CHECKPOINT).exists():  # stopped before its run began: nothing to keep
        if not args.force:
            print(f"--out {args.out}: an earlier start stopped before its first checkpoint; starting afresh",
                  file=sys.stderr)
        session.remove_run(args.out)
        held = []
    if held and not args.force:
        raise ConfigError(f"--out {args.out}: holds a run ({', '.join(held)}); continue it with --resume "
                          f"{args.out} or replace it with --force")
    recording = session.Recording(not args.no_bag, 1 if args.record_every is None else args.record_every,
                                  args.record_epochs or 1)
    return spec, recording


def _check_resume(args):
    """The run to resume (read and checked once); flags that contradict it are refused."""
    from gacc_ros.recording import session

    if args.force:
        raise ConfigError("--force replaces a run; it cannot be combined with --resume")
    if args.out is not None and args.out.resolve() != args.resume.resolve():
        raise ConfigError(f"--out {args.out} contradicts --resume {args.resume}; give only --resume DIR")
    if not args.resume.is_dir():
        raise ConfigError(f"--resume {args.resume}: no such run directory")
    where = f"--resume {args.resume}"
    if args.shaped:
        raise ConfigError(f"--shaped starts a new run; it cannot change the run being resumed ({where})")
    if not (args.resume / CHECKPOINT).exists() and session.held(args.resume):
        raise ConfigError(f"{where}: the run there stopped before its first checkpoint, so there is nothing to "
                          f"resume; start it again (the same command with --out {args.resume})")
    resumable = session.open_resume(args.resume)
    given = {"method": args.method, "env": args.env, "team": args.team, "seed": args.seed,
             "generations": args.generations, "params": A.given_params(args)}
    session.check_given(resumable, given, args.record_every, args.record_epochs)
    return resumable


def _live_feed(args, params: dict):
    """--live: the view started (its port taken, its address printed) before the run begins."""
    if not args.live:
        if args.live_rate is not None:
            raise ConfigError("--live-rate applies to --live only")
        return None
    from gacc_ros.view.player import LiveFeed

    return LiveFeed(_live.start(args, "evolve", params), args.live_rate or LIVE_RATE)
