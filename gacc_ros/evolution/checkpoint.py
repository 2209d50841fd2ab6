"""checkpoint.npz before a resume or a test phase: readable, complete, and consistent.

A damaged file (truncated, bit-flipped, empty, not a zip) or one whose contents do not fit
together (missing or unexpected entries, wrong shapes or types, NaN genes, an RNG state that
is not PCG64's, parameters outside their ranges, more generations than a run may have) is
refused in one ConfigError line naming the file, never a traceback from numpy or json.
The expected entries are those a fresh algorithm of the stored method writes, so the check
follows any method's state without listing it here.
"""

from __future__ import annotations

import json
import os
import stat
import zipfile
from pathlib import Path

import numpy as np

from gacc_ros import params as P
from gacc_ros.errors import ConfigError, GaccError
from gacc_ros.evaluation import SYNTHETIC
from gacc_ros.evolution.rundir import CHECKPOINT, check_version

MAX_CHECKPOINT_BYTES = 4 << 30
KIND_NAMES = {str: "text", int: "a whole number", dict: "a mapping", list: "a list"}
RUN_KEYS = {"method": str, "env": str, "team_size": int, "seed": int, "generations": int, "params": dict, "log": list}
FORMAT_VERSION = 2  # of the run record; a record without the field was written before it, as version 1
# Version 1 numbered the log's generations from 0; `renumber` brings such a record to version 2.
READS = (1, 2)


def load(path) -> dict[str, np.ndarray]:
    """Every array of a checkpoint file (allow_pickle=False); any failure is one line."""
    path = Path(path)
    if path.is_dir():
        path = path / CHECKPOINT
    if not path.exists():
        raise ConfigError(f"{path}: no checkpoint to resume from")
    st = os.stat(path)
    if not stat.S_ISREG(st.st_mode):
        raise ConfigError(f"{path}: is not a regular file; expected a checkpoint")
    size = st.st_size
    if size == 0:
        raise ConfigError(f"{path}: empty checkpoint (0 bytes)")
    if size > MAX_CHECKPOINT_BYTES:
        raise ConfigError(f"{path}: checkpoint is {size} bytes, more than the limit of {MAX_CHECKPOINT_BYTES}")
    try:
        with np.load(path, allow_pickle=False) as data:
            return {k: data[k] for k in data.files}
    except ValueError as exc:
        if "pickle" in str(exc):  # numpy's guess for bytes that are no .npy/.npz at all
            raise ConfigError(f"{path}: unreadable checkpoint (not a .npz archive of plain arrays)") from None
        raise ConfigError(f"{path}: unreadable checkpoint (ValueError: {' '.join(str(exc).split())[:120]})") from None
    except (OSError, EOFError, KeyError, zipfile.BadZipFile, zipfile.LargeZipFile,
            NotImplementedError, RuntimeError, MemoryError) as exc:
        raise ConfigError(f"{path}: unreadable checkpoint ({type(exc).__name__}: "
                          f"{' '.join(str(exc).split())[:120]})") from None
    except Exception as exc:  # noqa: BLE001 - zlib.error and friends from a bit-flipped file
        raise ConfigError(f"{path}: unreadable checkpoint ({type(exc).__name__})") from None


def _json(arr: np.ndarray, where: str, entry: str):
    if not isinstance(arr, np.ndarray) or arr.dtype.kind != "U" or arr.ndim != 0:
        raise ConfigError(f"{where}: entry '{entry}' is not a text entry")
    try:
        return json.loads(str(arr))
    except (ValueError, RecursionError):
        raise ConfigError(f"{where}: entry '{entry}' is not valid JSON") from None


def _exact(value, kind: type) -> bool:
    if kind is int:
        return isinstance(value, int) and not isinstance(value, bool)
    return isinstance(value, kind)


def check_run(run, where: str) -> dict:
    """The run record: method, env, team size, seed, generations, parameters, log."""
    from gacc_ros.evolution import registry
    from gacc_ros.task import environments

    if not isinstance(run, dict):
        raise ConfigError(f"{where}: entry 'run' is not a mapping")
    check_version(run, where, "run record", READS)
    extra = sorted(set(run) - set(RUN_KEYS) - {"format_version"})
    if extra:
        raise ConfigError(f"{where}: run record has unexpected field '{extra[0]}'")
    for key, kind in RUN_KEYS.items():
        if key not in run:
            raise ConfigError(f"{where}: run record lacks '{key}'")
        if not _exact(run[key], kind):
            raise ConfigError(f"{where}: run record '{key}' is {run[key]!r}, not {KIND_NAMES[kind]}")
    if run["method"] not in registry.names():
        raise ConfigError(f"{where}: unknown method {run['method']!r} (one of {', '.join(registry.names())})")
    if run["env"] != SYNTHETIC:
        try:
            environments.get(run["env"])
        except GaccError as exc:
            raise ConfigError(f"{where}: {exc}") from None
    limits = {"team_size": (1, P.MAX_TEAM), "seed": (0, P.MAX_SEED),
              "generations": (1, int(P.SPECS["generations"].high))}
    for key, (low, high) in limits.items():
        if not low <= run[key] <= high:
            raise ConfigError(f"{where}: run record '{key}' = {run[key]} is outside [{low}, {high}]")
    run["params"] = P.recorded(run["params"], f"{where}: stored parameters")  # missing: the readings of its day
    if not all(isinstance(s, dict) for s in run["log"]):
        raise ConfigError(f"{where}: run record 'log' holds an entry that is not a mapping")
    return run


