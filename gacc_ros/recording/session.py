"""A recorded run: evolution.start's start or resume with its bag (and live view), the one
place `gacc evolve` and `gacc demo` start and resume a run.

A fresh run saves its recording settings to DIR/recording.json; a resume records the same
way, into the next bag folder (DIR/bag_2, ...), skipping the generations the bags already
hold (recording/bag_resume.py). `live` is the caller's live view (view.player.LiveFeed or
anything with BagWriter's methods); it gets every message the bag gets.
"""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

from gacc_ros.errors import ConfigError
from gacc_ros.evolution.start import OpenRun, RunSpec, open_run, resume as resume_run, start as start_run
from gacc_ros.evolution.rundir import RECORDING, RUN_FILES
from gacc_ros.recording import bag_resume



@dataclasses.dataclass(frozen=True)
class Recording:
    """How a run records: a bag or not, the fittest team's lifetime every `record_every`
    generations (0: never), `record_epochs` epochs of it, and with `record_last` the last
    generation's too (its fittest team so far is the run's fittest team)."""

    bag: bool = True
    record_every: int = 1
    record_epochs: int = 1
    record_last: bool = False

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


def held(out: Path) -> list[str]:
    """The files of a run that `out` already holds."""
    if not out.is_dir():
        return []
    return [f for f in RUN_FILES if (out / f).exists()] + [b.name for b in bag_resume.bag_dirs(out)]


def remove_run(out: Path) -> None:
    """Delete the files of the run in `out` (nothing else in the folder)."""
    for bag in bag_resume.bag_dirs(out) if out.is_dir() else []:
        shutil.rmtree(bag)
    for name in RUN_FILES:
        (out / name).unlink(missing_ok=True)


def _recorder(out: Path, run: dict, recording: Recording, bag: bool, live, generations: int):
    """A recorder into DIR/bag (DIR/bag_2, ... for resumed sessions), or None if nothing records."""
    from gacc_ros.recording.recorder import EvolutionRecorder

    if not bag and live is None:
        return None
    path, k = out / "bag", 1
    while path.exists():
        k += 1
        path = out / f"bag_{k}"
    return EvolutionRecorder(path if bag else None, run["method"], run["env"], run["team_size"], run["params"],
                             run["seed"], recording.record_every, recording.record_epochs, live=live,
                             last=generations if recording.record_last else None)


def _run(recorder, live, body):
    """body(hook) with the recorder's hook; close the live view (played out unless an error
    stopped the run) and then the bag."""
    finish = False
    try:
        res = body(None if recorder is None else recorder.on_generation)
        finish = True
    finally:
        try:
            if live is not None:
                if finish:
                    print("the live view plays the last recorded lifetime to its end (Ctrl-C stops it)", flush=True)
                live.close(finish=finish)
        finally:
            if recorder is not None:
                recorder.close()
    res["bag_dir"] = None if recorder is None else recorder.bag_dir
    return res


def start(spec: RunSpec, out: Path, recording: Recording, *, workers: int = 1, progress: bool = True,
          live=None) -> dict:
    """A new recorded run of `spec` in `out`; the final run record plus 'bag_dir'."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    bag_resume.save_settings(out, recording.as_dict())
    run = {"method": spec.method, "env": spec.env, "team_size": spec.team, "params": spec.params, "seed": spec.seed}
    recorder = _recorder(out, run, recording, recording.bag, live, spec.generations)
    return _run(recorder, live, lambda hook: start_run(spec, out, workers=workers, progress=progress,
                                                     on_generation=hook))


@dataclasses.dataclass
class Resumable:
    """A run directory checked for resuming (evolution.start.open_run) and its recording settings."""

    opened: OpenRun
    recording: Recording

    @property
    def run(self) -> dict:
        return self.opened.run


def open_resume(run_dir) -> Resumable:
    """Everything a recorded resume reads, checked once before any work."""
    opened = open_run(run_dir)
    stored = bag_resume.load_settings(opened.out)
    return Resumable(opened, Recording(**stored) if stored else Recording())


def check_given(res: Resumable, given: dict, record_every: int | None, record_epochs: int | None) -> None:
    """Refuse what a command line gives (`given`: RunRecord.compatible_with's mapping; the
    recording flags; None: not given) where it contradicts the run being resumed."""
    res.opened.record.compatible_with(given)
    where = res.opened.out / RECORDING
    for key, mine in (("record_every", record_every), ("record_epochs", record_epochs)):
        if mine is not None and mine != getattr(res.recording, key):
            raise ConfigError(f"--{key.replace('_', '-')} {mine} contradicts {where}: it holds a run recorded with "
                              f"{key.replace('_', ' ')} {getattr(res.recording, key)}")


def resume(res: Resumable, generations: int | None = None, *, bag: bool = True, workers: int = 1,
           progress: bool = True, live=None) -> dict:
    """Continue the run, recorded as its first session recorded (bag False: no bag this
    session); the final run record plus 'bag_dir' and 'already_complete'."""
    opened, recording = res.opened, res.recording
    complete = opened.complete(generations)
    recorder = None
    if not complete:
        recorder = _recorder(opened.out, opened.run, recording, bag and recording.bag, live,
                             generations or opened.run["generations"])
    hook = None if recorder is None else bag_resume.resumed_hook(recorder, opened.out, opened.run["log"], opened.renumbered)
    out = _run(recorder, live, lambda _: resume_run(opened, generations, workers=workers, progress=progress,
                                                   on_generation=hook))
    out["already_complete"] = complete
    return out
