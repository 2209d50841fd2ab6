"""The test phase (section 4.5): the fittest team of a run executed for L lifetimes (default
100) without evolution, and what section 5 reads from it.

Per lifetime: the task performance (blocks placed in correct sequence, mean over the
lifetime's epochs, as the evolution's fitness), each robot's degree of specialization S
(equation 1) and label (2.2, 3.4; `gacc_ros.core.specialization`).
Per robot over the whole test phase: S = sum of switches / sum of possible switches and the
label of the summed behaviour counts ("applied at the end of each robot's lifetime in the
test phase", 3.4; we pool the L lifetimes so a team has one label per robot).
Per team: which specializations emerged (5.2): a label emerged in a team if at least one of
its robots carries it over the test phase; `emergence` gives the fraction of teams.

Decisions (docs/experiments.md):
- test lifetimes use seeds drawn from SeedSequence([run seed, TEST_STREAM]) so they never
  coincide with the generation seeds of the evolution; lesioned and unlesioned teams are run
  on the same seeds (a paired comparison);
- a lifetime has the run's epochs x iterations (4.5 says "each lifetime was 1000 simulation
  iterations"; we keep the evolution's lifetime so test and training fitness are comparable);
- labels are the roles of `core.specialization.roles` (I-21) where the evaluator reports
  per-robot counts (placements, drops in the zone, refused attempts), else the Behaviour labels:
  constructor, constructor/block dropping (5.2.2), constructor/idle (5.2.3), stuck carrier,
  carrier, and the behaviour labels (mover, gripper, detector, idle).
"""

from __future__ import annotations

import dataclasses
import sys
import time

import numpy as np

from gacc_ros.core import specialization as spec
from gacc_ros.seeds import sub_seeds
from gacc_ros.core.actions import Behaviour

TEST_STREAM = 0x7E57  # second word of the test seeds' SeedSequence

# column-friendly label names, in the order of the CSV columns
LABEL_KEYS: dict[int, str] = {
    int(Behaviour.MOVE): "mover",
    int(Behaviour.CARRY_A): "constructor_a",
    int(Behaviour.CARRY_B): "constructor_b",
    int(Behaviour.GRIP_A): "gripper_a",
    int(Behaviour.GRIP_B): "gripper_b",
    int(Behaviour.DETECT_A): "detector_a",
    int(Behaviour.DETECT_B): "detector_b",
    int(Behaviour.IDLE): "idle",
    spec.CONSTRUCTOR_DROPPING_A: "constructor_dropping_a",
    spec.CONSTRUCTOR_DROPPING_B: "constructor_dropping_b",
    spec.CONSTRUCTOR_IDLE_A: "constructor_idle_a",
    spec.CONSTRUCTOR_IDLE_B: "constructor_idle_b",
    spec.STUCK_CARRIER: "stuck_carrier",
    spec.CARRIER: "carrier",
    spec.NON_SPECIALISED: "non_specialised",
}
CONSTRUCTOR_IDLE = "constructor_idle"  # either type (the count of cidle)
# the paper's specialization names (5.2) -> our labels that make them
GROUPS: dict[str, tuple[str, ...]] = {
    "constructor": ("constructor_a", "constructor_b"),
    "constructor_block_dropping": ("constructor_dropping_a", "constructor_dropping_b"),
    "constructor_idle": (CONSTRUCTOR_IDLE,),
    "stuck_carrier": ("stuck_carrier",),
    "idle": ("idle",),
    "mover": ("mover",),
    "gripper": ("gripper_a", "gripper_b"),
    "detector": ("detector_a", "detector_b"),
    "any_specialised": tuple(v for k, v in LABEL_KEYS.items() if k != spec.NON_SPECIALISED),
}


def testing_seeds(run_seed: int, lifetimes: int) -> np.ndarray:
    """(L,) int64 seeds of the test lifetimes of a run; a pure function of the run seed."""
    return sub_seeds([run_seed, TEST_STREAM], lifetimes)



def constructor_idle(behaviour: np.ndarray, s: np.ndarray, threshold: float = 0.5,
                     share: float = spec.IDLE_SHARE) -> np.ndarray:
    """(..., 8) counts, (...) S -> (...) bool: specialised, carry + idle > 50%, each >= `share`
    (5.2.3 from the behaviour counts alone, where no per-robot counts are reported)."""
    b = np.asarray(behaviour, dtype=np.float64)
    total = np.maximum(b.sum(axis=-1), 1.0)
    carry = (b[..., Behaviour.CARRY_A] + b[..., Behaviour.CARRY_B]) / total
    idle = b[..., Behaviour.IDLE] / total
    return (np.asarray(s) < threshold) & (carry + idle > 0.5) & (carry >= share) & (idle >= share)


