"""The environment "synthetic" and its evaluator (REGISTRY kind "target"): a tiny
deterministic stand-in for tests and smoke runs of the algorithms without a simulator. Not the GACC task: fitness rewards closeness to a fixed
target team, plus seed-dependent noise; behaviour counts and action switches are smooth
functions of the weights, so specialization labels vary between controllers.
A (team, seed) pair always gives the same result, in any batch.
"""

from __future__ import annotations

import numpy as np

from gacc_ros.evaluation.base import Closing, EvalResult

ENV = "synthetic"  # the environment's name (no entry of task.environments: it has no world)
KIND = "target"  # the evaluator's REGISTRY name: fitness is closeness to a fixed target team


class SyntheticEvaluator(Closing):
    env = ENV

    def __init__(self, team_size: int, params: dict, noise: float = 0.05):
        self.params = dict(params)
        self.n = team_size
        self.noise = noise
        self.epochs, self.iterations = params["epochs"], params["iterations"]
        self.target = np.random.default_rng(12345).uniform(-0.5, 0.5, (4, 24))

    def evaluate(self, teams: np.ndarray, seeds: np.ndarray) -> EvalResult:
        teams = np.asarray(teams, dtype=np.float64)
        T, n = teams.shape[:2]
        dist = ((teams - self.target) ** 2).mean(axis=(2, 3))  # (T, n)
        noise = np.array([np.random.default_rng(int(s)).standard_normal() for s in seeds])
        placed = np.empty((T, self.epochs))
        placed[:] = (10.0 * np.exp(-dist.mean(axis=1)) + self.noise * noise)[:, None]
        flat = teams.reshape(T, n, 96)
        logits = 4.0 * flat[..., :96].reshape(T, n, 8, 12).mean(axis=-1)
        prob = np.exp(logits - logits.max(axis=-1, keepdims=True))
        prob /= prob.sum(axis=-1, keepdims=True)
        total = self.epochs * self.iterations
        behaviour = np.floor(prob * total).astype(np.int64)
        possible = self.epochs * max(1, self.iterations - 1)
        switches = np.round(possible / (1.0 + np.exp(-3.0 * flat[..., 0]))).astype(np.int64)
        return EvalResult(placed.mean(axis=1), placed, behaviour, switches, possible, {})
