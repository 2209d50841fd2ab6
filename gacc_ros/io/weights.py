"""Weights files: an evolved team, or one robot's controller, as plain JSON (never pickle).

A file holds the network of section 3.3.5 (Figure 5): per robot, H = 4 hidden neurons of 24
genes (20 input weights: IR 0-7, light 0-7, previous hidden 0-3; then 4 output weights
MO-0..MO-3), genes in the gene range [-1, 1] (Table 1). JSON keeps the file readable and
diff-able; Python writes floats with repr(), so a save/load round trip is bit-exact.

Layout (format_version 1)::

    {"format": "gacc_ros.weights", "format_version": 1, "gacc_ros_version": "0.1.0",
     "kind": "team" | "controller",
     "network": {"inputs": 16, "recurrent": 4, "hidden": 4, "outputs": 4, "genes_per_neuron": 24},
     "meta": {"method": ..., "env": ..., "generation": ..., "seed": ..., "fitness": ...,
              "team_size": n, ...},
     "weights": [[[24 genes] x 4] x n]   (team)   or   [[24 genes] x 4]   (controller)}

Every problem with a file raises WeightsError with one line that names the file.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from gacc_ros import __version__
from gacc_ros.errors import WeightsError
from gacc_ros.io.atomic import write_atomic
from gacc_ros.validation.files import read_bytes

FORMAT = "gacc_ros.weights"
FORMAT_VERSION = 1
SUPPORTED_VERSIONS = (1,)
# The evolution run loop writes RUN_DIR/best_team.json (evolution/rundir.py) with save_team.
NETWORK = {"inputs": 16, "recurrent": 4, "hidden": 4, "outputs": 4, "genes_per_neuron": 24}
GENE_RANGE = 1.0  # Table 1: genes are clipped to [-1, 1]; a run with another gene_range records it in meta
MAX_GENE_RANGE = 100.0  # the params.SPECS bound of gene_range
REQUIRED_META = ("method", "env", "generation", "seed", "fitness")
_SHAPE = (NETWORK["hidden"], NETWORK["genes_per_neuron"])


def _gene_range(meta: Mapping[str, Any], where: str) -> float:
    """The run's gene range from meta.gene_range (Table 1's 1.0 when absent)."""
    value = meta.get("gene_range", GENE_RANGE) if isinstance(meta, Mapping) else GENE_RANGE
    if isinstance(value, bool) or not isinstance(value, (int, float, np.number)) or not 0 < value <= MAX_GENE_RANGE:
        raise WeightsError(f"{where}: 'meta.gene_range' must be a number in (0, {MAX_GENE_RANGE:g}], got {value!r}")
    return float(value)


def _plain_numbers(weights: Any, where: str, depth: int) -> None:
    """Nested lists `depth` deep of real numbers: a string ("0.5") or a bool (true) is refused."""
    level = [weights]
    for d in range(depth):
        if not all(isinstance(x, list) for x in level):
            raise WeightsError(f"{where}: weights are not nested lists {depth} deep")
        level = [y for x in level for y in x]
    for x in level:
        if isinstance(x, bool) or not isinstance(x, (int, float)) or (isinstance(x, int) and abs(x) > 2**53):
            shown = repr(x) if len(repr(x)) < 40 else repr(x)[:20] + "..."
            raise WeightsError(f"{where}: weight {shown} is not a number in the gene range")


def _check_array(weights: Any, where: str, team: bool, gene_range: float = GENE_RANGE) -> np.ndarray:
    """Shape, finiteness and gene range; `where` names the file (or 'weights') in the message."""
    if isinstance(weights, list):  # from JSON: exact types before numpy converts strings and bools
        _plain_numbers(weights, where, 3 if team else 2)
    try:
        arr = np.asarray(weights, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise WeightsError(f"{where}: weights are not a rectangular array of numbers") from None
    want = "(n, 4, 24)" if team else "(4, 24)"
    if arr.ndim != (3 if team else 2) or arr.shape[-2:] != _SHAPE or (team and arr.shape[0] < 1):
        raise WeightsError(f"{where}: weights have shape {arr.shape}, expected {want}")
    if not np.all(np.isfinite(arr)):
        raise WeightsError(f"{where}: weights contain NaN or infinite values")
    if np.any(np.abs(arr) > gene_range):
        worst = float(arr.flat[np.argmax(np.abs(arr))])
        raise WeightsError(f"{where}: weight {worst!r} is outside the gene range [-{gene_range:g}, {gene_range:g}]")
    return arr


def _check_meta(meta: Any, where: str) -> dict[str, Any]:
    if not isinstance(meta, Mapping):
        raise WeightsError(f"{where}: 'meta' must be a mapping")
    for key in REQUIRED_META:
        if key not in meta:
            raise WeightsError(f"{where}: missing field 'meta.{key}'")
    fitness = meta["fitness"]
    if isinstance(fitness, bool) or not isinstance(fitness, (int, float, np.number)) or not math.isfinite(fitness):
        raise WeightsError(f"{where}: 'meta.fitness' must be a finite number, got {fitness!r}")
    for key in ("generation", "seed", "team_size", "robot"):
        value = meta.get(key, 0)
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
            raise WeightsError(f"{where}: 'meta.{key}' must be a whole number >= 0, got {value!r}")
    return dict(meta)


def _plain(obj: Any) -> Any:
    """json.dumps fallback: callers pass numpy scalars and arrays in meta (seed, fitness, ...)."""
    if isinstance(obj, (np.generic, np.ndarray)):
        return obj.tolist()
    if isinstance(obj, os.PathLike):
        return os.fspath(obj)
    raise TypeError(f"meta value {obj!r} of type {type(obj).__name__} is not plain data")


def _write_atomic(path: Path, doc: dict[str, Any]) -> None:
    """Temp file in the same folder, then os.replace: a reader never sees half a file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    # allow_nan=False: the arrays were checked, so a NaN here would be in meta; refuse it.
    try:
        text = json.dumps(doc, allow_nan=False, indent=1, default=_plain)
    except (TypeError, ValueError) as exc:
        raise WeightsError(f"{path}: cannot write ({exc})") from None
    write_atomic(path, text + "\n")


