"""The open drop (I-9b) and provenance credit (E-17), by hand: each test fails under the old
reading (drop_reading 0, a drop closes the gripper) or the old credit (the placer only)."""

from __future__ import annotations

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.core import layout as F
from gacc_ros.evaluation.base import EvalResult
from tests.worlds import Bench

pytestmark = [pytest.mark.fast]

IDLE, GRIP, LIGHT_B = [0.5, 0.5, 0, 0], [0, 0, 0.9, 0], [0, 0, 0, 0.9]


@pytest.mark.parametrize("reading", [0, 1])
def test_after_an_open_drop_the_gripper_takes_the_next_block_but_not_the_released_one(reading):
    """Two A blocks 3 and 4 cm away: the gripper takes the closer, drops it where the robot
    stands; the next iteration an open gripper (reading 1) takes the other, a closed one nothing."""
    bench = Bench([(3.0, 3.0)], [(3.03, 3.0), (3.0, 3.04)], [0, 0], drop_reading=reading)
    bench.step([GRIP])
    assert bench.ri[0, F.CARRY] == 0
    bench.step([GRIP])  # holding: drops block 0 at (3, 3), where the robot stands
    assert bench.ri[0, F.CARRY] == -1 and bench.ri[0, F.N_DROPS] == 1
    assert bench.ri[0, F.GRIP] == (F.GRIP_A if reading else F.GRIP_CLOSED)
    bench.step([IDLE])
    assert bench.ri[0, F.CARRY] == (1 if reading else -1)


def test_the_released_block_is_barred_for_exactly_regrip_delay_iterations():
    """Dropped at t = 1 with a delay of 5: barred while t - 1 < 5, taken back at t = 6."""
    bench = Bench([(3.0, 3.0)], [(3.03, 3.0)], [0], drop_reading=1, regrip_delay=5)
    bench.step([GRIP])  # t = 0: grips
    bench.step([GRIP])  # t = 1: drops
    carried = []
    for _ in range(5):  # t = 2..6, the robot standing on the block, its gripper open
        bench.step([IDLE])
        carried.append(int(bench.ri[0, F.CARRY]))
    assert carried == [-1, -1, -1, -1, 0]


def _hand_on(reading=0, delay=50, drop_at=(5.0, 5.0)):
    """Robot 0 grips a B outside the zone, is put at drop_at and drops it there; robot 1 stands
    3 cm from that spot with its gripper open for B and takes it; a placement follows if it is
    in the zone (environment 1: the first block starts a structure)."""
    bench = Bench([(4.3, 5.0), (drop_at[0], drop_at[1] + 0.03)], [(4.32, 5.0)], [1], drop_reading=reading,
                  regrip_delay=delay)
    bench.step([LIGHT_B, LIGHT_B])  # both choose B (robot 1: no block within reach)
    bench.step([IDLE, IDLE])  # robot 0's open gripper takes the B, outside the zone
    assert bench.ri[0, F.CARRY] == 0 and bench.stats[F.ST_PLACED] == 0
    bench.rf[0, F.X], bench.rf[0, F.Y] = drop_at
    bench.step([GRIP, IDLE])  # robot 0 drops it; robot 1 gripped before it (robot order), so not yet
    bench.step([IDLE, IDLE])
    return bench


def test_a_block_dropped_in_the_zone_and_placed_by_another_robot_is_counted_for_the_dropper():
    bench = _hand_on()
    assert bench.stats[F.ST_PLACED] == 1
    assert (bench.ri[:, F.N_PLACED].tolist(), bench.ri[:, F.N_ASSISTS].tolist()) == ([0, 1], [1, 0])


def test_no_assist_for_a_drop_outside_the_zone_or_for_taking_back_ones_own_block():
    outside = _hand_on(drop_at=(3.0, 3.0))  # robot 1 takes it outside the zone: nothing placed yet
    assert outside.ri[1, F.CARRY] == 0 and outside.s.bi[0, 0, F.BDROPPER] == -1
    own = _hand_on(reading=1, delay=0)  # no bar: robot 0 (first in order) takes its block back
    assert own.ri[:, F.N_PLACED].tolist() == [1, 0] and own.ri[:, F.N_ASSISTS].tolist() == [0, 0]


