"""Evaluators over the batch world: in-process, and a process pool over all cores."""

from __future__ import annotations

import contextlib
import os
import signal
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from gacc_ros import _numba_cache
from gacc_ros.evaluation.base import Closing, EvalResult
from gacc_ros.evaluation.lifetime import check_teams, run_lifetimes
from gacc_ros.task import environments
from gacc_ros.core import layout
from gacc_ros.world import batch


class BatchEvaluator(Closing):
    """Every team of a call advances together in one compiled loop.

    kinds (T, n) or (n,), optional: controller kind per robot (layout.KIND_*); default: networks.
    The first call in a process may compile the world (_numba_cache.compiling says so).
    """

    announce = True  # a pool's workers leave that to the pool, and the pool's local evaluator

    def __init__(self, env_name: str, team_size: int, params: dict):
        self.env = str(env_name)
        self.environment = environments.get(env_name)
        self.team_size = environments.team_size(env_name, team_size, "evaluator")
        self.params = dict(params)
        self.cfg = layout.make_cfg(self.params)

    def _step(self, state, weights, behaviour, switches, record):
        return batch.run_epoch(state, self.cfg, self.environment.rule, weights, self.params["iterations"],
                               self.params["contact_iterations"], behaviour, switches, record)

    def evaluate(self, teams, seeds, kinds=None, on_epoch=None) -> EvalResult:
        teams, seeds = check_teams(teams, seeds, self.team_size)
        kinds = _kinds(kinds, teams.shape[:2])
        with _first_call(self, self.announce):
            return run_lifetimes(self.environment, self.params, self.cfg, teams, seeds, kinds, self._step, on_epoch)


KERNELS = "the batch world's kernels (sensors, network, actions, contacts, assembly)"


def _first_call(evaluator, announce: bool):
    """_numba_cache.compiling around an evaluator's first call, nothing around the others."""
    if not announce or getattr(evaluator, "_called", False):
        return _NOTHING
    evaluator._called = True
    return _numba_cache.compiling("batch", KERNELS) if not _numba_cache.compiled("batch") else _NOTHING


_NOTHING = contextlib.nullcontext()


def _kinds(kinds, shape) -> np.ndarray:
    if kinds is None:
        return np.zeros(shape, dtype=np.int64)
    return np.broadcast_to(np.asarray(kinds, dtype=np.int64), shape).copy()


# Several chunks a worker, taken as workers come free: on a shared machine one worker's core
# may be slower, and one chunk each would make every call wait for it. A chunk costs one
# round trip and one run_lifetimes call (a few milliseconds), and a team's result does not
# depend on the split.
_CHUNKS_PER_WORKER = 4

_WORKER: BatchEvaluator | None = None


def _init_worker(env_name, team_size, params):
    global _WORKER
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the whole process group: the parent stops the pool
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    _WORKER = BatchEvaluator(env_name, team_size, params)
    _WORKER.announce = False


def _evaluate_chunk(teams, seeds, kinds):
    return _WORKER.evaluate(teams, seeds, kinds)


class PoolEvaluator(Closing):
    """The batch world split over worker processes; each team's result does not depend on the
    split, because a world only reads its own seed (determinism across process counts)."""

    def __init__(self, env_name: str, team_size: int, params: dict, workers: int | None = None):
        self.local = BatchEvaluator(env_name, team_size, params)
        self.local.announce = False
        self.env, self.params, self.team_size = self.local.env, self.local.params, self.local.team_size
        self.workers = max(1, workers or os.cpu_count() or 1)
        self._pool = ProcessPoolExecutor(self.workers, initializer=_init_worker,
                                         initargs=(env_name, team_size, params))

    def evaluate(self, teams, seeds, kinds=None) -> EvalResult:
        teams, seeds = check_teams(teams, seeds, self.team_size)
        kinds = _kinds(kinds, teams.shape[:2])
        chunks = np.array_split(np.arange(len(teams)), min(self.workers * _CHUNKS_PER_WORKER, len(teams)))
        first = _first_call(self, True)
        with first:
            if first is not _NOTHING:  # compile once here; the workers then load the kernels from the cache
                self.local.evaluate(teams[:1], seeds[:1], kinds[:1])
            futures = [self._pool.submit(_evaluate_chunk, teams[c], seeds[c], kinds[c]) for c in chunks if len(c)]
            return EvalResult.concatenate([f.result() for f in futures])

    def close(self) -> None:
        self._pool.shutdown(cancel_futures=True)
