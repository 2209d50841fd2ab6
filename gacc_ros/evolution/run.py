"""The generation loop (sections 2.4 step 8, 4.4): evaluate, log, checkpoint, export.

out_dir holds
- checkpoint.npz: the algorithm's state and the run's settings after the last finished
  generation, written to a temp file then os.replace'd (a kill never leaves half a file);
  plain arrays, loaded with allow_pickle=False;
- generations.jsonl: one JSON line per generation (the algorithm's summary + seconds);
- best_team.json (gacc_ros.io.weights): the fittest team so far, written at the end.
Resuming continues from checkpoint.npz with the stored parameters; since all randomness is
in the stored RNG state and evaluation depends only on (team, seed), the resumed run ends
bit-identical to an uninterrupted one.
"""

from __future__ import annotations

import contextlib
import json
import os
import sys
import time
from pathlib import Path
from typing import Callable

import numpy as np

from gacc_ros.errors import ConfigError
from gacc_ros.evaluation import SYNTHETIC, Evaluator, make_evaluator
from gacc_ros.io.atomic import remove_stale_temps, write_atomic, writing
from gacc_ros.evolution import checkpoint as checkpoint_check
from gacc_ros.evolution import registry
from gacc_ros.evolution.base import run_generation

CHECKPOINT = "checkpoint.npz"
LOG = "generations.jsonl"


def check_team_size(env: str, team_size: int) -> None:
    """A shaping task fixes its team size; refuse another one (ConfigError)."""
    if env == SYNTHETIC:
        return
    from gacc_ros.task import environments

    robots = environments.get(env).robots
    if robots is not None and robots != team_size:
        raise ConfigError(f"environment '{env}' is a shaping task for {robots} robot(s), not {team_size}")


def export_team(path: Path, weights: np.ndarray, meta: dict) -> Path:
    from gacc_ros.io import weights as wio

    return wio.save_team(path, weights, meta)


def best_team_path(out_dir: str | os.PathLike) -> Path:
    from gacc_ros.io.weights import BEST_TEAM_FILENAME

    return Path(out_dir) / BEST_TEAM_FILENAME


def save_checkpoint(path: Path, arrays: dict[str, np.ndarray]) -> None:
    write_atomic(path, lambda fh: np.savez(fh, **arrays))


def load_checkpoint(path: str | os.PathLike) -> dict[str, np.ndarray]:
    return checkpoint_check.load(path)


def _sync_log(out: Path, log: list[dict]) -> None:
    """After a kill: keep the first len(log) lines, fill any the kill cut off from the checkpoint."""
    path = out / LOG
    lines = path.read_text(errors="replace").splitlines() if path.exists() else []
    keep = [line for line, s in zip(lines, log) if _line_generation(line) == s.get("generation")]
    keep = keep if len(keep) == min(len(lines), len(log)) else []  # any damaged line: rebuild it all
    write_atomic(path, "".join(line + "\n" for line in keep + [json.dumps(s) for s in log[len(keep):]]))


def _line_generation(line: str):
    try:
        return json.loads(line).get("generation")
    except (ValueError, AttributeError):
        return None


def _progress(summary: dict, total: int, start_gen: int, t0: float) -> None:
    g = summary["generation"] + 1
    rate = (time.monotonic() - t0) / max(1, g - start_gen)
    eta = int(rate * (total - g))
    fmt = lambda x: "-" if x is None else f"{x:.3f}"  # noqa: E731
    line = (f"gen {g}/{total}  best {summary['best']:.3f}  mean {summary['mean']:.3f}  "
            f"GST {fmt(summary['gst'])}  SST {fmt(summary['sst'])}  inter {summary['inter']}  "
            f"intra {summary['intra']}  {rate:.1f} s/gen  ETA {eta // 3600}:{eta % 3600 // 60:02d}:{eta % 60:02d}")
    end = "\n" if g == total or not sys.stderr.isatty() else "\r"
    print(line, file=sys.stderr, end=end, flush=True)


def run_evolution(method: str, env: str, team_size: int, params: dict, seed: int, out_dir, generations: int,
                  workers: int = 1, on_generation: Callable | None = None, resume: bool = False,
                  progress: bool = True, init_controller: np.ndarray | None = None,
                  evaluator: Evaluator | None = None, log_extra: Callable[[], dict] | None = None) -> dict:
    """Run (or, with resume=True, continue) an evolution; returns the final run record.

    The one run loop, whatever evaluates: `evaluator` (the caller's, which the caller closes;
    default: gacc_ros.evaluation.make_evaluator's, closed here). on_generation(generation,
    metrics, best_team, last round's result) runs before each generation's checkpoint and log
    line (a kill between them leaves a bag ahead of the checkpoint, never behind); log_extra()
    adds fields to that line. out_dir None: no files.
    On resume, method/env/team_size/params/seed come from the checkpoint; `generations`
    (if not None) may extend the run.
    """
    out = Path(out_dir) if out_dir else None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        remove_stale_temps(out)  # what a kill during an atomic write left
    if resume:
        run, astate = checkpoint_check.read(out / CHECKPOINT)
        params = run["params"]
        algo = registry.from_state(run["method"], astate, params)
        run["generations"] = int(generations or run["generations"])
        _sync_log(out, run["log"])
    else:
        run = {"method": method, "env": str(env), "team_size": int(team_size), "seed": int(seed),
               "generations": int(generations), "params": dict(params), "log": []}
        algo = registry.create(method, team_size, params, seed, init_controller)
        if out is not None:
            write_atomic(out / LOG, "")
    check_team_size(run["env"], run["team_size"])
    start, t0 = algo.generation, time.monotonic()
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
                state = {f"a_{k}": v for k, v in algo.state().items()}
                save_checkpoint(out / CHECKPOINT, {"run": np.array(json.dumps(run)), **state})
                line = {**summary, "seconds": round(time.monotonic() - t, 3), **(log_extra() if log_extra else {})}
                with writing(out / LOG), open(out / LOG, "a") as fh:  # a cut line: repaired on resume (_sync_log)
                    fh.write(json.dumps(line) + "\n")
            if progress:
                _progress(summary, run["generations"], start, t0)
    if out is not None:
        meta = {"method": run["method"], "env": run["env"], "generation": algo.generation, "seed": run["seed"],
                "fitness": float(algo.best_fitness), "gene_range": float(params["gene_range"])}
        export_team(best_team_path(out), algo.best_team, meta)
    return {**run, "best_fitness": float(algo.best_fitness), "best_team": algo.best_team, "algorithm": algo}