def test_the_three_credits_by_hand():
    """Two robots, one lifetime of 2 epochs, team fitness 1.5: robot 0 placed 2 blocks
    (1 per epoch), robot 1 placed 1 and handed on 2 that robot 0 placed (1 per epoch)."""
    res = EvalResult(np.array([1.5]), np.array([[2, 1]]), np.zeros((1, 2, 8)), np.zeros((1, 2)), 1,
                     robot_fitness=np.array([[1.0, 0.5]]), robot_assists=np.array([[0.0, 1.0]]))
    assert res.credit(0).tolist() == [[1.5, 1.5]]
    assert res.credit(1).tolist() == [[1.0, 0.5]]
    assert res.credit(2, 0.5).tolist() == [[1.0, 1.0]]  # the placer-only credit ranks robot 1 last
    assert res[0:1].credit(2, 0.25).tolist() == [[1.0, 0.75]]


def test_credit_takes_its_names_from_files_and_flags_and_the_old_key_still_loads():
    from gacc_ros.cli._args import param

    assert param("credit")("provenance") == 2 and param("credit")("team") == 0
    assert P.merge(P.defaults(), {"individual_credit": 0})["credit"] == 0
    assert P.recorded({"individual_credit": 1})["drop_reading"] == 0  # files before I-9b dropped closed


def test_gacc_evolve_takes_credit_and_the_drop_reading_as_flags():
    from gacc_ros.cli import build_parser
    from gacc_ros.cli._args import params_from_args

    args = build_parser().parse_args(["evolve", "--method", "cone", "--env", "9", "--team", "3", "--out", "x",
                                      "--credit", "provenance", "--drop-reading", "1", "--provenance-weight", "0.25"])
    p = params_from_args(args)
    assert (p["credit"], p["drop_reading"], p["provenance_weight"]) == (2, 1, 0.25)


def test_a_lifetime_hands_the_assists_to_the_credit():
    """Fetchers in environment 9 drop refused blocks and take wanted ones in the zone: some of
    their placements are hand-ons, which the lifetime counts per robot and provenance pays."""
    from gacc_ros.evaluation.batch import BatchEvaluator

    params = P.merge(P.defaults(), {"epochs": 2, "iterations": 1000, "drop_reading": 1})
    ev = BatchEvaluator("9", 20, params)
    kinds = np.full((1, 20), F.KIND_FETCHER, dtype=np.int64)
    res = ev.evaluate(np.zeros((1, 20, 4, 24)), np.array([3]), kinds=kinds)
    assists, placed = res.robot_counts["assists"], res.robot_counts["placed"]
    assert 0 < assists.sum() <= placed.sum()
    np.testing.assert_array_equal(res.robot_assists, assists / 2)
    np.testing.assert_array_equal(res.credit(2, 0.5), placed / 2 + 0.25 * assists)


def test_the_committed_grids_world_is_unchanged_under_its_recorded_readings():
    """A committed fittest team (paper_length, CONE, env 9, run 0), re-tested on 3 of its test
    seeds with grid.json's parameters read as recorded (the readings added since take their old
    values), places exactly what its rows.csv says: the new fields change nothing old."""
    import csv
    import json
    from pathlib import Path

    from gacc_ros.evaluation.batch import BatchEvaluator
    from gacc_ros.io import weights as W

    root = Path(__file__).resolve().parent.parent / "docs" / "results" / "paper_length"
    run = root / "runs" / "cone" / "env9" / "team20" / "run00"
    params = P.recorded(json.loads((root / "grid.json").read_text())["params"])
    assert params["drop_reading"] == 0 and params["credit"] == 1
    rows = [r for r in csv.DictReader((run / "rows.csv").open()) if r["lesioned"] == "False"][:3]
    team, _ = W.load(run / "best_team.json")
    res = BatchEvaluator("9", 20, params).evaluate(np.repeat(team[None], 3, axis=0),
                                                   np.array([int(r["test_seed"]) for r in rows]))
    assert res.fitness.tolist() == [float(r["placed"]) for r in rows]