def team_labels(behaviour: np.ndarray, counts: dict, s: np.ndarray, threshold: float) -> tuple[np.ndarray, np.ndarray]:
    """(labels, cidle) of (..., n) robots: the roles (I-21) if per-robot counts are given, else
    the Behaviour labels and constructor_idle."""
    if counts:
        lab = spec.roles(behaviour, counts, s, threshold)
        return lab, np.isin(lab, (spec.CONSTRUCTOR_IDLE_A, spec.CONSTRUCTOR_IDLE_B))
    return spec.labels(behaviour, s, threshold), constructor_idle(behaviour, s, threshold)


def label_counts(labels: np.ndarray, cidle: np.ndarray) -> dict[str, np.ndarray]:
    """labels (..., n), cidle (..., n) bool -> name -> (...) robots with that label."""
    out = {name: (labels == code).sum(axis=-1) for code, name in LABEL_KEYS.items()}
    out[CONSTRUCTOR_IDLE] = np.asarray(cidle).sum(axis=-1)
    return out


@dataclasses.dataclass
class PhaseResult:
    """A team's test phase: L lifetimes of n robots.

    fitness (L,)   task performance per lifetime (mean blocks placed per epoch)
    placed (L, E)  blocks placed per epoch
    drops (L,)     blocks dropped by the team per lifetime (summed over epochs)
    S (L, n), labels (L, n), cidle (L, n)  per lifetime and robot
    robot_S (n,), robot_labels (n,), robot_cidle (n,)  per robot over the whole test phase
    robot_counts   name -> (L, n) per-robot counts per lifetime (placed, drops, zone_drops,
                   zone_grips, refused; empty if the evaluator does not report them)
    kinds (n,)     controller kind per robot (layout.KIND_*), seeds (L,), seconds
    """

    __test__ = False  # not a pytest test class

    fitness: np.ndarray
    placed: np.ndarray
    drops: np.ndarray
    behaviour: np.ndarray
    S: np.ndarray
    labels: np.ndarray
    cidle: np.ndarray
    robot_S: np.ndarray
    robot_labels: np.ndarray
    robot_cidle: np.ndarray
    kinds: np.ndarray
    seeds: np.ndarray
    seconds: float
    robot_counts: dict = dataclasses.field(default_factory=dict)

    @property
    def lifetimes(self) -> int:
        return len(self.fitness)

    def lifetime_counts(self) -> dict[str, np.ndarray]:
        """name -> (L,) robots with each label in each lifetime."""
        return label_counts(self.labels, self.cidle)

    def team_counts(self) -> dict[str, int]:
        """name -> robots with each label over the whole test phase."""
        return {k: int(v) for k, v in label_counts(self.robot_labels, self.robot_cidle).items()}

    def emerged(self) -> dict[str, bool]:
        """Paper specialization (GROUPS) -> whether at least one robot of the team has it."""
        counts = self.team_counts()
        return {g: any(counts[k] > 0 for k in keys) for g, keys in GROUPS.items()}

    def constructors(self) -> np.ndarray:
        """(n,) bool: robots specialised as constructors of either type, with or without block
        dropping or idling (the lesion's targets, 6.2)."""
        return np.isin(self.robot_labels, spec.CONSTRUCTOR_ROLES)


