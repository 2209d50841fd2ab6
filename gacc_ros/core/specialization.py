"""Degree of behavioural specialization S (equation 1, section 2.2) and specialization labels
(sections 2.2 and 3.4), computed from the Behaviour counts an Evaluator returns.

Labelling rule (our reading of 2.2 and 3.4, docs/evolution.md):
- a controller is *specialised* iff S = A / N < threshold (0.5);
- its label is the Behaviour category executed in more than 50% of its iterations (2.2),
  otherwise its most executed category (3.4: "labeled according to a robot's most executed
  action"); ties go to the lowest category index so the label is deterministic;
- a non-specialised controller gets NON_SPECIALISED (-1).
Category -> label name (3.4): CARRY_A/CARRY_B = type A/B constructor (moving with a gripped
block), MOVE = mover, GRIP_A/B = type A/B gripper, DETECT_A/B = type A/B detector, IDLE = idle
(the 'idle' part of 5.2.3's Constructor/Idle).

`roles` adds what the behaviour counts alone cannot tell (I-21): whether a carrier places,
drops refused blocks, idles or is stuck in the zone, from the per-robot counts of a lifetime.
"""

from __future__ import annotations

import numpy as np

from gacc_ros.core.actions import Behaviour

NON_SPECIALISED = -1

LABEL_NAMES: dict[int, str] = {
    Behaviour.MOVE: "mover",
    Behaviour.CARRY_A: "type A constructor",
    Behaviour.CARRY_B: "type B constructor",
    Behaviour.GRIP_A: "type A gripper",
    Behaviour.GRIP_B: "type B gripper",
    Behaviour.DETECT_A: "type A detector",
    Behaviour.DETECT_B: "type B detector",
    Behaviour.IDLE: "idle",
    NON_SPECIALISED: "non-specialised",
}


# the roles of 5.2 beyond the behaviour categories (codes 0-7 are the Behaviour labels)
CONSTRUCTOR_DROPPING_A, CONSTRUCTOR_DROPPING_B = 8, 9  # 5.2.2
CONSTRUCTOR_IDLE_A, CONSTRUCTOR_IDLE_B = 10, 11  # 5.2.3
STUCK_CARRIER = 12  # 6.1: holds a block the zone refuses, retrying, most of its lifetime
CARRIER = 13  # carries most of its lifetime but places nothing
LABEL_NAMES.update({CONSTRUCTOR_DROPPING_A: "type A constructor/block dropping",
                    CONSTRUCTOR_DROPPING_B: "type B constructor/block dropping",
                    CONSTRUCTOR_IDLE_A: "type A constructor/idle", CONSTRUCTOR_IDLE_B: "type B constructor/idle",
                    STUCK_CARRIER: "stuck carrier", CARRIER: "carrier"})
CONSTRUCTOR_ROLES = (int(Behaviour.CARRY_A), int(Behaviour.CARRY_B), CONSTRUCTOR_DROPPING_A, CONSTRUCTOR_DROPPING_B,
                     CONSTRUCTOR_IDLE_A, CONSTRUCTOR_IDLE_B)
IDLE_SHARE = 0.1  # the least share of idling (and of carrying) that makes a constructor/idle


def roles(behaviour: np.ndarray, counts: dict, s: np.ndarray, threshold: float = 0.5) -> np.ndarray:
    """The paper's role per controller (3.4, 5.2; I-21), (...) int64.

    behaviour (..., 8) Behaviour counts (one per iteration); counts: name -> (...) per-robot
    counts over the same iterations ("placed", "zone_drops", "refused"; layout.ROBOT_COUNTS);
    s (...) degrees of specialization. In order:
    - S >= threshold: NON_SPECIALISED;
    - refused placement attempts in more than half of its iterations: STUCK_CARRIER (the
      carriers "concurrently attempting to place blocks" of 6.1);
    - carrying more than half its iterations, or carrying and idling together more than half
      with each at least IDLE_SHARE ("constructor or idle for more than 50%", 5.2.3):
      a constructor if it placed at least one block, typed by the type it carried most; with a
      drop in the zone, constructor/block dropping (5.2.2); else, with IDLE_SHARE idling,
      constructor/idle (5.2.3); else constructor (5.2.1). Placing nothing: CARRIER;
    - otherwise the Behaviour label (labels).
    """
    b = np.asarray(behaviour, dtype=np.float64)
    total = np.maximum(b.sum(axis=-1), 1.0)
    carry = (b[..., Behaviour.CARRY_A] + b[..., Behaviour.CARRY_B]) / total
    idle = b[..., Behaviour.IDLE] / total
    placed = np.asarray(counts["placed"]) > 0
    dropping = np.asarray(counts["zone_drops"]) > 0
    stuck = np.asarray(counts["refused"]) / total > 0.5
    b_type = b[..., Behaviour.CARRY_B] > b[..., Behaviour.CARRY_A]  # carried B more than A
    carrying = (carry > 0.5) | ((carry + idle > 0.5) & (carry >= IDLE_SHARE) & (idle >= IDLE_SHARE))
    role = np.where(dropping, CONSTRUCTOR_DROPPING_A,
                    np.where(idle >= IDLE_SHARE, CONSTRUCTOR_IDLE_A, int(Behaviour.CARRY_A))) + b_type
    role = np.where(carrying, np.where(placed, role, CARRIER), labels(behaviour, s, threshold))
    role = np.where(stuck, STUCK_CARRIER, role)
    return np.where(np.asarray(s) < threshold, role, NON_SPECIALISED).astype(np.int64)


def possible_switches(epochs: int, iterations: int, period: int) -> int:
    """N of equation 1: one possible switch between consecutive whole activity periods of
    `period` iterations, within each epoch (I-17); a trailing partial period is not counted."""
    return epochs * max(0, iterations // period - 1)


def degree(switches: np.ndarray, possible_switches: int) -> np.ndarray:
    """S = A / N (equation 1): 0 is a perfect specialist, 1 switches every iteration."""
    return np.asarray(switches, dtype=np.float64) / max(1, int(possible_switches))


def dominant_behaviour(behaviour: np.ndarray) -> np.ndarray:
    """(..., 8) counts -> (...,) the category above 50% of the iterations, else the most
    executed one. The majority category is always also the most executed, so this is argmax;
    the two-step wording is kept in `majority` for reports."""
    return np.argmax(np.asarray(behaviour), axis=-1)


def majority(behaviour: np.ndarray) -> np.ndarray:
    """(..., 8) -> (...,) bool: the dominant category covers more than 50% of the iterations."""
    counts = np.asarray(behaviour, dtype=np.float64)
    total = counts.sum(axis=-1)
    return counts.max(axis=-1) > 0.5 * np.maximum(total, 1)


def labels(behaviour: np.ndarray, s: np.ndarray, threshold: float = 0.5) -> np.ndarray:
    """Specialization label per controller: a Behaviour index, or NON_SPECIALISED if S >= threshold.

    behaviour (..., 8) counts, s (...) degrees of specialization -> (...) int64.
    """
    s = np.asarray(s, dtype=np.float64)
    dom = dominant_behaviour(behaviour).astype(np.int64)
    return np.where(s < threshold, dom, NON_SPECIALISED)


def label_name(label: int) -> str:
    return LABEL_NAMES[int(label)]
