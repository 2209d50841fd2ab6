"""Starting and resuming a run: where its method, environment, team and parameters are
resolved and checked once (sections 2.4, 4.4).

    start(RunSpec("cone", "4", 20, params, seed=1), out_dir)   # a new run
    resume(open_run(out_dir), generations=60)                  # continue it
    start_or_resume(spec, out_dir)                             # either, by what out_dir holds

`RunSpec` refuses an unknown method or environment, a team a shaping task does not take, and
a population that would not fit (params.check_size). `open_run` reads and checks everything
a resume reads (checkpoint.npz, generations.jsonl, best_team.json) once, before any work;
`resume` continues from what it read, bit-identical to an uninterrupted run.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Callable

import numpy as np

from gacc_ros import params as P
from gacc_ros.errors import ConfigError
from gacc_ros.evaluation import SYNTHETIC, Evaluator
from gacc_ros.evolution import checkpoint, registry
from gacc_ros.evolution.rundir import RunDir, RunRecord
from gacc_ros.evolution.run import loop, new_record


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """A run's settings, checked: one team size, the one the environment takes."""

    method: str
    env: str
    team: int
    params: dict
    seed: int = 0
    generations: int | None = None  # None: params["generations"]
    init_controller: np.ndarray | None = None
    source: str = "run"  # named in error messages

    def __post_init__(self):
        object.__setattr__(self, "env", str(self.env))
        object.__setattr__(self, "params", dict(self.params))
        if self.method not in registry.names():
            raise ConfigError(f"{self.source}: unknown method '{self.method}' (one of {', '.join(registry.names())})")
        robots = team_of(self.env)
        if robots is not None and robots != self.team:
            raise ConfigError(f"{self.source}: environment '{self.env}' is a shaping task for {robots} robot(s), "
                              f"not {self.team}")
        P.check_size(self.params, int(self.team), self.source)
        if not 0 <= int(self.seed) <= P.MAX_SEED:
            raise ConfigError(f"{self.source}: seed {self.seed} is outside [0, {P.MAX_SEED}]")
        if self.generations is None:
            object.__setattr__(self, "generations", self.params["generations"])


def team_of(env: str) -> int | None:
    """The team size environment `env` fixes (a shaping task), None if it takes any."""
    if str(env) == SYNTHETIC:
        return None
    from gacc_ros.task import environments

    return environments.get(str(env)).robots


@dataclasses.dataclass
class OpenRun:
    """A run directory read and checked for resuming: the checkpoint's run record and
    algorithm state, and the generation log to write back."""

    out: Path
    run: dict
    state: dict
    log_text: str
    renumbered: int = 0  # added to the generation numbers of a run written numbering from 0

    @property
    def record(self) -> RunRecord:
        return RunRecord.of(self.run, RunDir(self.out).checkpoint)

    @property
    def done(self) -> int:
        return len(self.run["log"])

    def complete(self, generations: int | None = None) -> bool:
        return self.done >= (generations or self.run["generations"])


def open_run(run_dir) -> OpenRun:
    """Everything resume reads, checked before use; one ConfigError line naming the file."""
    d = RunDir(run_dir)
    if not d.path.is_dir():
        raise ConfigError(f"{d.path}: no such run directory")
    run, state = d.read_checkpoint()
    shift = checkpoint.renumber(run)
    robots = team_of(run["env"])
    if robots is not None and robots != run["team_size"]:
        raise ConfigError(f"{d.checkpoint}: environment '{run['env']}' is a shaping task for {robots} robot(s), "
                          f"not {run['team_size']}")
    text = d.check_log(run["log"], shift)
    if d.best_team.exists():
        d.read_best_team(run)
    return OpenRun(d.path, run, state, text, shift)


def start(spec: RunSpec, out_dir, *, workers: int = 1, progress: bool = True, on_generation: Callable | None = None,
          evaluator: Evaluator | None = None, log_extra: Callable[[], dict] | None = None) -> dict:
    """A new run of `spec` (out_dir None: no files); returns the final run record."""
    run = new_record(spec.method, spec.env, spec.team, spec.seed, spec.generations, spec.params)
    algo = registry.create(spec.method, spec.team, spec.params, spec.seed, spec.init_controller)
    return loop(run, algo, out_dir, "", workers=workers, progress=progress, on_generation=on_generation,
                evaluator=evaluator, log_extra=log_extra)


def resume(opened: OpenRun, generations: int | None = None, *, workers: int = 1, progress: bool = True,
           on_generation: Callable | None = None, evaluator: Evaluator | None = None,
           log_extra: Callable[[], dict] | None = None) -> dict:
    """Continue `opened` up to `generations` (None: the stored target); returns the final run record."""
    if generations is not None and generations < opened.done:
        raise ConfigError(f"{opened.out}: the run has already done {opened.done} generations, more than {generations}")
    run = {**opened.run, "generations": int(generations or opened.run["generations"]), "log": list(opened.run["log"])}
    algo = registry.from_state(run["method"], opened.state, run["params"])
    return loop(run, algo, opened.out, opened.log_text, workers=workers, progress=progress,
                on_generation=on_generation, evaluator=evaluator, log_extra=log_extra)


def start_or_resume(spec: RunSpec, out_dir, **opts) -> dict:
    """Resume out_dir if it holds a checkpoint of this very run (RunRecord.compatible_with),
    else start `spec` there: for the experiment grid and shaping, which keep one run directory
    per run. `opts`: those of start and resume."""
    out = Path(out_dir)
    if not RunDir(out).checkpoint.exists():
        return start(spec, out, **opts)
    opened = open_run(out)
    opened.record.compatible_with(spec)
    return resume(opened, spec.generations, **opts)
