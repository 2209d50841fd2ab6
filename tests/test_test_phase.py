"""Test phase (4.5), specialization fractions (5.2) and the lesion study (6.2) on tiny teams."""

from __future__ import annotations

import csv
import dataclasses

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.core import specialization as spec
from gacc_ros.analysis.protocol import test_phase as tp
from gacc_ros.analysis.protocol.lesion import lesion_kinds, run_lesion
from gacc_ros.cli import main
from gacc_ros.evaluation import make_evaluator
from gacc_ros.core import layout
from gacc_ros.core.actions import Behaviour

pytestmark = [pytest.mark.fast]

PARAMS = P.load(epochs=2, iterations=60, specialization_period=10)  # 6 activity periods an epoch
N = 4


@pytest.fixture(scope="module")
def evaluator():
    return make_evaluator("4", N, PARAMS)


@pytest.fixture(scope="module")
def team():
    return np.random.default_rng(5).uniform(-1, 1, (N, 4, 24))


def test_test_seeds_are_fixed_by_the_run_seed():
    a = tp.testing_seeds(7, 10)
    assert a.dtype == np.int64 and len(set(a.tolist())) == 10 and (a >= 0).all()
    np.testing.assert_array_equal(a, tp.testing_seeds(7, 10))
    np.testing.assert_array_equal(a[:4], tp.testing_seeds(7, 4))
    assert not np.array_equal(a, tp.testing_seeds(8, 10))


def test_test_phase_is_the_evaluator_on_the_test_seeds(evaluator, team):
    res = tp.run_test_phase(evaluator, team, run_seed=3, lifetimes=6, chunk=4)
    ref = evaluator.evaluate(np.broadcast_to(team, (6,) + team.shape), tp.testing_seeds(3, 6))
    np.testing.assert_array_equal(res.fitness, ref.fitness)
    np.testing.assert_array_equal(res.placed, ref.placed)
    s = spec.degree(ref.switches, ref.possible_switches)
    np.testing.assert_allclose(res.S, s)
    np.testing.assert_array_equal(res.labels, spec.labels(ref.behaviour, s, 0.5))
    # per robot over the whole test phase: pooled switches and counts
    pooled = ref.switches.sum(axis=0) / (6 * ref.possible_switches)
    np.testing.assert_allclose(res.robot_S, pooled)
    np.testing.assert_array_equal(res.robot_labels, spec.labels(ref.behaviour.sum(axis=0), pooled, 0.5))
    assert res.lifetimes == 6 and res.S.shape == (6, N)
    # the split into chunks changes nothing
    again = tp.run_test_phase(evaluator, team, run_seed=3, lifetimes=6, chunk=1)
    np.testing.assert_array_equal(again.fitness, res.fitness)
    np.testing.assert_array_equal(again.behaviour, res.behaviour)


def _fake(labels, cidle=None, kinds=None) -> tp.PhaseResult:
    labels = np.asarray(labels)
    n = len(labels)
    z = np.zeros((1, n))
    return tp.PhaseResult(
        fitness=np.zeros(1), placed=np.zeros((1, 1)), drops=np.zeros(1), behaviour=np.zeros((1, n, 8)),
        S=z, labels=labels[None], cidle=np.zeros((1, n), bool), robot_S=np.zeros(n), robot_labels=labels,
        robot_cidle=np.zeros(n, bool) if cidle is None else np.asarray(cidle),
        kinds=np.zeros(n, np.int64) if kinds is None else np.asarray(kinds), seeds=np.zeros(1, np.int64), seconds=0.0)


