"""Can specialization emerge in this world? The measurements behind I-3b, I-9a and I-17.

Four studies, each a pure function of its seeds (`gacc study` writes them as a page):
- `reachability`: the share of robots that ever reach the type B settings, for random
  [-1, 1] networks and for burst-mutated copies of a given team, under each type reading;
- `rule_binding`: per environment, what the lesion study's heuristic team (6.2) places and
  how many of its placement attempts the assembly rule refuses, under each rule, beside the
  most a perfect team can place and Table 6's lesioned column;
- `s_distribution`: S (equation 1) and the labels (2.2, 3.4) of random networks, the two
  hand-written controllers and any given team, under the old and the new reading of S;
- `metric_log`: a CONE run's generations.jsonl as the metrics that show whether it specialises;
- `reference`: per environment and team, what the hand-written reference strategies place
  (the heuristic of 6.2, and the division of labour of 5.1 and 6.1 written in), the rows an
  evolved team is read against.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gacc_ros import params as P
from gacc_ros.core import specialization as spec
from gacc_ros.core import layout
from gacc_ros.core.actions import Behaviour

# the lesioned CONE teams of Table 6, team 50 / team 100
TABLE6_LESIONED = {"1": (5, 5), "2": (9, 10), "3": (17, 20), "4": (22, 23), "5": (26, 27), "6": (31, 34),
                   "7": (35, 32), "8": (36, 40), "9": (39, 41), "10": (40, 45)}
OLD_TYPES = {"type_choice": 0}
OLD_S = {"switch_categories": 0, "specialization_period": 1}


def _evaluate(env: str, teams: np.ndarray, seeds: np.ndarray, params: dict, kinds=None):
    from gacc_ros.evaluation.batch import BatchEvaluator

    return BatchEvaluator(env, teams.shape[1], params).evaluate(teams, seeds, kinds=kinds)


def reached_b(behaviour: np.ndarray, type_choice: int) -> np.ndarray:
    """(..., 8) counts -> (...) bool: the robot reached both type B settings (Table 4) at least
    once: one B light action under one type choice; a B light and a B gripper action otherwise."""
    b = np.asarray(behaviour)
    if type_choice:
        return b[..., Behaviour.DETECT_B] > 0
    return (b[..., Behaviour.DETECT_B] > 0) & (b[..., Behaviour.GRIP_B] > 0)


def reachability(params: dict, env: str = "4", team_size: int = 20, teams: int = 50, seed: int = 0,
                 base_team: np.ndarray | None = None) -> list[dict]:
    """Rows (source, type_choice, initial_light, reached_b, light_action_a, carried_b, fitness)
    for random networks and, with base_team (n, 4, 24), for `teams` burst-mutated copies of it
    (4.4's operator). reached_b counts robots that chose B by their own actions."""
    from gacc_ros.evolution.operators import burst_mutation

    rng = np.random.default_rng(seed)
    g = params["gene_range"]
    sources = {"random [-1, 1] networks": rng.uniform(-g, g, (teams, team_size, 4, 24))}
    if base_team is not None:
        base = np.broadcast_to(np.asarray(base_team, dtype=np.float64), (teams,) + np.shape(base_team))
        sources["mutants of the given team"] = burst_mutation(base, rng, params["mutation_prob"],
                                                              params["cauchy_scale"], g)
    rows = []
    seeds = np.arange(teams, dtype=np.int64) + seed
    # the old reading, the one type choice from the old all-A start, and today's defaults
    readings = ((0, 1), (1, 1), (1, 3))
    for name, pop in sources.items():
        for tc, start in readings:
            r = _evaluate(env, pop, seeds, P.merge(params, {"type_choice": tc, "initial_light": start}))
            b = r.behaviour
            rows.append({"source": name, "type_choice": tc, "initial_light": start, "robots": int(b[..., 0].size),
                         "reached_b": float(reached_b(b, tc).mean()),
                         "light_action_a": float((b[..., Behaviour.DETECT_A] > 0).mean()),
                         "carried_b": float((b[..., Behaviour.CARRY_B] > 0).mean()),
                         "fitness": float(r.fitness.mean())})
    return rows


def rule_binding(params: dict, envs=None, team_size: int = 20, lifetimes: int = 10, seed: int = 100,
                 rules=(0, 1), controllers=("heuristic", "sensed")) -> list[dict]:
    """Per environment, rule and hand-written controller (layout.CONTROLLER_KINDS): the team's
    blocks placed and refused placement attempts per epoch."""
    from gacc_ros.task import capacity, environments

    envs = envs or environments.gacc_names()
    rows = []
    seeds = np.arange(lifetimes, dtype=np.int64) + seed
    for env, rule, controller in ((e, r, c) for e in envs for r in rules for c in controllers):
        kinds = np.full(team_size, layout.CONTROLLER_KINDS[controller])
        p = P.merge(params, {"assembly_rule": rule})
        r = _evaluate(env, np.zeros((lifetimes, team_size, 4, 24)), seeds, p, kinds)
        placed = r.placed.astype(float)
        attempts = r.stats["place_attempts"]
        rows.append({"env": env, "rule": rule, "controller": controller, "placed": float(placed.mean()),
                     "placed_sd": float(placed.mean(axis=1).std()),
                     "refused_per_epoch": float((attempts - placed).mean()),
                     "refused_share": float((attempts - placed).sum() / max(attempts.sum(), 1)),
                     "capacity": capacity.max_placeable(env, mode=rule)[0],
                     "blocks": environments.get(env).blocks,
                     "table6_lesioned_50": TABLE6_LESIONED.get(env, (None, None))[0]})
    return rows


def label_shares(labels: np.ndarray) -> dict[str, float]:
    labels = np.asarray(labels).reshape(-1)
    names, counts = np.unique([spec.label_name(x) for x in labels], return_counts=True)
    return {str(k): float(v) / len(labels) for k, v in zip(names, counts)}


def s_distribution(params: dict, env: str = "4", team_size: int = 20, lifetimes: int = 20, seed: int = 0,
                   teams: dict[str, np.ndarray] | None = None) -> list[dict]:
    """Rows (controller, reading, S quantiles, share specialised, label shares) per robot lifetime."""
    rng = np.random.default_rng(seed)
    g = params["gene_range"]
    zeros = np.zeros((lifetimes, team_size, 4, 24))
    cases = {"random [-1, 1] networks": (rng.uniform(-g, g, (lifetimes, team_size, 4, 24)), None),
             "heuristic (6.2)": (zeros, np.full(team_size, layout.KIND_HEURISTIC)),
             "sensed heuristic (I-18a)": (zeros, np.full(team_size, layout.KIND_SENSED))}
    for name, team in (teams or {}).items():
        team = np.asarray(team, dtype=np.float64)
        cases[name] = (np.broadcast_to(team, (lifetimes,) + team.shape), None)
    seeds = np.arange(lifetimes, dtype=np.int64) + seed
    thr = params["specialization_threshold"]
    rows = []
    for name, (pop, kinds) in cases.items():
        for reading, over in (("actions, every iteration (old)", OLD_S), ("behaviours, activity periods", {})):
            p = P.merge(params, over)
            r = _evaluate(env, pop, seeds, p, kinds)
            s = spec.degree(r.switches, r.possible_switches)
            q10, q50, q90 = np.quantile(s, [0.1, 0.5, 0.9])
            rows.append({"controller": name, "reading": reading, "S_mean": float(s.mean()), "S_q10": float(q10),
                         "S_median": float(q50), "S_q90": float(q90), "specialised": float((s < thr).mean()),
                         "labels": label_shares(spec.labels(r.behaviour, s, thr)),
                         "fitness": float(r.fitness.mean())})
    return rows


def metric_log(path: str | Path) -> list[dict]:
    """A CONE run's generations.jsonl, reduced to the specialization metrics: GDM/SDM fractions,
    inter-population recombinations, GST, SST, mean S and the fittest team's fitness."""
    keys = ("generation", "best", "mean", "gst", "sst", "inter", "sdm_similar", "gdm_similar", "mean_S", "labels")
    from gacc_ros.evolution.rundir import read_log

    return [{k: row.get(k) for k in keys} for row in read_log(Path(path))]


def moves(values: list) -> int:
    """How many times a logged threshold changed between consecutive generations."""
    v = [x for x in values if x is not None]
    return int(sum(1 for a, b in zip(v, v[1:]) if a != b))


# the reference strategies: name -> what it is (control/policies.py has the controllers)
REFERENCE = {
    "H0 heuristic": "the heuristic of 6.2: carries every block home and retries it, never drops",
    "H1 dropper": "drops a refused block at once and leaves the zone; ignores free blocks in the zone",
    "H3 fetcher": "H1, and in the zone with nothing in hand fetches a free block that may be placed now",
    "H2 waiters": "c robots wait in the zone and fetch (as H3 there); the others are H1",
}
# the columns of `reference`'s rows (reference.csv)
REFERENCE_COLS = ["env", "team", "strategy", "waiters", "placed", "placed_sd", "drops", "zone_grips", "capacity",
                  "blocks"]


def waiters(team_size: int, share: float = 0.1) -> int:
    """H2's zone robots: a share of the team, at least one (2 of 20, 5 of 50)."""
    return max(1, int(round(share * team_size)))


def reference_kinds(strategy: str, team_size: int, share: float = 0.1) -> np.ndarray:
    """(n,) controller kinds of a reference strategy's team (REFERENCE)."""
    single = {"H0 heuristic": layout.KIND_HEURISTIC, "H1 dropper": layout.KIND_DROPPER,
              "H3 fetcher": layout.KIND_FETCHER}
    if strategy in single:
        return np.full(team_size, single[strategy], dtype=np.int64)
    kinds = np.full(team_size, layout.KIND_DROPPER, dtype=np.int64)
    kinds[: waiters(team_size, share)] = layout.KIND_WAITER
    return kinds


def reference(params: dict, envs=("4", "9"), teams=(20, 50), lifetimes: int = 5, seed: int = 0,
              share: float = 0.1) -> list[dict]:
    """Rows (env, team, strategy, waiters, placed per epoch and its sd over lifetimes, drops and
    grips inside the zone per epoch, capacity, blocks) for each environment, team size and reference strategy, with
    seeds seed .. seed + lifetimes - 1 and the epochs and iterations of `params`."""
    from gacc_ros.task import capacity, environments

    seeds = np.arange(lifetimes, dtype=np.int64) + seed
    rows = []
    for env in envs:
        cap = capacity.max_placeable(env, mode=params["assembly_rule"])[0]
        for n in teams:
            for strategy in REFERENCE:
                r = _evaluate(env, np.zeros((lifetimes, n, 4, 24)), seeds, params, reference_kinds(strategy, n, share))
                placed = r.placed.astype(float)
                rows.append({"env": env, "team": int(n), "strategy": strategy,
                             "waiters": waiters(n, share) if strategy == "H2 waiters" else 0,
                             "placed": float(placed.mean()), "placed_sd": float(placed.mean(axis=1).std()),
                             "drops": float(r.stats["drops"].mean()),
                             "zone_grips": float(r.stats["zone_grips"].mean()), "capacity": int(cap),
                             "blocks": environments.get(env).blocks})
    return rows
