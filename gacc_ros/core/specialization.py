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
