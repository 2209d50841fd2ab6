"""CSV tables `gacc report` reads (an experiment grid's results.csv): every cell checked.

A row cut short or with extra fields, a count that is not a whole number >= 0, a value that is
NaN, infinite or negative, an unknown method or environment, NUL bytes or non-UTF-8 bytes:
each is one ConfigError naming the file, the line and the column. So are a byte-order mark
before the header (a table gacc writes has none: it was edited or converted elsewhere), a row
that repeats another's (method, env, team, run, lifetime, lesioned), and a `placed` above the
environment's most placeable blocks per epoch (gacc_ros.task.capacity). Columns the report
does not know are kept as text.
"""

from __future__ import annotations

import csv
import functools
import io
import math
from pathlib import Path

from gacc_ros.errors import ConfigError, GaccError
from gacc_ros.params import MAX_TEAM
from gacc_ros.validation.files import read_text

MAX_TABLE_BYTES = 512 << 20
MAX_COLUMNS = 1000  # a results table has about 50; each column is a field of every row in memory
REQUIRED = ("method", "env", "team", "run", "lifetime", "lesioned", "placed")
COUNTS = {"team", "run", "lifetime", "seed", "test_seed", "generations", "population", "epochs", "iterations",
          "n_lesioned", "max_placeable", "drops", "n_specialised"}
AMOUNTS = {"placed", "placed_total", "best_fitness", "evolve_seconds", "seconds_per_generation", "test_seconds",
           "mean_S"}
BOOLS = {"lesioned": True, "max_placeable_exact": False}
TRUE, FALSE = ("true", "1"), ("false", "0")


def _count(text: str) -> int:
    if not text.isascii() or not text.isdigit() or len(text) > 20:
        raise ValueError("a whole number >= 0")
    return int(text)


def _amount(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ValueError("a finite number >= 0") from None
    if not math.isfinite(value) or value < 0:
        raise ValueError("a finite number >= 0")
    return value


def _bool(text: str) -> bool:
    low = text.strip().lower()
    if low not in TRUE + FALSE:
        raise ValueError("True or False")
    return low in TRUE


def _kind(col: str):
    if col in COUNTS or (col.startswith("n_") and col != "n_"):
        return _count
    if col in AMOUNTS:
        return _amount
    if col in BOOLS or col.startswith("team_"):
        return _bool
    return None


def _names(where: str):
    from gacc_ros.evolution import registry
    from gacc_ros.task import environments

    methods = set(registry.names())

    def env_ok(name: str) -> bool:
        try:
            return environments.get(name).robots is None
        except GaccError:
            return False

    return methods, env_ok


@functools.lru_cache(maxsize=None)
def most_placeable(env: str) -> int:
    """The most blocks a team can place per epoch in env: the exact figure where capacity has
    one, else the bound min(blocks, structures x structure size) it searched under."""
    from gacc_ros.task import environments
    from gacc_ros.task.capacity import max_placeable

    found, exact = max_placeable(env)
    spec = environments.get(env)
    return found if exact else min(spec.blocks, spec.structures * spec.structure_size)


KEY = ("method", "env", "team", "run", "lifetime", "lesioned")  # one row per run, test lifetime, lesion state


def read_results(path) -> list[dict]:
    """The rows of a results table, checked; REQUIRED columns converted, the rest text."""
    path = Path(path)
    text = read_text(path, "results table", MAX_TABLE_BYTES)  # a regular file of bounded size, UTF-8
    with open(path, "rb") as fh:
        if fh.read(3) == b"\xef\xbb\xbf":
            raise ConfigError(f"{path}: starts with a UTF-8 byte-order mark (not a table gacc wrote; "
                              "save it without one)")
    reader = _records(csv.reader(io.StringIO(text, newline=""), strict=True), path)
    first = next(reader, None)
    if first is None:
        raise ConfigError(f"{path}: empty results table")
    header = [h.strip() for h in first]
    if len(header) > MAX_COLUMNS:
        raise ConfigError(f"{path}: {len(header)} columns, more than the limit of {MAX_COLUMNS}")
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise ConfigError(f"{path}: not a results table (needs columns {', '.join(REQUIRED)}; lacks {missing[0]})")
    if len(set(header)) != len(header):
        raise ConfigError(f"{path}: a column name appears twice in the header")
    methods, env_ok = _names(str(path))
    kinds = [_kind(c) for c in header]
    rows, seen = [], {}
    for line, cells in enumerate(reader, start=2):  # row by row: a run-on row is refused before the next is parsed
        if len(cells) != len(header):
            raise ConfigError(f"{path}: line {line} has {len(cells)} fields, the header {len(header)} "
                              "(a row cut short or run on)")
        row = dict(zip(header, cells))
        for col, kind in zip(header, kinds):
            cell = row[col].strip()
            if kind is None or (cell == "" and col not in REQUIRED):
                continue
            if cell == "" and col == "run":
                row[col] = "0"  # a grid without run numbers
                continue
            try:
                value = kind(cell)
            except ValueError as exc:
                raise ConfigError(f"{path}: line {line}, column '{col}': {cell!r} is not {exc}") from None
            if col in REQUIRED:
                row[col] = value
        if row["method"] not in methods:
            raise ConfigError(f"{path}: line {line}: unknown method {row['method']!r}")
        if not env_ok(row["env"]):
            raise ConfigError(f"{path}: line {line}: unknown environment {row['env']!r}")
        if not 1 <= row["team"] <= MAX_TEAM:
            raise ConfigError(f"{path}: line {line}, column 'team': {row['team']} is outside [1, {MAX_TEAM}]")
        cap = most_placeable(row["env"])
        if row["placed"] > cap:
            raise ConfigError(f"{path}: line {line}, column 'placed': {row['placed']!r} is above environment "
                              f"{row['env']}'s most placeable blocks per epoch ({cap})")
        key = tuple(row[k] for k in KEY)
        if key in seen:
            raise ConfigError(f"{path}: line {line} repeats line {seen[key]} (method {key[0]}, env {key[1]}, team "
                              f"{key[2]}, run {key[3]}, lifetime {key[4]}, lesioned {key[5]})")
        seen[key] = line
        rows.append(row)
    if not rows:
        raise ConfigError(f"{path}: results table has a header but no rows")
    return rows


def _records(reader, path: Path):
    """The CSV reader's rows, a malformed one as one ConfigError line."""
    try:
        yield from reader
    except csv.Error as exc:
        raise ConfigError(f"{path}: malformed CSV ({exc})") from None
