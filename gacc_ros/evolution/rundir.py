"""The files of a run directory: every file name, spelled here once, and the checks of the
files other than the checkpoint against it before use.

A run folder of `gacc evolve` holds CHECKPOINT, LOG and BEST_TEAM (evolution/run.py writes
them) and RECORDING (recording/bag_resume.py); a task folder of a shaping run the same three,
its chain folder SHAPING and SHAPED (evolution/shaping_dir.py); an experiment run ROWS, ROBOTS
and DONE (experiment/grid.py writes them, analysis/kept.py checks them). Each file is read and
written by the module named beside it; the names live here, below them all, with the one reader
of the files that several layers read: read_log (generations.jsonl of a finished run) and
read_done (done.json).

generations.jsonl holds one line per finished generation, each the checkpoint log's summary
of that generation plus the seconds it took (and the caller's extra fields). A kill can only
leave the file one line behind the checkpoint or its last line cut short (the checkpoint is
written first); `check_log` keeps every line that agrees with the checkpoint and returns the
lines to write, and refuses anything else (another run's log, random bytes, a damaged line in
the middle) in one line naming the file. best_team.json must be a team of this very run.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Mapping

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
FLAG_NAMES = {"team": "team-size"}  # a run record's key -> the command-line flag that gives it


def check_version(doc: dict, where: str, what: str, reads: tuple[int, ...] = (1,), default: int | None = 1) -> int:
    """The format version of a run file's JSON mapping, the one scheme of every file here: an
    integer field 'format_version', absent in files written before it (read as `default`;
    None: required), refused in one line where this gacc_ros does not read it."""
    version = doc.get("format_version", default)
    if isinstance(version, bool) or version not in reads:
        raise ConfigError(f"{where}: {what} has format_version {version!r}; this gacc_ros reads "
                          f"{' and '.join(map(str, reads))}")
    return version


def check_params(given: dict, stored: dict, where) -> None:
    """Refuse a parameter in `given` that differs from the run's `stored` ones; generations
    may differ (a run may be continued further)."""
    for key, value in given.items():
        if key == "kernel" and value != stored.get(key):  # the checkpoint's reading: 1 if it names none
            raise ConfigError(f"parameter 'kernel' = {value} contradicts {where}: it holds a run of kernel version "
                              f"{stored.get(key)}, and a run never resumes across kernel versions")
        if key != "generations" and value != stored.get(key):
            raise ConfigError(f"parameter '{key}' = {value} contradicts {where}: it holds {stored.get(key)}")


@dataclasses.dataclass(frozen=True)
class RunRecord:
    """What a checkpoint says its run is (its run record, checked by evolution/checkpoint.py):
    the one place a run in a folder is compared with the run a caller asks for."""

    method: str
    env: str
    team: int
    seed: int
    params: dict
    done: int  # generations finished
    where: str  # the checkpoint file, named in refusals

    @classmethod
    def of(cls, run: dict, where) -> "RunRecord":
        return cls(run["method"], run["env"], run["team_size"], run["seed"], dict(run["params"]), len(run["log"]),
                   str(where))

    def compatible_with(self, spec) -> None:
        """Refuse in one line a run that is not this one: `spec` is an evolution.start.RunSpec,
        or a mapping of what a command line gives (method, env, team, seed, params,
        generations, None where not given; named as flags). The parameters must agree but for
        generations, which may only be at least those done."""
        flags = isinstance(spec, Mapping)
        given = dict(spec) if flags else {"method": spec.method, "env": spec.env, "team": spec.team,
                                          "seed": spec.seed, "params": spec.params, "generations": spec.generations}
        for key in ("method", "env", "team", "seed"):
            mine = given.get(key)
            if mine is not None and str(mine) != str(getattr(self, key)):
                named = FLAG_NAMES.get(key, key) if flags else key
                raise ConfigError(f"{'--' * flags}{named} {mine} contradicts {self.where}: it holds a run with "
                                  f"{key} {getattr(self, key)}")
        check_params(given.get("params") or {}, self.params, self.where)
        generations = given.get("generations")
        if generations is not None and generations < self.done:
            raise ConfigError(f"{'--' * flags}generations {generations}: {self.where} holds a run that has already "
                              f"done {self.done}")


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


MAX_GENERATIONS = 100_000  # lines of one generation log; Table 1 runs 100 (the bound of params.SPECS too)


def json_strict(text: str):
    """JSON without NaN or infinities (json.loads takes them; a gacc file never holds them)."""
    def refuse(const):
        raise ValueError(f"{const} is not a finite number")

    return json.loads(text, parse_constant=refuse)


def read_done(path: Path) -> dict:
    """An experiment run's marker, done.json: a bounded JSON mapping without NaN or infinities
    whose 'spec' is a mapping (the run it records); else one ConfigError line."""
    from gacc_ros.validation.files import read_text

    try:
        marker = json_strict(read_text(path, "run marker", 1 << 20))
    except (ValueError, RecursionError):
        marker = None
    if not isinstance(marker, dict) or not isinstance(marker.get("spec"), dict):
        raise ConfigError(f"{path}: not a readable run marker")
    return marker


def read_log(path: Path, strict: bool = True, numbers: tuple[str, ...] = ()) -> list[dict]:
    """The one reader of a finished run's generations.jsonl without its checkpoint (a kept or
    copied run): bounded UTF-8 text, one JSON object per line without NaN or infinities, for
    each key of `numbers` a finite number or null. strict: every line whole and the generations
    numbered one after another from 0 or 1 (CCGA and MESP number their first generation 1);
    else (a run still going) a line that a kill cut short is left out. Else one ConfigError line."""
    from gacc_ros.validation.files import read_text

    rows = []
    for k, line in enumerate(read_text(path, "generation log").splitlines(), 1):
        if k > MAX_GENERATIONS:
            raise ConfigError(f"{path}: more than {MAX_GENERATIONS} generations")
        row = _log_line(path, k, line, strict)
        if row is None:
            continue
        want = (0, 1) if not rows else (rows[0]["generation"] + len(rows),)
        g = row.get("generation")
        if strict and (isinstance(g, bool) or g not in want):
            raise ConfigError(f"{path}: line {k}: 'generation' is {g!r}, expected {' or '.join(map(str, want))}")
        for key in numbers:
            v = row.get(key)
            if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float)) or abs(v) == float("inf")):
                raise ConfigError(f"{path}: line {k}: '{key}' must be a finite number or null, got {v!r}")
        rows.append(row)
    return rows


def _log_line(path: Path, k: int, line: str, strict: bool) -> dict | None:
    """Line k of a generation log as a mapping; None for a line a kill cut short (not strict)."""
    try:
        row = json_strict(line)
    except ValueError as exc:
        if "finite" in str(exc):
            raise ConfigError(f"{path}: line {k}: {exc}") from None
        if strict:
            raise ConfigError(f"{path}: line {k} is not JSON") from None
        return None
    except RecursionError:
        raise ConfigError(f"{path}: line {k} is nested too deeply") from None
    if not isinstance(row, dict):
        if strict:
            raise ConfigError(f"{path}: line {k} is not a JSON object")
        return None
    return row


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


@dataclasses.dataclass(frozen=True)
class RunDir:
    """A run folder of evolution/run.py: where each of its files is, and its reads (checked)
    and writes. Writes are atomic but the log's, whose cut last line check_log rebuilds."""

    path: Path

    def __post_init__(self):
        object.__setattr__(self, "path", Path(self.path))

    checkpoint = property(lambda self: self.path / CHECKPOINT)
    log = property(lambda self: self.path / LOG)
    best_team = property(lambda self: self.path / BEST_TEAM)
    recording = property(lambda self: self.path / RECORDING)

    def read_checkpoint(self) -> tuple[dict, dict]:
        """(run record, algorithm state), checked (evolution/checkpoint.py)."""
        from gacc_ros.evolution import checkpoint

        return checkpoint.read(self.checkpoint)

    def record(self) -> RunRecord:
        return RunRecord.of(self.read_checkpoint()[0], self.checkpoint)

    def write_checkpoint(self, run: dict, state: dict) -> None:
        import numpy as np

        from gacc_ros.io.atomic import write_atomic

        arrays = {"run": np.array(json.dumps(run)), **{f"a_{k}": v for k, v in state.items()}}
        write_atomic(self.checkpoint, lambda fh: np.savez(fh, **arrays))

    def check_log(self, log: list[dict], shift: int = 0) -> str:
        return check_log(self.log, log, shift)

    def write_log(self, text: str) -> None:
        from gacc_ros.io.atomic import write_atomic

        write_atomic(self.log, text)

    def append_log(self, line: dict) -> None:
        from gacc_ros.io.atomic import writing

        with writing(self.log), open(self.log, "a") as fh:  # a cut line: rebuilt on resume (check_log)
            fh.write(json.dumps(line) + "\n")

    def read_best_team(self, run: dict):
        return check_best_team(self.best_team, run)

    def write_best_team(self, team, meta: dict) -> Path:
        from gacc_ros.io import weights as wio

        return wio.save_team(self.best_team, team, meta)
