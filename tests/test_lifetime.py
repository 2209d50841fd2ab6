"""Whole lifetimes: determinism, the heuristic baseline, and batch vs pymunk worlds."""

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.evaluation import BatchEvaluator, PoolEvaluator, PymunkEvaluator
from gacc_ros.task import environments
from gacc_ros.core import layout as F
from gacc_ros.world import batch, pymunk_world
from gacc_ros.world.state import new_epoch

pytestmark = [pytest.mark.fast]


def short(**kw):
    return P.merge(P.defaults(), {"epochs": 2, "iterations": 60, **kw})


def random_teams(T, n, seed=0):
    return np.random.default_rng(seed).uniform(-1, 1, (T, n, 4, 24))


def record(evaluator, teams, seeds, kinds=None):
    recs = []
    result = evaluator.evaluate(teams, seeds, kinds=kinds, on_epoch=lambda e, start, rec: recs.append(rec))
    return result, recs


def test_same_seed_same_lifetime_step_by_step_and_other_seeds_differ():
    params = short()
    teams = random_teams(2, 8)
    runs = [record(PymunkEvaluator("4", 8, params), teams, np.array([3, 3])) for _ in range(2)]
    (r1, rec1), (r2, rec2) = runs
    for a, b in zip(rec1, rec2):
        for field in ("pose", "actions", "outputs", "inputs", "setting", "carrying", "blocks", "placed"):
            np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
    np.testing.assert_array_equal(r1.fitness, r2.fitness)
    np.testing.assert_array_equal(r1.behaviour, r2.behaviour)
    # the two teams share a seed, not weights; a different seed moves the same team elsewhere
    r3, rec3 = record(PymunkEvaluator("4", 8, params), teams, np.array([3, 4]))
    np.testing.assert_array_equal(rec3[0].pose[0], rec1[0].pose[0])
    assert not np.array_equal(rec3[0].pose[1], rec1[0].pose[1])


def test_each_robot_is_credited_with_the_blocks_it_placed():
    params = P.merge(P.defaults(), {"epochs": 2, "iterations": 400})
    result = BatchEvaluator("4", 10, params).evaluate(np.zeros((2, 10, 4, 24)), np.array([1, 2]),
                                                      kinds=F.KIND_HEURISTIC)
    per_robot = result.robot_fitness * 2  # blocks per epoch -> blocks in the lifetime
    np.testing.assert_array_equal(per_robot, np.round(per_robot))
    np.testing.assert_array_equal(per_robot.sum(axis=1), result.placed.sum(axis=1))
    assert (per_robot > 0).sum() >= 5  # shared out over several robots, not all to one
    np.testing.assert_array_equal(result.credit(False), np.repeat(result.fitness[:, None], 10, axis=1))
    shaping = BatchEvaluator("shape-4", 1, params).evaluate(random_teams(2, 1), np.array([1, 2]))
    np.testing.assert_array_equal(shaping.credit(True)[:, 0], shaping.fitness)  # no per-robot measure there


def test_sensed_heuristic_places_only_the_type_its_sensors_and_gripper_start_on():
    # all start on A (I-7a's old default) under local pairs (I-3), so A alone can reach 22
    params = P.merge(P.defaults(), {"epochs": 1, "iterations": 1000, "initial_light": 1, "assembly_rule": 0})
    result = BatchEvaluator("4", 20, params).evaluate(np.zeros((2, 20, 4, 24)), np.array([1, 2]),
                                                      kinds=F.KIND_SENSED)
    assert (result.placed >= 10).all()  # it forages with the network's inputs alone
    assert result.stats["grips_b"].sum() == 0 and (result.placed <= 22).all()  # light and gripper stay on A
    privileged = BatchEvaluator("4", 20, params).evaluate(np.zeros((2, 20, 4, 24)), np.array([1, 2]),
                                                          kinds=F.KIND_HEURISTIC)
    assert privileged.stats["grips_b"].sum() > 0 and (privileged.placed > result.placed).all()


