"""Action selection and behaviour categories (sections 3.3.5 and 3.4)."""

from __future__ import annotations

import enum


class Action(enum.IntEnum):
    """The motor output with the highest value is executed (3.3.5)."""

    MOVE_X = 0  # MO-0 (with MO-1, a move)
    MOVE_Y = 1  # MO-1
    GRIPPER = 2  # MO-2
    LIGHT = 3  # MO-3


class Behaviour(enum.IntEnum):
    """What an executed action amounted to; the specialization labels (3.4) are read from these."""

    MOVE = 0  # moving without a block: "mover"
    CARRY_A = 1  # moving with a type A block: "type A constructor"
    CARRY_B = 2  # moving with a type B block: "type B constructor"
    GRIP_A = 3  # gripper at half width: "type A gripper"
    GRIP_B = 4  # gripper at full width: "type B gripper"
    DETECT_A = 5  # light sensors set for A: "type A detector"
    DETECT_B = 6  # light sensors set for B: "type B detector"
    IDLE = 7  # an action that changed nothing (docs/interpretations.md)


N_BEHAVIOURS = len(Behaviour)
