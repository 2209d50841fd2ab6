"""The files of a run directory: every file name, spelled here once, and the checks of the
files other than the checkpoint against it before use.

A run folder of `gacc evolve` holds CHECKPOINT, LOG and BEST_TEAM (evolution/run.py writes
them) and RECORDING (recording/bag_resume.py); a task folder of a shaping run the same three,
its chain folder SHAPING and SHAPED (evolution/shaping_dir.py); an experiment run ROWS, ROBOTS
and DONE (experiment/grid.py writes them, analysis/kept.py checks them). Each file is read and
written by the module named beside it; the names live here, below them all.

generations.jsonl holds one line per finished generation, each the checkpoint log's summary
of that generation plus the seconds it took (and the caller's extra fields). A kill can only
leave the file one line behind the checkpoint or its last line cut short (the checkpoint is
written first); `check_log` keeps every line that agrees with the checkpoint and returns the
lines to write, and refuses anything else (another run's log, random bytes, a damaged line in
the middle) in one line naming the file. best_team.json must be a team of this very run.
"""

from __future__ import annotations

import json
from pathlib import Path

from gacc_ros.errors import ConfigError
from gacc_ros.validation.files import read_bytes

CHECKPOINT = "checkpoint.npz"  # the algorithm's state and the run record
LOG = "generations.jsonl"  # one line per generation
BEST_TEAM = "best_team.json"  # the fittest team so far (io/weights.py's team file)
RECORDING = "recording.json"  # how a recorded run records
SHAPING = "shaping.json"  # a shaping run's seed and parameters
SHAPED = "shaped_controller.json"  # a shaping run's result (io/weights.py's controller file)
DONE = "done.json"  # an experiment run's marker, written last
ROWS = "rows.csv"  # an experiment run's test lifetimes
ROBOTS = "robots.csv"  # ... and their robots
RUN_FILES = (CHECKPOINT, LOG, BEST_TEAM, RECORDING)  # a recorded run's files besides its bags

MAX_LOG_BYTES = 1 << 30


def _same(a, b) -> bool:
    return json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)  # NaN equals NaN here


def check_log(path: Path, log: list[dict], shift: int = 0) -> str:
    """The text generations.jsonl must hold for checkpoint log `log`; ConfigError if the file
    at `path` is not this run's log up to a kill's damage. `shift` is added to the file's
    generation numbers first (checkpoint.renumber: a log written numbering from 0)."""
    if not path.exists():
        return "".join(json.dumps(s) + "\n" for s in log)
    raw = read_bytes(path, "generation log", max_bytes=MAX_LOG_BYTES, error=ConfigError)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not a generation log (not UTF-8 text)") from None
    lines = text.split("\n")
    cut = lines.pop()  # "" when the file ends with a newline; else a line a kill cut short
    if len(lines) > len(log):
        raise ConfigError(f"{path}: holds {len(lines)} generations, the checkpoint {len(log)}; "
                          "it is not this run's log")
    for k, line in enumerate(lines):
        try:
            row = json.loads(line)
        except (ValueError, RecursionError):
            row = None
        if not isinstance(row, dict):
            raise ConfigError(f"{path}: line {k + 1} is not a JSON object")
        if shift and isinstance(row.get("generation"), int):
            row["generation"] += shift
            lines[k] = json.dumps(row)
        for key, want in log[k].items():
            if key not in row or not _same(row[key], want):
                raise ConfigError(f"{path}: line {k + 1} does not match the checkpoint's generation "
                                  f"{log[k].get('generation', k)} ('{key}'); it is not this run's log")
    pending = [{**s, "generation": s["generation"] - shift} for s in log[len(lines):len(lines) + 1]]
    if cut and not _cut_short(cut, pending):
        raise ConfigError(f"{path}: ends in a line that is not a generation of the checkpoint")
    kept = "".join(line + "\n" for line in lines)
    return kept + "".join(json.dumps(s) + "\n" for s in log[len(lines):])


def _cut_short(cut: str, pending: list[dict]) -> bool:
    """Whether `cut` is the start of the line of pending[0] (its summary's fields come first)."""
    if not pending:
        return False
    ref = json.dumps(pending[0])[:-1]  # without its closing brace: the line goes on with 'seconds'
    return cut[:len(ref)] == ref[:len(cut)]


def check_best_team(path: Path, run: dict):
    """(team, meta) of best_team.json, which must be a team of the run `run` describes."""
    from gacc_ros.io import weights as wio

    team, meta = wio.load(path)
    stored = {"method": run["method"], "env": run["env"], "seed": run["seed"], "team_size": run["team_size"]}
    for key, want in stored.items():
        have = meta.get(key, team.shape[0] if key == "team_size" else None)
        if str(have) != str(want):
            raise ConfigError(f"{path}: its team is of a run with {key} {have!r}, the checkpoint's run has "
                              f"{want!r}; it is not this run's best team")
    return team, meta
