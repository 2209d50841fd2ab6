"""A finished run's files checked before they are trusted (docs/limits.md, "Kept results").

A run folder (runs/<method>/env<E>/team<N>/run<R>/ in a grid's OUT or in its kept results
folder) holds done.json, rows.csv, robots.csv, generations.jsonl and best_team.json. Before
`gacc experiment` counts such a run as done (and copies it) or `gacc report` reads it, every
file passes the checks a fresh run's files pass: plain files (no symbolic links, no FIFOs) of
bounded size; done.json records this run and this grid; every row of rows.csv is a checked
results row of this run, one per test lifetime and lesion state, with the grid's parameters;
the generation log holds one finite JSON object per generation; best_team.json is a valid team
of the run's size.

The grid a run belongs to is its fingerprint, what grid.json holds. A run records the
fingerprint's digest in done.json (`grid`), a digest of the whole mapping, so a parameter or a
grid key added later is covered without naming it here. Runs kept before the digest existed
are checked against the fingerprint's parameters instead: every rows.csv column that names a
parameter must hold the grid's value.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import stat
from pathlib import Path

from gacc_ros import params as P
from gacc_ros.errors import ConfigError, GaccError
from gacc_ros.evolution.rundir import BEST_TEAM as BEST, DONE as MARKER, LOG, ROBOTS, ROWS, read_done, read_log
from gacc_ros.params import MAX_LIFETIMES, MAX_RUNS, MAX_TEAM
from gacc_ros.validation.files import read_text

FILES = (ROWS, ROBOTS, BEST, LOG, MARKER)
SPEC_KEYS = ("method", "env", "team", "run", "seed")
MAX_GRID_RUNS = 100_000  # runs of one grid, its cells summed (experiment/sizes.py applies it to configs too)
SCALE = ("generations", "genotypes_per_population", "epochs", "iterations")


def comparable(grid: dict) -> dict:
    """A grid fingerprint (grid.json's mapping) as two are compared: its parameters read as
    recorded (a parameter added since takes the value that reproduces what the grid ran,
    params.RECORDED_BEFORE, and old names their new ones), without the shaping parameters where
    the grid does not shape, and without the kernel version where it is 1. So a default that
    changes in code the grid never ran leaves it the same grid."""
    out = dict(grid)
    if isinstance(out.get("params"), dict):
        try:
            params = P.recorded(out["params"], "grid file")
        except ConfigError:
            return out  # a malformed one compares as it is, and so differs
        if out.get("shaping") is None:
            params = {k: v for k, v in params.items() if not k.startswith("shaping_")}
        if params.get("kernel") == P.RECORDED_BEFORE["kernel"]:
            del params["kernel"]  # the version of every grid before versioning: their digests stay
        out["params"] = params
    return out


def kernel_of(grid: dict) -> int:
    """The kernel version (world/versions.py) a grid fingerprint names: 1 where it names none."""
    params = grid.get("params") if isinstance(grid.get("params"), dict) else {}
    return params.get("kernel", P.RECORDED_BEFORE["kernel"])


def _sha256(grid: dict) -> str:
    text = json.dumps(grid, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def grid_digest(grid: dict) -> str:
    """The SHA-256 of a grid fingerprint in its comparable form, keys sorted: what done.json
    records."""
    return _sha256(comparable(grid))


def same_grid(recorded: str, grid: dict) -> bool:
    """Whether a done.json's digest names this grid: the comparable form's, or (what runs made
    before that form recorded) the fingerprint's own."""
    return recorded in (grid_digest(grid), _sha256(grid))


# ---------------------------------------------------------------- grid.json as a report reads it

def _names(grid: dict, key: str, where: str, kind=str) -> list:
    value = grid.get(key)
    if not isinstance(value, list) or not value or len(value) > MAX_TEAM \
            or not all(isinstance(v, kind) and not isinstance(v, bool) for v in value):
        raise ConfigError(f"{where}: '{key}' must be a non-empty list of {kind.__name__} values")
    return value


def _whole(value, low: int, high: int) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and low <= value <= high


def check_grid(grid, where: str) -> dict:
    """grid.json's shape, as far as a report or a kept run uses it: the blocks of runs (each
    `runs` at most params.MAX_RUNS, the total at most MAX_GRID_RUNS), a `params` mapping, the
    test lifetimes and the lesioned methods."""
    if not isinstance(grid, dict):
        raise ConfigError(f"{where}: not a grid file (expected a JSON mapping)")
    blocks = grid.get("cells") or [[grid.get(k) for k in ("methods", "envs", "teams", "runs")]]
    if not isinstance(blocks, list):
        raise ConfigError(f"{where}: 'cells' must be a list of [methods, envs, teams, runs]")
    total = 0
    for i, block in enumerate(blocks):
        at = where if "cells" not in grid else f"{where}: cells[{i}]"
        if not isinstance(block, list) or len(block) != 4:
            raise ConfigError(f"{at}: expected [methods, envs, teams, runs]")
        parts = dict(zip(("methods", "envs", "teams", "runs"), block))
        _names(parts, "methods", at)
        _names(parts, "envs", at)
        _names(parts, "teams", at, int)
        if not _whole(parts["runs"], 1, MAX_RUNS) or not all(_whole(n, 1, MAX_TEAM) for n in parts["teams"]):
            raise ConfigError(f"{at}: 'runs' must be a whole number in [1, {MAX_RUNS}] and teams in [1, {MAX_TEAM}]")
        total += len(parts["methods"]) * len(parts["envs"]) * len(parts["teams"]) * parts["runs"]
    if total > MAX_GRID_RUNS:
        raise ConfigError(f"{where}: plans {total} runs, more than the limit of {MAX_GRID_RUNS}")
    params = grid.get("params")
    if not isinstance(params, dict):
        raise ConfigError(f"{where}: 'params' must be a mapping of parameter names to values")
    for key in SCALE:  # what the report's scale paragraph prints
        if not _whole(params.get(key), 0, 10**9):
            raise ConfigError(f"{where}: params '{key}' must be a whole number >= 0, got {params.get(key)!r}")
    # every value of a parameter this version knows (or knows by its old name) in its range
    P.merge({}, {k: v for k, v in params.items() if k in P.SPECS or k in P.ALIASES}, f"{where}: params")
    if not isinstance(grid.get("name"), str) or not _whole(grid.get("seed"), 0, 2**63 - 1) \
            or not isinstance(grid.get("shaping"), (dict, type(None))):
        raise ConfigError(f"{where}: 'name' must be text, 'seed' a whole number and 'shaping' null or a mapping")
    if not _whole(grid.get("test_lifetimes"), 1, MAX_LIFETIMES):
        raise ConfigError(f"{where}: 'test_lifetimes' must be a whole number in [1, {MAX_LIFETIMES}]")
    lesion = grid.get("lesion_methods")
    if not isinstance(lesion, list) or not all(isinstance(m, str) for m in lesion):
        raise ConfigError(f"{where}: 'lesion_methods' must be a list of method names")
    return grid


def blocks(grid: dict) -> list:
    """A checked grid's blocks: [methods, envs, teams, runs] each."""
    return grid.get("cells") or [[grid[k] for k in ("methods", "envs", "teams", "runs")]]


# ---------------------------------------------------------------- run folders

def run_folder(path: Path, root: Path) -> dict:
    """method, env, team and run of a run folder's path under ROOT/runs/; one ConfigError line
    when a folder there is not named as gacc names them."""
    from gacc_ros.evolution import registry
    from gacc_ros.task import environments

    method, env, team, run = Path(path).relative_to(Path(root) / "runs").parts
    try:
        ok = (method in registry.names() and env.startswith("env") and team.startswith("team")
              and run.startswith("run") and environments.get(env[3:]).robots is None
              and team[4:].isascii() and team[4:].isdigit() and 1 <= int(team[4:]) <= MAX_TEAM
              and run[3:].isascii() and run[3:].isdigit() and len(run[3:]) <= 6)
    except GaccError:
        ok = False
    if not ok:
        raise ConfigError(f"{path}: not a run folder (runs/<method>/env<E>/team<N>/run<R> with a known method "
                          f"and environment)")
    return {"method": method, "env": env[3:], "team": int(team[4:]), "run": int(run[3:])}


def run_folders(root: Path) -> list[Path]:
    """Every finished run folder (one with a done.json) under ROOT/runs/, in path order."""
    return sorted(p.parent for p in Path(root).glob("runs/*/*/*/*/" + MARKER))


def _plain_files(run_dir: Path) -> None:
    for name in FILES:
        path = run_dir / name
        try:
            mode = os.lstat(path).st_mode
        except FileNotFoundError:
            raise ConfigError(f"{path}: missing (a finished run has {', '.join(FILES)})") from None
        if not stat.S_ISREG(mode):
            raise ConfigError(f"{path}: not a plain file (a symbolic link, folder, FIFO or device)")


def _marker(run_dir: Path, expect: dict, grid: dict | None) -> dict:
    path = run_dir / MARKER
    marker = read_done(path)
    spec = marker["spec"]
    if set(spec) != set(SPEC_KEYS) or any(spec[k] != v for k, v in expect.items()) \
            or not _whole(spec["seed"], 0, 2**63 - 1):
        raise ConfigError(f"{path}: records another run ({spec!r})")
    if grid is not None and "grid" in marker and not same_grid(marker["grid"], grid):
        raise ConfigError(f"{path}: records another grid (its digest is not that of grid.json)")
    kernel = marker.get("kernel", P.RECORDED_BEFORE["kernel"])  # absent: a run made before versioning
    if grid is not None and kernel != kernel_of(grid):
        raise ConfigError(f"{path}: records kernel version {kernel!r}, the grid {kernel_of(grid)}")
    generations = grid["params"].get("generations") if grid is not None else None
    if generations is not None and marker.get("generations") != generations:
        raise ConfigError(f"{path}: records {marker.get('generations')!r} generations, the grid {generations}")
    return marker


def _same(cell: str, value) -> bool:
    if str(value) == cell:
        return True
    try:
        return float(cell) == float(value)
    except (TypeError, ValueError):
        return False


def _recorded_parameters(header: list[str], grid: dict | None) -> list[tuple]:
    """(column, grid parameter, value map) for every column of a run's rows that records one of
    the grid's parameters: by its name, or by an old name params.ALIASES maps to it."""
    if grid is None:
        return []
    out = []
    for col in header:
        if col in grid["params"]:
            out.append((col, col, lambda v: v))
        elif col in P.ALIASES and P.ALIASES[col][0] in grid["params"]:
            new, value_map = P.ALIASES[col]
            out.append((col, new, lambda v, f=value_map: _mapped(v, f)))
    return out


def _mapped(cell: str, value_map):
    try:
        return value_map(int(cell))
    except ValueError:
        return cell


def _rows(run_dir: Path, spec: dict, grid: dict | None) -> list[dict]:
    from gacc_ros.analysis.tables import read_results

    path = run_dir / ROWS
    rows = read_results(path)
    shared = _recorded_parameters(list(rows[0]), grid)
    for line, row in enumerate(rows, start=2):
        for key in SPEC_KEYS:
            if str(row.get(key, "")).strip() != str(spec[key]):
                raise ConfigError(f"{path}: line {line}, column '{key}': {row.get(key)!r} is not this run's "
                                  f"{spec[key]!r}")
        for col, key, value_of in shared:
            if not _same(value_of(row[col].strip()), grid["params"][key]):
                raise ConfigError(f"{path}: line {line}, column '{col}': {row[col]!r} is not the grid's "
                                  f"{grid['params'][key]!r} (a run of another grid)")
    if grid is not None:
        want = list(range(grid["test_lifetimes"]))
        for lesioned in (False, True):
            got = sorted(r["lifetime"] for r in rows if r["lesioned"] is lesioned)
            expected = want if not lesioned or spec["method"] in grid["lesion_methods"] else []
            if got != expected:
                raise ConfigError(f"{path}: holds {len(got)} {'lesioned' if lesioned else 'unlesioned'} test "
                                  f"lifetimes, the grid's run {len(expected)} (numbered 0 to {len(expected) - 1})")
    return rows


def _robots(path: Path) -> None:
    import csv
    import io

    from gacc_ros.analysis.tables import MAX_COLUMNS

    try:
        table = list(csv.reader(io.StringIO(read_text(path, "robots table"), newline=""), strict=True))
    except csv.Error as exc:
        raise ConfigError(f"{path}: malformed CSV ({exc})") from None
    if not table or len(table[0]) > MAX_COLUMNS or any(len(r) != len(table[0]) for r in table):
        raise ConfigError(f"{path}: not a robots table (no header, over {MAX_COLUMNS} columns, or ragged rows)")


def check_run(run_dir, expect: dict, grid: dict | None = None) -> list[dict]:
    """The checked rows of a finished run; one ConfigError line naming the file that is not
    trusted. expect: the run's method, env, team, run (and seed when known); grid: the
    fingerprint it must belong to (grid.json's mapping, checked), or None."""
    from gacc_ros.io import weights as wio

    run_dir = Path(run_dir)
    _plain_files(run_dir)
    marker = _marker(run_dir, expect, grid)
    spec = marker["spec"]
    rows = _rows(run_dir, spec, grid)
    log = read_log(run_dir / LOG)
    if len(log) != marker.get("generations"):
        raise ConfigError(f"{run_dir / LOG}: holds {len(log)} generations, done.json {marker.get('generations')!r}")
    for k, rec in enumerate(log, 1):
        if any(isinstance(v, float) and not math.isfinite(v) for v in rec.values()):
            raise ConfigError(f"{run_dir / LOG}: line {k}: a value is not finite")
    try:
        team, meta = wio.load(run_dir / BEST)
    except GaccError as exc:
        raise ConfigError(str(exc)) from None
    if meta["kind"] != "team" or team.shape[0] != spec["team"]:
        raise ConfigError(f"{run_dir / BEST}: holds {team.shape[0]} robots, the run's team {spec['team']}")
    _robots(run_dir / ROBOTS)
    return rows
