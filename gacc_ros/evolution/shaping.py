"""The shaping phase (section 4.2) and the evolution-phase initialisation it feeds (4.4).

CONE evolves the seven shaping tasks shape-1 .. shape-7 in order (obstacle avoidance with two
robots, then detection and gripping of A and B blocks with one robot); each task's
populations start from burst-mutated copies of the previous task's fittest controller
(the first from uniform random genes). The result is the fittest shaped controller (4, 24).
Decisions (docs/evolution.md): a task runs `shaping_generations` generations with
`shaping_population` genotypes per population (4.2 gives neither); the fittest controller of
a two-robot task is robot 0's of the fittest team (both share the team's fitness); task k's
run seed is derived from the shaping seed and k.
Restarts (I-11a): the chain runs `shaping_restarts` times, restart r from seeds derived from
(seed, r) (restart 0 is the single chain of earlier versions, in out_dir itself; restart r in
out_dir/restart<r>), and the shaped controller is the restart whose controller, cloned over
the validation team, places most blocks on the validation seeds. One chain's result varies
with its seed from about 2 to 19 blocks per epoch cloned over 20 robots in environment 4.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gacc_ros.evolution.start import RunSpec, start, start_or_resume
from gacc_ros.evolution.rundir import SHAPED as SHAPED_FILENAME
from gacc_ros.seeds import sub_seed, sub_seeds

TASKS = tuple(f"shape-{k}" for k in range(1, 9))  # the first shaping_tasks of them run (I-11b)
# I-11a: what a restart's shaped controller is judged on: environment 4 (the schema binds, both
# types matter), 20 robots, 5 lifetimes of 2 x 1000 iterations, on seeds from a word no test
# phase or simulate uses
VALIDATION = {"env": "4", "team": 20, "lifetimes": 5, "epochs": 2, "iterations": 1000, "seed_word": 4_211}


def task_robots(task: str) -> int:
    from gacc_ros.task import environments

    return int(environments.get(task).robots)


def shaping_params(params: dict, task: str | None = None) -> dict:
    """The parameters of a shaping task: shaping_population genotypes, and the task's own light
    setting at the start of an epoch where it fixes one (I-11)."""
    p = dict(params)
    if p["genotypes_per_population"] == 0:
        p["genotypes_per_population"] = p["shaping_population"]
    if int(p.get("shaping_epochs", 0)) > 0:
        p["epochs"] = p["shaping_epochs"]
    if task is not None:
        from gacc_ros.task import environments

        env = environments.registry().get(task)  # tests chain other evaluators' tasks too
        if env is not None and env.light is not None:
            p["initial_light"] = env.light
    return p


def tasks_of(params: dict) -> tuple[str, ...]:
    """The tasks a shaping run with these parameters runs, in order (I-11b)."""
    return TASKS[: int(params.get("shaping_tasks", 7))]


def chains(out: Path, params: dict, seed: int) -> list[tuple[Path, int]]:
    """(folder, seed) of each restart's chain (I-11a): restart 0 in `out` with the run's seed."""
    return [(out, seed) if r == 0 else (out / f"restart{r}", sub_seed(seed, 1000 + r))
            for r in range(int(params.get("shaping_restarts", 1)))]


def task_dir(chain_folder: Path, k: int, task: str) -> Path:
    """Task k's folder (from 0) in a chain's folder: task<k+1>-<task>."""
    return chain_folder / f"task{k + 1}-{task}"


def task_folders(out: Path, params: dict, seed: int) -> list[tuple[Path, str, int]]:
    """(folder, task, seed) of every task of every restart: what a shaping run in `out` writes."""
    return [(task_dir(folder, k, task), task, sub_seed(chain_seed, k))
            for folder, chain_seed in chains(Path(out), params, seed) for k, task in enumerate(tasks_of(params))]


def task_spec(params: dict, task: str, robots: int, seed: int, controller=None, method: str = "cone"):
    """The run of one shaping task: its parameters, seed and starting controller."""
    return RunSpec(method, task, robots, shaping_params(params, task), seed, shaping_params(params)["shaping_generations"],
                   controller, source=f"shaping {task}")


def run_shaping(out_dir, params: dict, seed: int, tasks=None, workers: int = 1, resume: bool = False,
                progress: bool = True, method: str = "cone", validation: dict | None = None) -> np.ndarray:
    """Run the tasks (default TASKS; (name, robots) pairs may be given for tests) in order,
    `shaping_restarts` times (I-11a), and write out_dir/shaped_controller.json; returns the
    shaped controller (4, 24), the restart's that validates best (`validation`, default
    VALIDATION). With resume, finished tasks are read back from their checkpoints and a killed
    one continues."""
    import sys

    out = Path(out_dir)
    p = shaping_params(params)
    tasks = [(t, task_robots(t)) if isinstance(t, str) else tuple(t) for t in (tasks or tasks_of(params))]
    restarts = int(params.get("shaping_restarts", 1))
    results = [_chain(folder, params, chain_seed, tasks, workers, resume, progress, method)
               for folder, chain_seed in chains(out, params, seed)]
    scores = [float("nan")] * restarts
    best = 0
    if restarts > 1:
        scores = [validate(c, params, validation or VALIDATION, workers) for c, _ in results]
        best = int(np.argmax(scores))
        if progress:
            print("shaping: validation, blocks per epoch cloned over the validation team: "
                  + ", ".join(f"restart {r} {v:.2f}" for r, v in enumerate(scores)) + f"; chosen: restart {best}",
                  file=sys.stderr)
    controller, fitness = results[best]
    from gacc_ros.io import weights as wio

    wio.save_controller(out / SHAPED_FILENAME, controller, {
        "method": method, "env": tasks[-1][0], "generation": p["shaping_generations"], "seed": int(seed),
        "fitness": float(fitness), "gene_range": p["gene_range"], "phase": "shaping", "tasks": [t for t, _ in tasks],
        "restart": best, "validation": [round(v, 6) for v in scores] if restarts > 1 else None})
    return controller


def _chain(out: Path, params: dict, seed: int, tasks, workers: int, resume: bool, progress: bool,
           method: str) -> tuple[np.ndarray, float]:
    """One shaping chain in `out`: (its last task's fittest controller (4, 24), its fitness)."""
    import sys

    controller, fitness = None, float("nan")
    for k, (task, robots) in enumerate(tasks):
        spec = task_spec(params, task, robots, sub_seed(seed, k), controller, method)
        go = start_or_resume if resume else start
        res = go(spec, task_dir(out, k, task), workers=workers, progress=progress)
        controller, fitness = res["best_team"][0].copy(), res["best_fitness"]
        if progress:
            print(f"shaping {task}: fittest controller fitness {fitness:.3f}", file=sys.stderr)
    return controller, float(fitness)


def validate(controller: np.ndarray, params: dict, validation: dict, workers: int = 1) -> float:
    """I-11a: blocks placed per epoch by `controller` (4, 24) cloned over the validation team,
    mean over the validation lifetimes (their seeds depend on nothing but the validation)."""
    from gacc_ros import params as P
    from gacc_ros.evaluation import make_evaluator

    v = validation
    vp = P.merge(params, {"epochs": v["epochs"], "iterations": v["iterations"]}, "shaping validation")
    teams = np.repeat(np.repeat(np.asarray(controller)[None, None], v["team"], axis=1), v["lifetimes"], axis=0)
    with make_evaluator(v["env"], v["team"], vp, workers) as ev:
        return float(ev.evaluate(teams, sub_seeds([v["seed_word"]], v["lifetimes"])).fitness.mean())
