"""Batch world vs pymunk world with contacts: same distributions over 50 seeds."""

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.analysis.studies.sim2sim import compare, samples
from gacc_ros.core import layout as F

pytestmark = [pytest.mark.fast]

SEEDS = np.arange(50)
TEAM = 50
PARAMS = P.merge(P.defaults(), {"epochs": 1, "iterations": 200})
# one per registered controller (waiters alone place next to nothing: how far they go instead)
METRIC = {"heuristic": "fitness", "random": "near_obstacle", "sensed": "moved", "dropper": "fitness",
          "fetcher": "fitness", "waiter": "moved"}
CASES = [(env, ctrl, METRIC[ctrl]) for env in ("1", "4", "10") for ctrl in F.CONTROLLER_KINDS]


@pytest.mark.slow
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
