"""The spine's contracts over every registry entry: every registered evaluator (and the
process pool behind "batch" with workers > 1) and every registered method.

Evaluators: same (team, seed) -> same result, in any batch; the documented shapes; close()
and context-manager use. Methods: ask/tell shapes, tell returning the generation's metrics
only after its last round, same seed -> same asks.
"""

from __future__ import annotations

import numpy as np
import pytest

from gacc_ros.world import versions
from gacc_ros import params as P
from gacc_ros.evaluation import REGISTRY, SYNTHETIC, TARGET, EvalResult, make_evaluator
from gacc_ros.evolution import registry
from gacc_ros.evolution.base import run_generation

pytestmark = [pytest.mark.fast]

PARAMS = P.load(epochs=2, iterations=15, genotypes_per_population=12)
N = 3
METRICS = {"generation", "best", "mean", "best_ever", "gst", "sst", "inter", "intra"}

# (registry name, workers): every entry, and "batch" over two worker processes
EVALUATORS = [(name, 1) for name in REGISTRY] + [("batch", 2)]


def _env(name: str) -> str:
    return SYNTHETIC if name == TARGET else "1"


def _teams(T: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-1, 1, (T, N, 4, 24))


def _same(a: EvalResult, b: EvalResult) -> bool:
    return (np.array_equal(a.fitness, b.fitness) and np.array_equal(a.placed, b.placed)
            and np.array_equal(a.behaviour, b.behaviour) and np.array_equal(a.switches, b.switches)
            and a.possible_switches == b.possible_switches and a.stats.keys() == b.stats.keys()
            and all(np.array_equal(a.stats[k], b.stats[k]) for k in a.stats)
            and (a.robot_fitness is None) == (b.robot_fitness is None)
            and (a.robot_fitness is None or np.array_equal(a.robot_fitness, b.robot_fitness)))


@pytest.mark.parametrize("kernel", sorted(versions.VERSIONS))
@pytest.mark.parametrize("name, workers", EVALUATORS)
def test_evaluator_contract(name, workers, kernel):
    teams, seeds = _teams(4), np.array([5, 6, 5, 9])
    with make_evaluator(_env(name), N, {**PARAMS, "kernel": kernel}, workers=workers, kind=name) as ev:
        whole = ev.evaluate(teams, seeds)
        again = ev.evaluate(teams, seeds)
        parts = EvalResult.concatenate([ev.evaluate(teams[:1], seeds[:1]), ev.evaluate(teams[1:], seeds[1:])])
        other = ev.evaluate(teams[:1], np.array([7]))
    E = int(PARAMS["epochs"])
    assert whole.fitness.shape == (4,) and whole.placed.shape == (4, E)
    assert whole.behaviour.shape == (4, N, 8) and whole.switches.shape == (4, N)
    assert _same(whole, again) and _same(whole, parts)  # same (team, seed): same result, in any batch
    assert not _same(whole[0], other)  # another seed: another lifetime
    ev.close()  # closing again is harmless


@pytest.mark.parametrize("method", registry.names())
def test_method_ask_tell_contract(method):
    algo, twin = (registry.create(method, N, PARAMS, 3) for _ in range(2))
    with make_evaluator(SYNTHETIC, N, PARAMS) as ev:
        for generation in range(2):
            rounds = 0
            while True:
                teams, seeds = algo.ask()
                twin_teams, twin_seeds = twin.ask()
                assert teams.dtype == np.float64 and teams.ndim == 4 and teams.shape[1:] == (N, 4, 24)
                assert seeds.dtype == np.int64 and seeds.shape == (teams.shape[0],)
                assert np.array_equal(teams, twin_teams) and np.array_equal(seeds, twin_seeds)
                result = ev.evaluate(teams, seeds)
                metrics = algo.tell(result)
                assert twin.tell(result) == metrics
                rounds += 1
                if metrics is not None:
                    break
                assert not algo.done_generation
            assert rounds == 2 and algo.done_generation and algo.generation == generation + 1
            assert set(metrics) >= METRICS and metrics["generation"] == generation + 1  # numbered from 1
            assert metrics == algo.summary and metrics is not algo.summary  # a copy


@pytest.mark.parametrize("method", registry.names())
def test_run_generation_is_the_ask_tell_loop(method):
    by_hand, by_loop = (registry.create(method, N, PARAMS, 8) for _ in range(2))
    with make_evaluator(SYNTHETIC, N, PARAMS) as ev:
        while by_hand.tell(ev.evaluate(*by_hand.ask())) is None:
            pass
        metrics, result, lifetimes = run_generation(by_loop, ev.evaluate)
    assert metrics == by_hand.summary and lifetimes == by_loop.summary["lifetimes"]
    assert isinstance(result, EvalResult)
    assert all(np.array_equal(v, by_hand.state()[k]) for k, v in by_loop.state().items())


@pytest.mark.parametrize("method", registry.names())
def test_a_generations_metrics_count_its_last_rounds_drops(method):
    """'drops' in generations.jsonl: blocks dropped per lifetime in the generation's last round
    (random networks drop none, so each round's real result gets known drop counts)."""
    algo = registry.create(method, N, PARAMS, 5)
    with make_evaluator("4", N, PARAMS) as ev:
        metrics = None
        while metrics is None:
            result = ev.evaluate(*algo.ask())
            T, E = result.stats["drops"].shape
            result.stats["drops"] = np.arange(T * E, dtype=np.float64).reshape(T, E)
            metrics = algo.tell(result)
    assert metrics["drops"] == pytest.approx(np.arange(T * E).reshape(T, E).sum(axis=1).mean())