def _check_rng(arr: np.ndarray, where: str) -> None:
    from gacc_ros.evolution.base import rng_from_state

    state = _json(arr, where, "a_rng")
    if not isinstance(state, dict) or state.get("bit_generator") != "PCG64":
        raise ConfigError(f"{where}: entry 'a_rng' is not a PCG64 generator state")
    try:
        rng_from_state(arr)
    except (TypeError, ValueError, KeyError, OverflowError):
        raise ConfigError(f"{where}: entry 'a_rng' is not a valid PCG64 generator state") from None


def check_state(run: dict, state: dict[str, np.ndarray], where: str) -> None:
    """The algorithm state agrees with a fresh one of the run's method, team and parameters."""
    from gacc_ros.evolution import registry

    params, n = run["params"], run["team_size"]
    fresh = registry.create(run["method"], n, params, 0).state()
    for key in sorted(set(state) - set(fresh)):
        raise ConfigError(f"{where}: unexpected entry 'a_{key}' for method {run['method']}")
    for key, want in fresh.items():
        have = state.get(key)
        if have is None:
            raise ConfigError(f"{where}: missing entry 'a_{key}'")
        if have.dtype.kind != want.dtype.kind or have.ndim != want.ndim:
            raise ConfigError(f"{where}: entry 'a_{key}' has type {have.dtype}{list(have.shape)}, "
                              f"expected {want.dtype}{list(want.shape)}")
        growing = want.ndim > 0 and want.shape[0] == 0  # histories: one row per generation
        if have.shape[growing:] != want.shape[growing:] or (growing and have.shape[0] > run["generations"]):
            raise ConfigError(f"{where}: entry 'a_{key}' has shape {have.shape}, expected {want.shape}"
                              + (" (rows: one per generation)" if growing else ""))
        if have.dtype.kind == "f" and (np.isnan(have).any() or np.isposinf(have).any()):
            raise ConfigError(f"{where}: entry 'a_{key}' holds NaN or infinite values")
    if str(state["name"]) != run["method"]:
        raise ConfigError(f"{where}: algorithm state is of method '{state['name']}', the run of '{run['method']}'")
    if int(state["team_size"]) != n:
        raise ConfigError(f"{where}: algorithm state is for {int(state['team_size'])} robots, the run for {n}")
    gen = int(state["generation"])
    if not 0 <= gen <= run["generations"] or gen != len(run["log"]):
        raise ConfigError(f"{where}: algorithm state is at generation {gen}, its log holds {len(run['log'])} "
                          f"of {run['generations']}")
    bound = params["gene_range"]
    for key in ("pop", "best_team"):
        if not np.isfinite(state[key]).all() or np.abs(state[key]).max(initial=0.0) > bound:
            raise ConfigError(f"{where}: entry 'a_{key}' holds genes that are not finite numbers in "
                              f"[-{bound:g}, {bound:g}]")
    _check_rng(state["rng"], where)
    _json(state["summary"], where, "a_summary")


def renumber(run: dict) -> int:
    """Bring a checked run record to FORMAT_VERSION in place; returns what was added to each
    logged generation number (1 for a version-1 record, whose log counted from 0)."""
    shift = 1 if run.get("format_version", 1) == 1 else 0
    run["log"] = [{**s, "generation": s.get("generation", k) + shift} for k, s in enumerate(run["log"])]
    run["format_version"] = FORMAT_VERSION
    return shift


def read(path) -> tuple[dict, dict[str, np.ndarray]]:
    """(run record, algorithm state) of a checked checkpoint file or run directory."""
    path = Path(path)
    where = str(path / CHECKPOINT if path.is_dir() else path)
    ck = load(path)
    if "run" not in ck:
        raise ConfigError(f"{where}: missing entry 'run'")
    unknown = sorted(k for k in ck if k != "run" and not k.startswith("a_"))
    if unknown:
        raise ConfigError(f"{where}: unexpected entry '{unknown[0]}'")
    run = check_run(_json(ck["run"], where, "run"), where)
    state = {k[2:]: v for k, v in ck.items() if k.startswith("a_")}
    check_state(run, state, where)
    return run, state
