"""`gacc test-phase RUN_DIR`: the test phase (4.5) of a run's fittest team, optionally with the
lesion study (6.2): L lifetimes without evolution, task performance per lifetime, each robot's
S and label, the specializations that emerged.

    gacc test-phase runs/cone --lifetimes 100
    gacc test-phase runs/cone --lifetimes 100 --lesion --out runs/cone/test

RUN_DIR is a `gacc evolve` run directory (best_team.json; the parameters come from its
checkpoint.npz), or one run of an experiment folder (DIR/runs/METHOD/envE/teamN/runNN, which
keeps best_team.json and done.json; the parameters come from DIR/grid.json), committed
results included. Writes OUT/test_rows.csv (one row per lifetime, the columns of the grid's
results.csv) and OUT/test_robots.csv (one row per robot); OUT defaults to RUN_DIR.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from gacc_ros.errors import ConfigError, GaccError
from gacc_ros.evolution.rundir import BEST_TEAM, CHECKPOINT, DONE, SHAPED, SHAPING, read_done
from gacc_ros.cli import _args as A
from gacc_ros.validation.files import check_out_dir


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("test-phase", help="test a run's fittest team for L lifetimes (4.5), optionally lesioned (6.2)",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a gacc evolve run directory")
    p.add_argument("--lifetimes", type=A.lifetimes, default=100, metavar="L", help="test lifetimes [100, section 4.5]")
    p.add_argument("--lesion", action="store_true", help="also replace the constructors by the heuristic (6.2)")
    p.add_argument("--seed", type=A.seed, default=None, metavar="S", help="test seed [the run's seed]")
    p.add_argument("--workers", type=A.workers, default=1, metavar="W", help="evaluation processes")
    p.add_argument("--out", type=Path, default=None, metavar="DIR", help="output folder [RUN_DIR]")
    A.add_force(p)
    p.set_defaults(func=run)


WANTED = f"test-phase takes a gacc evolve run directory ({CHECKPOINT}, {BEST_TEAM}) or one run of an experiment"


def _run_record(run_dir: Path) -> dict:
    """The run record of RUN_DIR: its checkpoint's, or an experiment run's (done.json and the
    experiment's grid.json); a folder of another kind is named, with what is wanted instead."""
    from gacc_ros.evolution.checkpoint import read as read_checkpoint

    if not run_dir.is_dir():
        raise ConfigError(f"{run_dir}: no such run directory")
    if (run_dir / CHECKPOINT).exists():
        return read_checkpoint(run_dir)[0]
    if (run_dir / DONE).exists() and (run_dir / BEST_TEAM).exists():
        return _experiment_run(run_dir)
    raise ConfigError(f"{run_dir}: {_kind_of(run_dir)}; {WANTED}")


def _kind_of(folder: Path) -> str:
    """What a folder that is no run directory holds, and where its runs are if it has any."""
    if (folder / "metadata.yaml").exists() or any(folder.glob("*.mcap")):
        return f"a bag, not a run directory (the run that recorded it is the folder above it, {folder.parent})"
    if (folder / SHAPING).exists():
        return (f"a shaping run (gacc shape), not an evolution; its controller {folder / SHAPED} "
                f"starts one with gacc evolve --shaped")
    runs = sorted(folder.glob("runs/*/env*/team*/run*"))
    if (folder / "grid.json").exists() or runs:
        example = f", e.g. {runs[0]}" if runs else ""
        return f"an experiment folder; give one of its runs{example}"
    return f"not a run directory (no {CHECKPOINT}, no {BEST_TEAM} with {DONE})"


def _experiment_run(run_dir: Path) -> dict:
    """The run record of an experiment run: its spec from done.json, the parameters from the
    experiment's grid.json (DIR/runs/METHOD/envE/teamN/runNN)."""
    import json

    from gacc_ros.experiment.grid import GRID_FILE
    from gacc_ros.validation.files import read_text

    grid_file = run_dir.resolve().parents[4] / GRID_FILE if len(run_dir.resolve().parents) > 4 else None
    if grid_file is None or not grid_file.exists():
        raise ConfigError(f"{run_dir}: an experiment run whose experiment's {GRID_FILE} is missing "
                          f"(looked for {grid_file}); {WANTED}")
    done = read_done(run_dir / DONE)
    try:
        spec = done["spec"]
        run = {"method": spec["method"], "env": str(spec["env"]), "team_size": int(spec["team"]),
               "seed": int(spec["seed"]), "log": [{}] * int(done.get("generations", 0))}
    except (ValueError, KeyError, TypeError):
        raise ConfigError(f"{run_dir / DONE}: not an experiment run's marker (spec, generations)") from None
    try:
        params = json.loads(read_text(grid_file, "grid file"))["params"]
    except (ValueError, KeyError, TypeError):
        raise ConfigError(f"{grid_file}: not an experiment's grid file (no 'params')") from None
    from gacc_ros import params as P

    return {**run, "params": P.recorded(params, f"{grid_file}: its parameters")}


def run(args: argparse.Namespace) -> int:
    from gacc_ros import params as P
    from gacc_ros.analysis.writers import write_csv
    from gacc_ros.experiment.grid import columns
    from gacc_ros.analysis.protocol.lesion import run_lesion
    from gacc_ros.analysis.protocol.test_phase import LABEL_KEYS, lifetime_rows, robot_rows, run_test_phase
    from gacc_ros.evaluation import make_evaluator
    from gacc_ros.evolution.run import best_team_path
    from gacc_ros.evolution.rundir import check_best_team
    from gacc_ros.task.capacity import max_placeable

    run_info = _run_record(args.run_dir)
    team, meta = check_best_team(best_team_path(args.run_dir), run_info)
    params = run_info["params"]
    env, n = str(run_info["env"]), int(team.shape[0])
    A.check_batch(n, args.lifetimes, "--lifetimes")
    out = check_out_dir(args.out or args.run_dir)
    A.check_replacing([out / "test_rows.csv", out / "test_robots.csv"], args.force)
    seed = int(run_info["seed"] if args.seed is None else args.seed)
    thr = params["specialization_threshold"]
    mp, exact = max_placeable(env)
    common = {"method": run_info["method"], "env": env, "team": n, "run": "", "seed": seed,
              "generations": len(run_info.get("log", [])), "population": P.population_size(params, n),
              "epochs": params["epochs"], "iterations": params["iterations"], "best_fitness": meta["fitness"],
              "max_placeable": mp, "max_placeable_exact": exact}
    ev = make_evaluator(env, n, params, workers=args.workers)
    try:
        base = run_test_phase(ev, team, seed, args.lifetimes, threshold=thr, progress=True)
        rows = lifetime_rows(base, {**common, "test_seconds": round(base.seconds, 3)}, False, 0, thr)
        robots = [{"lesioned": False, **r} for r in robot_rows(base)]
        results = [("fittest team", base, 0)]
        if args.lesion:
            mask, les = run_lesion(ev, team, seed, base, progress=True)
            rows += lifetime_rows(les, {**common, "test_seconds": round(les.seconds, 3)}, True, int(mask.sum()), thr)
            robots += [{"lesioned": True, **r} for r in robot_rows(les)]
            results.append(("lesioned team", les, int(mask.sum())))
    finally:
        ev.close()
    write_csv(out / "test_rows.csv", rows, columns())
    try:
        write_csv(out / "test_robots.csv", robots)
    except GaccError:  # a full disk: both tables or neither, never rows without their robots
        (out / "test_rows.csv").unlink(missing_ok=True)
        raise
    print(f"{common['method']} on env {env}, {n} robots, {args.lifetimes} test lifetimes "
          f"(most placeable per epoch: {mp}{'' if exact else ' (lower bound)'}):")
    for name, res, k in results:
        counts = {LABEL_KEYS.get(code, code): 0 for code in LABEL_KEYS}
        counts.update({k2: v for k2, v in res.team_counts().items()})
        shown = ", ".join(f"{k2} {v}" for k2, v in counts.items() if v)
        extra = f" ({k} constructors replaced by the heuristic)" if name == "lesioned team" else ""
        print(f"  {name}{extra}: placed {res.fitness.mean():.3f} +- {res.fitness.std(ddof=1) if res.lifetimes > 1 else 0:.3f} "
              f"blocks per epoch; robots: {shown}")
        emerged = [g for g, v in res.emerged().items() if v and g != "any_specialised"]
        print(f"    specializations that emerged: {', '.join(emerged) or 'none'}")
    print(f"outputs: {out / 'test_rows.csv'}, {out / 'test_robots.csv'}")
    return 0
