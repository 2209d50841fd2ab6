"""The shaping phase (section 4.2) and the evolution-phase initialisation it feeds (4.4).

CONE evolves the seven shaping tasks shape-1 .. shape-7 in order (obstacle avoidance with two
robots, then detection and gripping of A and B blocks with one robot); each task's
populations start from burst-mutated copies of the previous task's fittest controller
(the first from uniform random genes). The result is the fittest shaped controller (4, 24).
Decisions (docs/evolution.md): a task runs `shaping_generations` generations with
`shaping_population` genotypes per population (4.2 gives neither); the fittest controller of
a two-robot task is robot 0's of the fittest team (both share the team's fitness); task k's
run seed is derived from the shaping seed and k.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gacc_ros.evolution import start as boundary
from gacc_ros.seeds import sub_seed

SHAPED_FILENAME = "shaped_controller.json"
TASKS = tuple(f"shape-{k}" for k in range(1, 8))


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


def run_shaping(out_dir, params: dict, seed: int, tasks=None, workers: int = 1, resume: bool = False,
                progress: bool = True, method: str = "cone") -> np.ndarray:
    """Run the tasks (default TASKS; (name, robots) pairs may be given for tests) in order and
    write out_dir/shaped_controller.json; returns the fittest shaped controller (4, 24).
    With resume, finished tasks are read back from their checkpoints and a killed one continues."""
    out = Path(out_dir)
    p = shaping_params(params)
    tasks = [(t, task_robots(t)) if isinstance(t, str) else tuple(t) for t in (tasks or TASKS)]
    controller, fitness, last = None, float("nan"), None
    for k, (task, robots) in enumerate(tasks):
        task_seed = sub_seed(seed, k)
        sub = out / f"task{k + 1}-{task}"
        spec = boundary.RunSpec(method, task, robots, shaping_params(params, task), task_seed,
                                p["shaping_generations"], controller, source=f"shaping {task}")
        go = boundary.start_or_resume if resume else boundary.start
        res = go(spec, sub, workers=workers, progress=progress)
        controller, fitness, last = res["best_team"][0].copy(), res["best_fitness"], task
        if progress:
            import sys

            print(f"shaping {task}: fittest controller fitness {fitness:.3f}", file=sys.stderr)
    from gacc_ros.io import weights as wio

    wio.save_controller(out / SHAPED_FILENAME, controller, {
        "method": method, "env": last, "generation": p["shaping_generations"], "seed": int(seed),
        "fitness": float(fitness), "gene_range": p["gene_range"], "phase": "shaping", "tasks": [t for t, _ in tasks]})
    return controller
