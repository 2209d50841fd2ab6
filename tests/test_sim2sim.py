"""Batch world vs pymunk world with contacts: same distributions over 50 seeds (issue 4)."""

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.analysis.sim2sim import compare, samples

SEEDS = np.arange(50)
TEAM = 50
PARAMS = P.merge(P.defaults(), {"epochs": 1, "iterations": 200})
CASES = [(env, ctrl, metric) for env in ("1", "4", "10")
         for ctrl, metric in (("heuristic", "fitness"), ("random", "near_obstacle"))]


@pytest.mark.parametrize("env,controller,metric", CASES)
def test_batch_and_pymunk_distributions_agree(env, controller, metric):
    a = samples("batch", env, controller, TEAM, SEEDS, PARAMS, metric)
    b = samples("pymunk", env, controller, TEAM, SEEDS, PARAMS, metric)
    result = compare(a, b)
    assert result["agree"], result
    assert a.std() > 0  # the seeds really give different lifetimes


def test_the_check_rejects_distributions_that_differ():
    heuristic = samples("batch", "4", "heuristic", 20, SEEDS, PARAMS, "moved")
    random = samples("pymunk", "4", "random", 20, SEEDS, PARAMS, "moved")
    assert not compare(heuristic, random)["agree"]
