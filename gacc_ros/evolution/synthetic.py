"""Moved to gacc_ros.evaluation.synthetic (an evaluator, below evolution); kept for old imports."""

from gacc_ros.evaluation.synthetic import NAME, SyntheticEvaluator

__all__ = ["NAME", "SyntheticEvaluator"]
