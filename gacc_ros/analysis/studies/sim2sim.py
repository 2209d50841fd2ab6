"""Sim-to-sim check: do the batch world and the pymunk world give the same fitness
distributions when contacts matter? (the worlds differ only in contact resolution)"""

from __future__ import annotations

import numpy as np
from scipy import stats

from gacc_ros.evaluation import BatchEvaluator, PymunkEvaluator
from gacc_ros.core import layout

CONTROLLERS = layout.CONTROLLER_KINDS


def samples(world: str, env: str, controller: str, team: int, seeds, params, metric: str = "fitness") -> np.ndarray:
    """One value per seed: the lifetime fitness, or the mean over epochs of a statistic
    (random teams place nothing, so for them time spent near obstacles is what contacts change)."""
    cls = BatchEvaluator if world == "batch" else PymunkEvaluator
    ev = cls(env, team, params)
    teams = np.zeros((len(seeds), ev.team_size, 4, 24))
    result = ev.evaluate(teams, np.asarray(seeds), kinds=CONTROLLERS[controller])
    return result.fitness if metric == "fitness" else result.stats[metric].mean(axis=1)


def compare(a: np.ndarray, b: np.ndarray, rel_tol: float = 0.15, alpha: float = 0.01) -> dict:
    """Agreement of two samples: a two-sample KS test and the relative gap between means.

    They agree when the KS test does not reject at `alpha` and the means differ by at most
    rel_tol of the larger mean (plus half a block, so near-zero fitness is not over-read).
    """
    ks = stats.ks_2samp(a, b)
    gap = abs(float(a.mean()) - float(b.mean()))
    allowed = rel_tol * max(float(a.mean()), float(b.mean())) + 0.5
    return {"mean_a": float(a.mean()), "mean_b": float(b.mean()), "std_a": float(a.std()), "std_b": float(b.std()),
            "ks_p": float(ks.pvalue), "mean_gap": gap, "allowed_gap": allowed,
            "agree": bool(ks.pvalue >= alpha and gap <= allowed)}
