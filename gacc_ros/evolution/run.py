"""The generation loop (sections 2.4 step 8, 4.4): evaluate, log, checkpoint, export.

out_dir holds
- checkpoint.npz: the algorithm's state and the run's settings after the last finished
  generation, written to a temp file then os.replace'd (a kill never leaves half a file);
  plain arrays, loaded with allow_pickle=False;
- generations.jsonl: one JSON line per generation (the algorithm's summary + seconds);
- best_team.json (gacc_ros.io.weights): the fittest team so far, rewritten after every
  generation (an interrupted run leaves its fittest team for export and test-phase); its meta
  says the generation that found it ('found_in_generation').
A fresh run writes checkpoint.npz before its first generation too (generation 0), so that a
run stopped while the kernels compile or the first generation runs can be resumed.
Resuming continues from checkpoint.npz with the stored parameters; since all randomness is
in the stored RNG state and evaluation depends only on (team, seed), the resumed run ends
bit-identical to an uninterrupted one.
"""

from __future__ import annotations

import contextlib
import os
import sys
import time
from pathlib import Path
from typing import Callable

import numpy as np

from gacc_ros.evaluation import Evaluator, make_evaluator
from gacc_ros.io.atomic import remove_stale_temps
from gacc_ros.evolution import checkpoint as checkpoint_check
from gacc_ros.evolution.base import run_generation
from gacc_ros.evolution.rundir import BEST_TEAM, RunDir


def best_team_path(out_dir: str | os.PathLike) -> Path:
    return Path(out_dir) / BEST_TEAM


def load_checkpoint(path: str | os.PathLike) -> dict[str, np.ndarray]:
    return checkpoint_check.load(path)


def new_record(method: str, env: str, team_size: int, seed: int, generations: int, params: dict) -> dict:
    """The run record a checkpoint stores (evolution/checkpoint.py checks it)."""
    return {"format_version": checkpoint_check.FORMAT_VERSION, "method": method, "env": str(env),
            "team_size": int(team_size), "seed": int(seed), "generations": int(generations),
            "params": dict(params), "log": []}


def _progress(summary: dict, total: int, start_gen: int, timing: list) -> None:
    """The console line; the ETA leaves out the session's first generation, which also
    compiles the kernels (numba), so it is given from the second generation on."""
    g = summary["generation"]
    now = time.monotonic()
    if g == start_gen + 1:
        timing.append(now)
        rate, eta = now - timing[0], f"ETA from gen {g + 1} on (gen {g} includes loading or compiling the kernels)"
    else:
        rate = (now - timing[1]) / (g - start_gen - 1)
        left = int(rate * (total - g))
        eta = f"ETA {left // 3600}:{left % 3600 // 60:02d}:{left % 60:02d}"
    fmt = lambda x: "-" if x is None else f"{x:.3f}"  # noqa: E731
    line = (f"gen {g}/{total}  best {summary['best']:.3f}  mean {summary['mean']:.3f}  "
            f"GST {fmt(summary['gst'])}  SST {fmt(summary['sst'])}  inter {summary['inter']}  "
            f"intra {summary['intra']}  {rate:.1f} s/gen  {eta}")
    end = "\n" if g == total or not sys.stderr.isatty() else "\r"
    print(line, file=sys.stderr, end=end, flush=True)


def found_in(log: list[dict], fitness: float) -> int:
    """The generation that found the fittest team: the first whose best_ever reached it."""
    for summary in log:
        if summary.get("best_ever", -np.inf) >= fitness:
            return int(summary["generation"])
    return len(log)


def _export_best(out: RunDir, run: dict, algo) -> None:
    meta = {"method": run["method"], "env": run["env"], "generation": algo.generation, "seed": run["seed"],
            "fitness": float(algo.best_fitness), "gene_range": run["params"]["gene_range"],
            "found_in_generation": found_in(run["log"], algo.best_fitness)}
    out.write_best_team(algo.best_team, meta)


def loop(run: dict, algo, out_dir, log_text: str, *, workers: int = 1, on_generation: Callable | None = None,
         progress: bool = True, evaluator: Evaluator | None = None, log_extra: Callable[[], dict] | None = None) -> dict:
    """The one run loop, whatever evaluates (evolution/start.py starts and resumes it).

    `run` is the run record, `algo` its algorithm, `log_text` what generations.jsonl holds so
    far (checked by evolution/rundir.py). `evaluator`: the caller's, which the caller closes;
    default: gacc_ros.evaluation.make_evaluator's, closed here. on_generation(generation,
    metrics, best_team, last round's result) runs before each generation's checkpoint and log
    line (a kill between them leaves a bag ahead of the checkpoint, never behind); log_extra()
    adds fields to that line. out_dir None: no files.
    """
    out = RunDir(out_dir) if out_dir else None
    params = run["params"]
    if out is not None:
        out.path.mkdir(parents=True, exist_ok=True)
        remove_stale_temps(out.path)  # what a kill during an atomic write left
        out.write_log(log_text)
        if not run["log"]:
            out.write_checkpoint(run, algo.state())  # generation 0: resumable before the first generation ends
    if progress:
        print(f"{run['method']} on env {run['env']}, {run['team_size']} robots: generation {algo.generation + 1} "
              f"to {run['generations']}" + (f", into {out.path}" if out is not None else ""), file=sys.stderr, flush=True)
    start, timing = algo.generation, [time.monotonic()]
    with contextlib.ExitStack() as owned:
        if evaluator is None:
            evaluator = owned.enter_context(make_evaluator(run["env"], run["team_size"], params, workers))
        while algo.generation < run["generations"]:
            t = time.monotonic()
            summary, result, _ = run_generation(algo, evaluator.evaluate)
            run["log"].append(summary)
            if on_generation is not None:  # before the checkpoint: a kill between them leaves the bag ahead,
                on_generation(summary["generation"], summary, algo.best_team.copy(), result)  # never behind
            if out is not None:
                out.write_checkpoint(run, algo.state())
                out.append_log({**summary, "seconds": round(time.monotonic() - t, 3),
                                **(log_extra() if log_extra else {})})
                _export_best(out, run, algo)
            if progress:
                _progress(summary, run["generations"], start, timing)
    if out is not None and run["log"]:
        _export_best(out, run, algo)
    return {**run, "best_fitness": float(algo.best_fitness), "best_team": algo.best_team, "algorithm": algo}

