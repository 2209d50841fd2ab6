"""`gacc demo`: the main job. A CONE evolution on the embedded default (environment 4, 20
robots, Table 1 population, sized to a few minutes on 2 cores), recorded to an MCAP bag,
verified by re-simulation, drawn as pictures, and summarised.

Table 1's parameters throughout (genes in [-1, 1]), with two lifetime epochs instead of
ten to fit the budget; the fittest team's climb is in fitness.png.

    gacc demo                      # writes runs/demo/
    gacc demo --generations 5      # quicker
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

from gacc_ros import params as P
from gacc_ros.errors import ConfigError
from gacc_ros.cli import _args as A
from gacc_ros.validation.files import check_out_dir

DEFAULT = {"method": "cone", "env": "4", "team": 20, "generations": 40, "seed": 1,
           "params": {"epochs": 2, "iterations": 1000}}
MARKER = ".gacc-demo"


def register(subparsers) -> None:
    p = subparsers.add_parser("demo", help="run the main job: a recorded CONE evolution", description=__doc__,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=Path("runs/demo"), metavar="DIR",
                   help="output folder, replaced by the next demo [runs/demo]")
    p.add_argument("--generations", type=A.generations, default=DEFAULT["generations"], metavar="G",
                   help=f"generations to evolve [{DEFAULT['generations']}]")
    p.add_argument("--seed", type=A.seed, default=DEFAULT["seed"], metavar="S",
                   help=f"run seed: fixes the whole run [{DEFAULT['seed']}]")
    p.add_argument("--workers", type=A.workers, default=2, metavar="W",
                   help="evaluation processes; the result does not depend on it [2]")
    from gacc_ros.cli.evolve import interrupted

    p.set_defaults(func=run, on_interrupt=interrupted)


def _fresh(out: Path) -> None:
    """Reuse DIR only if an earlier demo made it; never delete a user's directory."""
    if out.exists() and any(out.iterdir()):
        if not (out / MARKER).exists():
            raise ConfigError(f"{out}: exists and was not made by `gacc demo`; choose another --out")
        shutil.rmtree(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / MARKER).write_text("made by gacc demo; the next demo replaces this directory\n")


def run(args) -> int:
    from gacc_ros.analysis.run_pictures import arena_figure, fitness_figure
    from gacc_ros.evolution.run import found_in
    from gacc_ros.evolution.rundir import BEST_TEAM, CHECKPOINT, LOG
    from gacc_ros.evolution.start import RunSpec
    from gacc_ros.recording import session
    from gacc_ros.recording.verify import verify_bag
    from gacc_ros.task import capacity

    out = check_out_dir(args.out)
    _fresh(out)
    params = P.merge(P.defaults(), DEFAULT["params"], "demo defaults")
    m, env, n = DEFAULT["method"], DEFAULT["env"], DEFAULT["team"]
    every = max(1, args.generations // 4)
    print(f"gacc demo: {m.upper()} on environment {env}, {n} robots, {args.generations} generations, "
          f"{P.population_size(params, n)} genotypes per population, {params['epochs']} epochs x "
          f"{params['iterations']} iterations, seed {args.seed}")
    print(A.PROGRESS, flush=True)
    spec = RunSpec(m, env, n, params, args.seed, args.generations, source="demo")
    # the last generation is recorded too: its fittest team so far is the run's fittest team
    res = session.start(spec, out, session.Recording(True, every, 1, record_last=True), workers=args.workers)
    print("gacc demo: verifying the bag by re-simulating its recorded lifetimes ...", flush=True)
    ok, message = verify_bag(out / "bag")
    print("gacc demo: drawing fitness.png and arena.png ...", flush=True)
    fitness_figure(out / LOG, out / "fitness.png", env)
    found = found_in(res["log"], res["best_fitness"])
    arena_figure(out / "bag", out / "arena.png", len(res["log"]), found, res["best_fitness"], params["assembly_rule"])
    cap, _ = capacity.max_placeable(env)
    print()
    print(f"fittest team: {res['best_fitness']:.2f} blocks placed per epoch (found in generation {found}; "
          f"a perfect team could place {cap})")
    print(f"bag verified by re-simulation: {'yes' if ok else 'NO'} ({message})")
    print("outputs:")
    for name, what in (("fitness.png", "fitness per generation"), ("arena.png", "the fittest team's arena at the end of a recorded lifetime"),
                       ("bag", "MCAP bag: gacc info / gacc replay / gacc render"), (BEST_TEAM, "fittest team's weights"),
                       (LOG, "one line per generation"), (CHECKPOINT, "resume with gacc evolve --resume")):
        print(f"  {out / name}  ({what})")
    return 0 if ok else 1
