"""A shaping run's folder (section 4.2; evolution/shaping.py runs it): its record, what
belongs to it, and whether it may be continued.

DIR/shaping.json keeps the seed and parameters of the first session, so that a resume
continues with them: settings that contradict the record, or a task checkpoint that does not
match the run the record describes, are refused in one line. A run's files (task folders,
restart folders, the shaped controller, the record) are only ever deleted together.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Callable

from gacc_ros import params as P
from gacc_ros.errors import ConfigError
from gacc_ros.evolution.rundir import SHAPED, SHAPING, RunDir, check_params, check_version
from gacc_ros.evolution.shaping import TASKS, shaping_params, task_dir, task_folders, task_robots, task_spec

FORMAT_VERSION = 1  # of shaping.json
KEYS = {"format_version", "seed", "params"}


def held(out: Path) -> list[Path]:
    """The files of a shaping run in `out`: any task folder, restart folder and record a run of
    any settings writes."""
    out = Path(out)
    tasks = [task_dir(out, k, task) for k, task in enumerate(TASKS)]
    paths = [out / SHAPING, *tasks, *sorted(out.glob("restart[0-9]*")), out / SHAPED]
    return [p for p in paths if p.exists() or p.is_symlink()]


def remove(out: Path) -> None:
    """Delete the shaping run in `out` (its files only)."""
    for path in held(out):
        shutil.rmtree(path) if path.is_dir() and not path.is_symlink() else path.unlink()


def write_record(out: Path, seed: int, params: dict) -> None:
    from gacc_ros.io.atomic import write_atomic

    doc = {"format_version": FORMAT_VERSION, "seed": seed, "params": params}
    write_atomic(Path(out) / SHAPING, json.dumps(doc, indent=1) + "\n")


def read_record(out: Path) -> tuple[int, dict] | None:
    """(seed, parameters) of shaping.json, checked; None if a run of an older version lacks it."""
    from gacc_ros.validation.files import read_text

    path = Path(out) / SHAPING
    if not path.exists():
        return None
    try:
        doc = json.loads(read_text(path, "shaping record"))
    except (ValueError, RecursionError):
        raise ConfigError(f"{path}: not valid JSON") from None
    if not isinstance(doc, dict) or set(doc) != KEYS:
        raise ConfigError(f"{path}: not a shaping record (format_version, seed, params)")
    check_version(doc, str(path), "shaping record", (FORMAT_VERSION,), default=None)
    seed = doc["seed"]
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= P.MAX_SEED:
        raise ConfigError(f"{path}: 'seed' must be a whole number in [0, {P.MAX_SEED}], got {seed!r}")
    if not isinstance(doc["params"], dict):
        raise ConfigError(f"{path}: 'params' must be a mapping")
    return seed, P.recorded(doc["params"], f"{path}: stored parameters")


def start_fresh(out: Path, seed: int, params: dict) -> None:
    """Replace whatever shaping run `out` holds by the record of a new one."""
    P.check_size(shaping_params(params), 2, "command line")  # shape-1 has the most robots
    remove(out)
    write_record(out, seed, params)


def resume_settings(out: Path, seed: int | None, given: dict, params: Callable[[], dict]) -> tuple[int, dict]:
    """The seed and parameters to continue the run in `out` with: its record's, where `seed`
    and `given` (what the command line sets; None, {}: nothing) must agree with them; a run
    without a record (an older version) continues with `seed` (None: 0) and `params()`. Every
    task checkpoint must be the run these settings make (RunRecord.compatible_with)."""
    where = f"--resume (the shaping run in {out})"
    stored = read_record(out)
    if stored is None:
        seed, params = seed or 0, params()
    else:
        if seed is not None and seed != stored[0]:
            raise ConfigError(f"--seed {seed} contradicts {where}: it has seed {stored[0]}")
        seed, params = stored
        check_params(given, params, where)
    for sub, task, task_seed in task_folders(out, params, seed):
        if RunDir(sub).checkpoint.exists():
            RunDir(sub).record().compatible_with(task_spec(params, task, task_robots(task), task_seed))
    return seed, params


def complete(out: Path, params: dict, seed: int) -> bool:
    """Whether every task of every restart has run its generations and the shaped controller is written."""
    if not (Path(out) / SHAPED).exists():
        return False
    want = shaping_params(params)["shaping_generations"]
    return all(RunDir(sub).checkpoint.exists() and RunDir(sub).record().done >= want
               for sub, _, _ in task_folders(out, params, seed))