def _document(kind: str, arr: np.ndarray, meta: Mapping[str, Any]) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "gacc_ros_version": __version__,
        "kind": kind,
        "network": dict(NETWORK),
        "meta": dict(meta),
        "weights": arr.tolist(),
    }


def save_team(path: str | os.PathLike, weights: np.ndarray, meta: Mapping[str, Any]) -> Path:
    """Write a team (n, 4, 24). meta needs method, env, generation, seed, fitness; team_size is added."""
    path = Path(path)
    arr = _check_array(weights, "weights", team=True, gene_range=_gene_range(meta, "meta"))
    meta = _check_meta(meta, "meta")
    meta["team_size"] = int(arr.shape[0])
    _write_atomic(path, _document("team", arr, meta))
    return path


def save_controller(path: str | os.PathLike, weights: np.ndarray, meta: Mapping[str, Any]) -> Path:
    """Write one robot's controller (4, 24). meta as for save_team (plus e.g. 'robot')."""
    path = Path(path)
    arr = _check_array(weights, "weights", team=False, gene_range=_gene_range(meta, "meta"))
    meta = _check_meta(meta, "meta")
    _write_atomic(path, _document("controller", arr, meta))
    return path


def _read_document(path: Path) -> dict[str, Any]:
    raw = read_bytes(path, "weights file", error=WeightsError)
    if raw[:6] == b"\x93NUMPY" or raw[:2] == b"PK" or raw[:1] == b"\x80":
        raise WeightsError(f"{path}: not a gacc_ros weights file (binary numpy/pickle data; expected JSON)")
    try:
        doc = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError):
        raise WeightsError(f"{path}: not a gacc_ros weights file (not valid JSON)") from None
    except RecursionError:
        raise WeightsError(f"{path}: not a gacc_ros weights file (JSON nested too deeply)") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise WeightsError(f"{path}: not a gacc_ros weights file (no \"format\": \"{FORMAT}\")")
    return doc


def load(path: str | os.PathLike, robot: int | None = None) -> tuple[np.ndarray, dict[str, Any]]:
    """Read and validate a weights file.

    Returns (weights, meta): (n, 4, 24) for a team file with robot=None, else (4, 24) — robot i
    of a team, or the controller of a controller file (robot must then be None or 0). meta
    also carries 'kind', 'format_version', 'gacc_ros_version' and 'network' from the file.
    """
    path = Path(path)
    doc = _read_document(path)
    for key in ("format_version", "kind", "network", "meta", "weights"):
        if key not in doc:
            raise WeightsError(f"{path}: missing field '{key}'")
    version = doc["format_version"]
    if isinstance(version, bool) or version not in SUPPORTED_VERSIONS:
        raise WeightsError(
            f"{path}: unsupported format version {version!r} (this gacc_ros {__version__} reads "
            f"{', '.join(map(str, SUPPORTED_VERSIONS))})"
        )
    kind = doc["kind"]
    if kind not in ("team", "controller"):
        raise WeightsError(f"{path}: field 'kind' is {kind!r}, expected 'team' or 'controller'")
    if doc["network"] != NETWORK:
        raise WeightsError(f"{path}: network {doc['network']!r} is not the supported {NETWORK!r}")
    meta = _check_meta(doc["meta"], str(path))
    if not isinstance(meta["method"], str) or isinstance(meta["env"], bool) or not isinstance(meta["env"], (str, int)):
        raise WeightsError(f"{path}: 'meta.method' and 'meta.env' must name a method and an environment")
    arr = _check_array(doc["weights"], str(path), team=(kind == "team"), gene_range=_gene_range(meta, str(path)))
    if kind == "team" and meta.get("team_size", arr.shape[0]) != arr.shape[0]:
        raise WeightsError(f"{path}: 'meta.team_size' is {meta['team_size']!r} but the file holds {arr.shape[0]} robots")
    meta.update(kind=kind, format_version=version, gacc_ros_version=doc.get("gacc_ros_version"),
                network=dict(NETWORK))
    if robot is None:
        return arr, meta
    if isinstance(robot, bool) or not isinstance(robot, (int, np.integer)):
        raise WeightsError(f"{path}: robot index must be an integer, got {robot!r}")
    if kind == "controller":
        if robot != 0:
            raise WeightsError(f"{path}: holds one controller; robot {robot} does not exist")
        return arr, meta
    if not 0 <= robot < arr.shape[0]:
        raise WeightsError(f"{path}: team has {arr.shape[0]} robots; robot {robot} does not exist")
    meta["robot"] = int(robot)
    return arr[robot].copy(), meta