def test_emergence_fraction_of_teams():
    A, B, M, I, X = Behaviour.CARRY_A, Behaviour.CARRY_B, Behaviour.MOVE, Behaviour.IDLE, spec.NON_SPECIALISED
    teams = [_fake([A, M, X]), _fake([X, X, X]), _fake([B, I, I]), _fake([M, M, M], cidle=[True, False, False])]
    frac = tp.emergence(teams)
    assert frac["constructor"] == 0.5
    assert frac["mover"] == 0.5
    assert frac["idle"] == 0.25
    assert frac["constructor_idle"] == 0.25
    assert frac["any_specialised"] == 0.75
    assert frac["detector"] == 0.0
    counts = teams[2].team_counts()
    assert counts["constructor_b"] == 1 and counts["idle"] == 2 and counts["non_specialised"] == 0


def test_constructor_idle_rule():
    b = np.zeros((3, 8))
    b[0, [Behaviour.CARRY_A, Behaviour.IDLE, Behaviour.MOVE]] = [30, 30, 40]  # carry+idle 60%, each >= 10%
    b[1, [Behaviour.IDLE, Behaviour.MOVE]] = [60, 40]  # no carrying
    b[2, [Behaviour.CARRY_B, Behaviour.IDLE, Behaviour.MOVE]] = [30, 30, 40]
    s = np.array([0.1, 0.1, 0.7])  # the last is not specialised
    assert tp.constructor_idle(b, s).tolist() == [True, False, False]


def test_lesion_replaces_exactly_the_constructors(evaluator, team):
    base = tp.run_test_phase(evaluator, team, run_seed=11, lifetimes=3)
    none = dataclasses.replace(base, robot_labels=np.full(N, int(Behaviour.MOVE)))
    mask, same = run_lesion(evaluator, team, 11, none)
    assert not mask.any() and same is none  # nothing to lesion: the unlesioned test phase
    labels = np.array([Behaviour.CARRY_A, Behaviour.MOVE, Behaviour.CARRY_B, spec.NON_SPECIALISED])
    fake = dataclasses.replace(base, robot_labels=labels)
    kinds = lesion_kinds(fake)
    assert kinds.tolist() == [layout.KIND_HEURISTIC, 0, layout.KIND_HEURISTIC, 0]
    mask, les = run_lesion(evaluator, team, 11, fake)
    assert mask.tolist() == [True, False, True, False]
    assert les.kinds.tolist() == kinds.tolist() and les.S.shape == base.S.shape  # same team size
    np.testing.assert_array_equal(les.seeds, base.seeds)  # paired with the unlesioned lifetimes
    ref = evaluator.evaluate(np.broadcast_to(team, (3,) + team.shape), base.seeds, kinds=kinds)
    np.testing.assert_array_equal(les.fitness, ref.fitness)


def test_lifetime_rows_are_tidy(evaluator, team):
    res = tp.run_test_phase(evaluator, team, run_seed=1, lifetimes=3)
    rows = tp.lifetime_rows(res, {"method": "cone", "env": "4", "team": N}, lesioned=True, n_lesioned=2)
    assert [r["lifetime"] for r in rows] == [0, 1, 2]
    for k, r in enumerate(rows):
        assert r["lesioned"] is True and r["n_lesioned"] == 2 and r["placed"] == pytest.approx(res.fitness[k])
        assert sum(r[f"n_{name}"] for name in tp.LABEL_KEYS.values()) == N
    assert len(tp.robot_rows(res)) == N


def test_cli_test_phase_on_a_run_dir(tmp_path, capsys):
    from gacc_ros.evolution.start import RunSpec, start

    params = P.load(epochs=1, iterations=40, genotypes_per_population=8, generations=1)
    start(RunSpec("cone", "1", N, params, 3, 1), tmp_path / "run", progress=False)
    assert main(["test-phase", str(tmp_path / "run"), "--lifetimes", "3", "--lesion", "--out", str(tmp_path / "t")]) == 0
    out = capsys.readouterr().out
    assert "3 test lifetimes" in out and "lesioned team" in out
    with open(tmp_path / "t" / "test_rows.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 6 and {r["lesioned"] for r in rows} == {"True", "False"}
    assert main(["test-phase", str(tmp_path / "nope")]) == 2
    assert main(["test-phase", str(tmp_path / "run"), "--lifetimes", "0"]) == 2