def test_heuristic_team_of_50_places_blocks_in_sequence_in_environment_1():
    params = P.merge(P.defaults(), {"epochs": 2})
    ev = BatchEvaluator("1", 50, params)
    result = ev.evaluate(np.zeros((3, 50, 4, 24)), np.array([1, 2, 3]), kinds=F.KIND_HEURISTIC)
    assert (result.placed > 0).all()
    assert result.fitness.mean() > 5


def _spread_state(env, params, n_side=2):
    cfg = F.make_cfg(params)
    n = n_side * n_side
    state = new_epoch(env, n, cfg, [7], 0, np.zeros((1, n), dtype=np.int64))
    grid = np.linspace(2.5, 7.5, n_side)
    state.rf[0, :, F.X] = np.repeat(grid, n_side)
    state.rf[0, :, F.Y] = np.tile(grid, n_side)
    return state, cfg


def test_batch_and_pymunk_trajectories_agree_without_contacts():
    env = environments.get("shape-1")  # no blocks
    params = short()
    state, cfg = _spread_state(env, params)
    n = state.rf.shape[1]
    teams = random_teams(1, n, seed=4)
    out = {}
    for name, fn in (("batch", lambda s, beh, sw: batch.run_epoch(s, cfg, env.rule, teams, 20, 2, beh, sw, True)),
                     ("pymunk", lambda s, beh, sw: pymunk_world.run_epoch(s, cfg, env.rule, params, teams, 20, beh, sw, True))):
        beh, sw = np.zeros((1, n, 8), dtype=np.int64), np.zeros((1, n), dtype=np.int64)
        out[name] = fn(state.copy(), beh, sw)[1]
    moved = np.abs(out["batch"].pose[0, -1, :, :2] - out["batch"].pose[0, 0, :, :2]).max()
    assert moved > 0.05  # the robots really travelled
    np.testing.assert_allclose(out["batch"].pose, out["pymunk"].pose, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(out["batch"].actions, out["pymunk"].actions)
    np.testing.assert_allclose(out["batch"].outputs, out["pymunk"].outputs, rtol=0, atol=1e-9)
    np.testing.assert_allclose(out["batch"].inputs, out["pymunk"].inputs, rtol=0, atol=1e-9)


def test_results_do_not_depend_on_batching_or_worker_processes():
    params = short(iterations=40, epochs=1)
    teams = random_teams(5, 10, seed=2)
    seeds = np.arange(10, 15)
    alone = BatchEvaluator("4", 10, params).evaluate(teams, seeds)
    split = BatchEvaluator("4", 10, params).evaluate(teams[2:], seeds[2:])
    with PoolEvaluator("4", 10, params, workers=2) as pool:
        pooled = pool.evaluate(teams, seeds)
    for a, b in ((alone[2:], split), (alone, pooled)):
        np.testing.assert_array_equal(a.fitness, b.fitness)
        np.testing.assert_array_equal(a.behaviour, b.behaviour)
        np.testing.assert_array_equal(a.switches, b.switches)
        for k in a.stats:
            np.testing.assert_array_equal(a.stats[k], b.stats[k])


def test_bad_team_arrays_are_refused():
    ev = BatchEvaluator("1", 4, short())
    with pytest.raises(ValueError, match="NaN"):
        ev.evaluate(np.full((1, 4, 4, 24), np.nan), np.array([1]))
    with pytest.raises(ValueError, match=r"\(T, n, 4, 24\)"):
        ev.evaluate(np.zeros((1, 4, 24)), np.array([1]))


@pytest.mark.parametrize("env", list(environments.registry()))
def test_every_registered_environment_runs_a_lifetime(env):
    spec = environments.get(env)
    n = spec.robots or 6
    result = BatchEvaluator(env, n, short(iterations=30, epochs=1)).evaluate(random_teams(2, n), np.array([1, 2]))
    assert result.fitness.shape == (2,) and np.isfinite(result.fitness).all()
    assert result.behaviour.sum() == 2 * n * 30  # one behaviour category per robot-iteration
    assert (result.placed <= spec.blocks).all()
