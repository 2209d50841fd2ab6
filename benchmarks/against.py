"""This checkout's code against an older revision's, interleaved round by round so that both
share the machine's load.

    python benchmarks/against.py REV generation [--rounds 2]
    python benchmarks/against.py REV pool [--rounds 2]
    python benchmarks/against.py REV lifetime [--rounds 3]
    python benchmarks/against.py REV recording [--rounds 3]

generation: a paper-scale CONE generation (environment 9, team 50, 10 x 1000 iterations,
Table 1's population, 2 workers) under each kernel version of this checkout and under REV's
code; each process compiles or loads its kernels, runs a warm-up generation and prints the
seconds of 3 more. pool: the batch pool, 2 processes, 64 worlds of 100 robots in environment
10 (random-weight teams, 1 x 500 iterations), likewise; prints M robot-steps/s of 3 calls
after a warm-up. lifetime: an evolved team at work, the team-50 grid's CONE run 0 in
environment 9, 8 worlds x 2 epochs x 1000 iterations in one process, REV's code under kernels 1
and 2 (REV must know the parameter `kernel`) and this checkout's under each of its versions; prints ns a robot-step, the fastest of 5. recording: bench_bag's recorded lifetime (this checkout's benchmark, run
on each revision's package); prints the recorded lifetime's multiple of its simulation, min
and median of 40 rounds. REV is checked out into a temporary git worktree, removed at the end.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from gacc_ros.world.versions import VERSIONS

ROOT = Path(__file__).resolve().parents[1]
KERNELS = tuple(str(k) for k in sorted(VERSIONS))  # this checkout's kernel versions
GENERATION = """
import sys, time
from gacc_ros import params as P
from gacc_ros.evaluation import PoolEvaluator
from gacc_ros.evolution import registry
from gacc_ros.evolution.base import run_generation
extra = {"epochs": 10, "iterations": 1000, **({"kernel": int(sys.argv[1])} if len(sys.argv) > 1 else {})}
params = P.merge(P.defaults(), extra)
algo, pool = registry.create("cone", 50, params, 0), PoolEvaluator("9", 50, params, workers=2)
run_generation(algo, pool.evaluate)
times = []
for _ in range(3):
    t = time.perf_counter()
    run_generation(algo, pool.evaluate)
    times.append(time.perf_counter() - t)
pool.close()
print(" ".join(f"{t:.3f}" for t in times))
"""
POOL = """
import sys, time
import numpy as np
from gacc_ros import params as P
from gacc_ros.evaluation import PoolEvaluator
extra = {"epochs": 1, "iterations": 500, **({"kernel": int(sys.argv[1])} if len(sys.argv) > 1 else {})}
teams = np.random.default_rng(0).uniform(-1, 1, (64, 100, 4, 24))
pool = PoolEvaluator("10", 100, P.merge(P.defaults(), extra), workers=2)
pool.evaluate(teams[:2], np.arange(2))
rates = []
for _ in range(3):
    t = time.perf_counter()
    pool.evaluate(teams, np.arange(64))
    rates.append(64 * 100 * 500 / (time.perf_counter() - t) / 1e6)
pool.close()
print(" ".join(f"{r:.2f}" for r in rates))
"""
LIFETIME = f"""
import sys, time
import numpy as np
from gacc_ros import params as P
from gacc_ros.evaluation import BatchEvaluator
from gacc_ros.io import weights
team = weights.load({str(ROOT / "benchmarks")!r} + "/../docs/results/team50/runs/cone/env9/team50/run00/best_team.json")[0]
ev = BatchEvaluator("9", 50, P.merge(P.defaults(), {{"epochs": 2, "iterations": 1000, "kernel": int(sys.argv[1])}}))
teams = np.repeat(team[None], 8, axis=0)
ev.evaluate(teams, np.arange(8))
times = []
for _ in range(5):
    t = time.perf_counter()
    ev.evaluate(teams, np.arange(8))
    times.append(time.perf_counter() - t)
print(f"{{min(times) / (8 * 50 * 2000) * 1e9:.1f}}")
"""
RECORDING = f"""
import sys
sys.path.insert(0, {str(ROOT / "benchmarks")!r})
import bench_bag
r = bench_bag._recording_overhead(40)[1]
print(f"{{r['value']}}x (median {{r['median']}}x)")
"""


def _time(script: str, code: Path, *kernel: str) -> str:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(code), os.environ.get("PYTHONPATH")]))}
    out = subprocess.run([sys.executable, "-c", script, *kernel], env=env, cwd=code, capture_output=True, text=True)
    if out.returncode:
        raise SystemExit(f"against: {code}: {out.stderr.strip().splitlines()[-1] if out.stderr.strip() else out.returncode}")
    return out.stdout.strip()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("rev")
    ap.add_argument("what", choices=("generation", "pool", "lifetime", "recording"))
    ap.add_argument("--rounds", type=int, default=2)
    a = ap.parse_args()
    old = Path(tempfile.mkdtemp(prefix="gacc-rev-")) / "tree"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(old), a.rev], check=True,
                   capture_output=True)
    try:
        for r in range(a.rounds):
            if a.what in ("generation", "pool"):
                script = GENERATION if a.what == "generation" else POOL
                line = " | ".join([f"{a.rev} {_time(script, old)}"] + [f"kernel {k} {_time(script, ROOT, k)}" for k in KERNELS])
            elif a.what == "lifetime":
                runs = [(a.rev, old, k) for k in ("1", "2")] + [("this checkout", ROOT, k) for k in KERNELS]
                line = " | ".join(f"{who} kernel {k} {_time(LIFETIME, code, k)}" for who, code, k in runs)
            else:
                line = f"{a.rev} {_time(RECORDING, old)} | this checkout {_time(RECORDING, ROOT)}"
            print(f"round {r + 1}: {line}", flush=True)
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(old)], check=False)


if __name__ == "__main__":
    main()
