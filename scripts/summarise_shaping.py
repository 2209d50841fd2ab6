"""The shaping page's table (docs/results/roles/shaping.md): for each kept shaped controller
(docs/results/roles/shaping/seed<S>.json, 16 restarts) and its restart 0 (seed<S>_restart0.json,
the single chain), the test of 3.4's measure: cloned over 20 robots in environment 4, 10
lifetimes of 2 x 1000 iterations, seeds 0-9.

    python scripts/summarise_shaping.py      # prints the table's rows and the chain counts
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from gacc_ros import params as P
from gacc_ros.evaluation.batch import BatchEvaluator
from gacc_ros.io import weights as W

HERE = Path(__file__).resolve().parent.parent / "docs" / "results" / "roles" / "shaping"


def cloned_test(path: Path) -> float:
    w, _ = W.load(path)
    w = w[0] if w.ndim == 3 else w
    params = P.merge(P.defaults(), {"epochs": 2, "iterations": 1000})
    teams = np.repeat(np.repeat(w[None, None], 20, axis=1), 10, axis=0)
    return float(BatchEvaluator("4", 20, params).evaluate(teams, np.arange(10)).fitness.mean())


def main() -> None:
    scores = []
    for path in sorted(HERE.glob("seed[0-9].json")):
        seed = path.stem.removeprefix("seed")
        meta = json.loads(path.read_text())["meta"]
        scores += meta["validation"]
        single = cloned_test(HERE / f"seed{seed}_restart0.json")
        print(f"| {seed} | {single:.2f} | {meta['restart']}, {meta['validation'][meta['restart']]:.1f} | "
              f"{cloned_test(path):.2f} |")
    print(f"\nchains: {len(scores)}, validating at 15 or more: {sum(v >= 15 for v in scores)}, "
          f"range {min(scores):.1f}-{max(scores):.1f}")


if __name__ == "__main__":
    main()
