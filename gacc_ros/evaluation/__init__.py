"""Evaluators: team genotypes and seeds in, fitness out (docs/architecture.md)."""

from __future__ import annotations

from gacc_ros.evaluation.base import EvalResult, Evaluator
from gacc_ros.evaluation.batch import BatchEvaluator, PoolEvaluator
from gacc_ros.evaluation.reference import PymunkEvaluator

# name -> factory(env, team_size, params, workers)
REGISTRY = {
    "batch": lambda env, n, params, workers=1: BatchEvaluator(env, n, params) if workers <= 1 else PoolEvaluator(env, n, params, workers),
    "pymunk": lambda env, n, params, workers=1: PymunkEvaluator(env, n, params),
}


def make_evaluator(env: str, team_size: int, params: dict, workers: int = 1, kind: str = "batch") -> Evaluator:
    """The evaluator for an environment; `workers` > 1 spreads the batch world over processes."""
    return REGISTRY[kind](env, team_size, params, workers)


__all__ = ["EvalResult", "Evaluator", "BatchEvaluator", "PoolEvaluator", "PymunkEvaluator", "make_evaluator", "REGISTRY"]
