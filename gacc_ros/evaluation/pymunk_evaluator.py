"""The pymunk world as an Evaluator: the reference the batch world is checked against."""

from __future__ import annotations

from gacc_ros.evaluation.batch import BatchEvaluator
from gacc_ros.world import pymunk_world


class PymunkEvaluator(BatchEvaluator):
    """Same interface and semantics as BatchEvaluator; contacts by pymunk, one world at a time."""

    def _step(self, state, weights, behaviour, switches, record):
        return pymunk_world.run_epoch(state, self.cfg, self.environment.rule, self.params, weights,
                                      self.params["iterations"], behaviour, switches, record)
