"""The measurements behind I-3b, I-9a and I-17 (gacc_ros.analysis.studies.world_study)."""

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.analysis.studies import world_study as ws
from gacc_ros.core.actions import Behaviour

pytestmark = [pytest.mark.fast]


def test_reached_b_needs_one_action_under_one_type_choice_and_two_otherwise():
    b = np.zeros((3, 8), dtype=np.int64)
    b[0, Behaviour.DETECT_B] = 1
    b[1, Behaviour.DETECT_B] = b[1, Behaviour.GRIP_B] = 1
    b[2, Behaviour.GRIP_B] = 5
    assert ws.reached_b(b, 1).tolist() == [True, True, False]
    assert ws.reached_b(b, 0).tolist() == [False, True, False]


def test_the_sequence_rule_refuses_the_heuristic_more_than_local_pairs():
    params = P.merge(P.defaults(), {"epochs": 1, "iterations": 600})
    rows = ws.rule_binding(params, envs=["6"], lifetimes=2, controllers=("heuristic",))
    local, seq = sorted(rows, key=lambda r: r["rule"])
    assert seq["refused_per_epoch"] > local["refused_per_epoch"]
    assert seq["capacity"] == local["capacity"] == 60 and seq["table6_lesioned_50"] == 31


def test_random_networks_reach_b_far_more_often_with_one_type_choice():
    params = P.merge(P.defaults(), {"epochs": 1, "iterations": 300})
    rows = {r["type_choice"]: r for r in ws.reachability(params, teams=4, team_size=10) if r["initial_light"] == 1}
    assert rows[1]["reached_b"] > 10 * max(rows[0]["reached_b"], 0.005)


def test_threshold_moves_are_counted_between_generations():
    assert ws.moves([0.4, 0.4, 0.45, 0.45, 0.4, None]) == 2
