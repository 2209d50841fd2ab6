"""A paper-scale CONE generation (environment 9, team 50, 10 x 1000 iterations, Table 1's
population, 2 workers) timed with this checkout's code under each kernel version and with an
older revision's code, the three interleaved round by round so that they share the machine's load.

    python benchmarks/generation_against.py REV [--rounds 2]

REV is checked out into a temporary git worktree (removed at the end); each round starts one
process per code, which compiles or loads its kernels, runs a warm-up generation and times 3.
Prints each process's three generation times in seconds.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ONE = """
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


def _time(code: Path, *kernel: str) -> str:
    env = {**os.environ, "PYTHONPATH": str(code)}
    return subprocess.run([sys.executable, "-c", ONE, *kernel], env=env, cwd=code, check=True,
                          capture_output=True, text=True).stdout.strip()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("rev")
    ap.add_argument("--rounds", type=int, default=2)
    a = ap.parse_args()
    old = Path(tempfile.mkdtemp(prefix="gacc-rev-")) / "tree"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(old), a.rev], check=True,
                   capture_output=True)
    try:
        for r in range(a.rounds):
            print(f"round {r + 1}: {a.rev} {_time(old)} | kernel 1 {_time(ROOT, '1')} | kernel 2 {_time(ROOT, '2')}",
                  flush=True)
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(old)], check=False)


if __name__ == "__main__":
    main()
