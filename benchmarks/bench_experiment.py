"""Per-run cost at paper scale, and the projected wall time of the paper's full grid.

    python benchmarks/bench_experiment.py            # measure, write benchmarks/out/experiment.json, print
    python benchmarks/run.py experiment              # the same through `make bench`

Measured (CPU seconds of one single-threaded process on this machine, so that other load on
the machine does not inflate them; wall seconds are kept beside them): one real generation (evolution.start, checkpoint included)
of CONE and of CCGA at Table 1 sizes: team 50 and 100, 10000 / team genotypes per
population, lifetimes of 10 epochs x 1000 iterations, environment 10, the populations
started from uniform random genes. MESP and CONE-1/2/3 evaluate the same m + e lifetimes
per generation as CONE, so they take CONE's time. Environments 1-9 are scaled by the
measured cost of a lifetime in each environment relative to environment 10 (random teams of
100, 1 epoch of 1000 iterations).

Projection (gacc_ros.experiment.grid.project_paper_grid): the paper's grid, 3 methods + 3
ablations x 10 environments x teams 50, 100 x 20 runs x 100 generations, each run followed by
its 100-lifetime test phase (and the lesion's for CONE), one run per CPU, longest runs first.
Behaviour of evolved teams changes the cost of a lifetime somewhat (contacts, carrying);
random teams are the measured stand-in.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gacc_ros import params as P  # noqa: E402
from gacc_ros.experiment.grid import project_paper_grid  # noqa: E402

CLUSTERS = (2, 16, 64, 500)  # this machine ... the paper's 250 nodes x 2 CPUs


def _generation(method: str, env: str, team: int, params: dict) -> dict:
    from gacc_ros.evolution.start import RunSpec, start

    with tempfile.TemporaryDirectory() as tmp:
        t, c = time.perf_counter(), time.process_time()
        res = start(RunSpec(method, env, team, params, 1, 1), tmp, progress=False)
        seconds, cpu = time.perf_counter() - t, time.process_time() - c
    algo = res["algorithm"]
    lifetimes = int(algo.summary.get("lifetimes", 0)) or None
    # value: CPU seconds of this (single-threaded) process, which other load on the machine
    # does not inflate; wall_s: the wall time it took here
    return {"name": f"generation_{method}_team{team}", "value": round(cpu, 3), "unit": "s", "wall_s": round(seconds, 3),
            "method": method, "env": env, "team": team, "population": P.population_size(params, team),
            "epochs": params["epochs"], "iterations": params["iterations"], "lifetimes_per_generation": lifetimes}


def _env_costs(team: int = 100, lifetimes: int = 8) -> list[dict]:
    from gacc_ros.evaluation import make_evaluator

    params = P.load(epochs=1, iterations=1000)
    teams = np.random.default_rng(0).uniform(-1, 1, (lifetimes, team, 4, 24))
    out = []
    for env in map(str, range(1, 11)):
        ev = make_evaluator(env, team, params)
        ev.evaluate(teams[:1], np.arange(1))  # compile / warm
        c = time.process_time()
        ev.evaluate(teams, np.arange(lifetimes))
        s = (time.process_time() - c) / lifetimes
        out.append({"name": f"epoch_env{env}", "value": round(s, 4), "unit": "s", "env": env, "team": team,
                    "iterations": 1000})
    return out


def run() -> list[dict]:
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    params = P.load()  # Table 1: 10 epochs x 1000 iterations, 10000 / team genotypes per population
    records = _env_costs()
    for team in (50, 100):
        for method in ("cone", "ccga"):
            records.append(_generation(method, "10", team, params))
            print(f"  {records[-1]['name']}: {records[-1]['value']:.1f} s", file=sys.stderr, flush=True)
    for cpus in CLUSTERS:
        proj = project_paper_grid(records, cpus)
        records.append({"name": f"paper_grid_wall_{cpus}cpus", "value": round(proj["wall_hours"], 2), "unit": "h",
                        "cpus": cpus, "core_hours": round(proj["core_hours"], 1), "runs": proj["runs"],
                        "longest_run_hours": round(proj["longest_run_hours"], 2)})
    return records


if __name__ == "__main__":
    recs = run()
    out = Path(__file__).resolve().parent / "out"
    out.mkdir(exist_ok=True)
    (out / "experiment.json").write_text(json.dumps(recs, indent=1) + "\n")
    for r in recs:
        print(f"{r['name']:32s} {r['value']:>10} {r['unit']}")
