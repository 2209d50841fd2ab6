"""Evaluators: team genotypes and seeds in, fitness out (docs/architecture.md).

REGISTRY holds every evaluator by name; tests/test_contracts.py runs over each entry. The
graph evaluator (gacc_ros.nodes.graph_evaluator) needs a ROS node, so the evolution manager
makes it itself; it follows the same protocol.
"""

from __future__ import annotations

from gacc_ros.evaluation.base import EvalResult, Evaluator
from gacc_ros.evaluation.batch import BatchEvaluator, PoolEvaluator
from gacc_ros.evaluation.pymunk_evaluator import PymunkEvaluator
from gacc_ros.errors import ConfigError
from gacc_ros.evaluation.synthetic import ENV as SYNTHETIC, KIND as TARGET, SyntheticEvaluator

# name -> factory(env, team_size, params, workers)
REGISTRY = {
    "batch": lambda env, n, params, workers=1: BatchEvaluator(env, n, params) if workers <= 1 else PoolEvaluator(env, n, params, workers),
    "pymunk": lambda env, n, params, workers=1: PymunkEvaluator(env, n, params),
    TARGET: lambda env, n, params, workers=1: SyntheticEvaluator(n, params),
}


def make_evaluator(env: str, team_size: int, params: dict, workers: int = 1, kind: str | None = None) -> Evaluator:
    """The evaluator for an environment: `kind` names a REGISTRY entry (default: "target" for
    the environment "synthetic", which has no world, else "batch"); `workers` > 1 spreads the
    batch world over processes."""
    default = TARGET if str(env) == SYNTHETIC else "batch"
    kind = kind or default
    if (kind == TARGET) != (default == TARGET):
        raise ConfigError(f"evaluator '{kind}' cannot evaluate environment '{env}' (it takes '{default}')")
    return REGISTRY[kind](env, team_size, params, workers)


__all__ = ["SYNTHETIC", "TARGET", "EvalResult", "Evaluator", "BatchEvaluator", "PoolEvaluator", "PymunkEvaluator", "SyntheticEvaluator",
           "make_evaluator", "REGISTRY"]