def run_test_phase(evaluator, team: np.ndarray, run_seed: int, lifetimes: int = 100, kinds=None,
                   threshold: float | None = None, chunk: int = 25, progress: bool = False,
                   label: str = "test phase") -> PhaseResult:
    """Execute `team` (n, 4, 24) for `lifetimes` lifetimes on `evaluator` (no evolution).

    kinds (n,) optional controller kinds (layout.KIND_*), e.g. from the lesion study.
    """
    team = np.asarray(team, dtype=np.float64)
    if team.ndim != 3:
        raise ValueError(f"team must be (n, 4, 24), got {team.shape}")
    if lifetimes < 1:
        raise ValueError("lifetimes must be at least 1")
    n = team.shape[0]
    thr = float(threshold if threshold is not None else evaluator.params.get("specialization_threshold", 0.5))
    kinds = np.zeros(n, dtype=np.int64) if kinds is None else np.asarray(kinds, dtype=np.int64).reshape(n)
    seeds = testing_seeds(run_seed, lifetimes)
    parts, t0 = [], time.monotonic()
    for lo in range(0, lifetimes, chunk):
        idx = slice(lo, min(lifetimes, lo + chunk))
        k = len(seeds[idx])
        parts.append(evaluator.evaluate(np.broadcast_to(team, (k,) + team.shape), seeds[idx],
                                        kinds=np.broadcast_to(kinds, (k, n))))
        if progress:
            print(f"{label}: {idx.stop}/{lifetimes} lifetimes, {time.monotonic() - t0:.1f} s", file=sys.stderr,
                  flush=True)
    from gacc_ros.evaluation.base import EvalResult

    res = EvalResult.concatenate(parts)
    s = spec.degree(res.switches, res.possible_switches)
    counts = res.robot_counts
    labels, cidle = team_labels(res.behaviour, counts, s, thr)
    total_b = res.behaviour.sum(axis=0)
    robot_s = spec.degree(res.switches.sum(axis=0), res.possible_switches * len(res.fitness))
    robot_labels, robot_cidle = team_labels(total_b, {k: v.sum(axis=0) for k, v in counts.items()}, robot_s, thr)
    drops = res.stats["drops"].sum(axis=1) if "drops" in res.stats else np.zeros(len(res.fitness))
    return PhaseResult(
        fitness=np.asarray(res.fitness, dtype=np.float64), placed=res.placed, drops=np.asarray(drops),
        behaviour=res.behaviour, S=s, labels=labels, cidle=cidle, robot_S=robot_s,
        robot_labels=robot_labels, robot_cidle=robot_cidle,
        kinds=kinds, seeds=seeds, seconds=time.monotonic() - t0, robot_counts=dict(counts))


def emergence(results: list[PhaseResult]) -> dict[str, float]:
    """Paper specialization -> fraction of the teams (one test phase each) in which it emerged (5.2)."""
    if not results:
        return {g: float("nan") for g in GROUPS}
    flags = [r.emerged() for r in results]
    return {g: float(np.mean([f[g] for f in flags])) for g in GROUPS}


def robot_rows(result: PhaseResult) -> list[dict]:
    """One dict per robot: S, label, share of each behaviour category over the test phase, and
    its blocks placed, drops (anywhere, in the zone), grips in the zone and refused attempts
    per lifetime (means over the test lifetimes)."""
    total = result.behaviour.sum(axis=0).astype(np.float64)
    share = total / np.maximum(total.sum(axis=1, keepdims=True), 1)
    rows = []
    for i in range(len(result.robot_S)):
        row = {"robot": i, "kind": int(result.kinds[i]), "S": round(float(result.robot_S[i]), 6),
               "label": LABEL_KEYS[int(result.robot_labels[i])], "constructor_idle": bool(result.robot_cidle[i]),
               "S_mean_lifetime": round(float(result.S[:, i].mean()), 6)}
        row.update({f"share_{b.name.lower()}": round(float(share[i, b]), 6) for b in Behaviour})
        row.update({f"{name}_per_lifetime": round(float(v[:, i].mean()), 6) for name, v in result.robot_counts.items()})
        rows.append(row)
    return rows


def lifetime_rows(result: PhaseResult, common: dict, lesioned: bool = False, n_lesioned: int = 0,
                  threshold: float = 0.5) -> list[dict]:
    """One tidy row per test lifetime: `common` (run columns) + performance + specialization."""
    counts = result.lifetime_counts()
    emerged = result.emerged()
    specialised = result.S < float(threshold)
    rows = []
    for k in range(result.lifetimes):
        row = dict(common)
        row.update({
            "lifetime": k, "test_seed": int(result.seeds[k]), "lesioned": bool(lesioned), "n_lesioned": int(n_lesioned),
            "placed": round(float(result.fitness[k]), 6), "placed_total": int(result.placed[k].sum()),
            "drops": int(result.drops[k]), **{name: int(result.robot_counts[name][k].sum()) if result.robot_counts else 0
                                              for name in ("zone_drops", "zone_grips")},
            "mean_S": round(float(result.S[k].mean()), 6),
            "n_specialised": int(specialised[k].sum()),
        })
        row.update({f"n_{name}": int(v[k]) for name, v in counts.items()})
        row.update({f"team_{g}": bool(v) for g, v in emerged.items()})
        rows.append(row)
    return rows
