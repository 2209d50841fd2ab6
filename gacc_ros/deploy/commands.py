"""Network outputs -> robot commands (sections 3.3.3-3.3.5, Table 4).

Action selection (3.3.5): the largest of MO-0..MO-3 is executed. A move (MO-0 or MO-1 largest)
is the world-frame vector dx = d_max (MO-0 - 0.5), dy = d_max (MO-1 - 0.5) (3.3.3). A
differential-drive robot cannot move sideways, so the vector becomes a Twist (v, omega) with
the heading from odometry by a proportional law that turns first and drives when aligned:

    e     = wrap(atan2(dy, dx) - heading)
    omega = heading_gain * e
    v     = cruise_speed * |(dx, dy)| / (d_max / sqrt 2) * cos(e)   if |e| < align_tolerance, else 0

so a short move is a slow drive, a long one cruise_speed. Each control iteration recomputes the
Twist from the current heading, so repeated moves converge on the direction; a non-move action
stops the wheels, as the simulated robot moves only in an iteration it activates its wheels
(3.3.3). The safety clamp is applied last, whatever the law produced.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from gacc_ros.deploy.sensors import LIGHT_A, LIGHT_B
from gacc_ros.core.actions import Action

GRIPPER_HALF, GRIPPER_FULL = 0.5, 1.0  # Table 4: half width grips A, full width grips B


@dataclasses.dataclass(frozen=True)
class Decision:
    action: Action
    dx: float = 0.0  # world-frame move [m of the simulated arena], MOVE actions only
    dy: float = 0.0
    gripper: float | None = None  # GRIPPER action: width setting
    light: int | None = None  # LIGHT action: new light setting


def decide(outputs: np.ndarray, d_max: float, gripper_threshold: float, light_threshold: float,
           idle_epsilon: float) -> Decision:
    """The executed action and its argument, from the 4 motor outputs (3.3.5); a move shorter
    than idle_epsilon is no move, as in the simulation (I-8)."""
    action = Action(int(np.argmax(outputs)))
    if action in (Action.MOVE_X, Action.MOVE_Y):
        dx, dy = d_max * (outputs[0] - 0.5), d_max * (outputs[1] - 0.5)
        if math.hypot(dx, dy) < idle_epsilon:
            return Decision(action)
        return Decision(action, dx=dx, dy=dy)
    if action == Action.GRIPPER:
        return Decision(action, gripper=GRIPPER_HALF if outputs[2] < gripper_threshold else GRIPPER_FULL)
    return Decision(action, light=LIGHT_A if outputs[3] < light_threshold else LIGHT_B)


def wrap(angle: float) -> float:
    """Angle in (-pi, pi]."""
    return math.atan2(math.sin(angle), math.cos(angle))


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Heading about +z (REP 103) of an orientation quaternion."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def move_twist(dx: float, dy: float, heading: float, d_max: float, cruise_speed: float,
               heading_gain: float, align_tolerance: float) -> tuple[float, float]:
    """World-frame move -> unclamped (v, omega); see the module docstring."""
    length = math.hypot(dx, dy)
    if length == 0.0:
        return 0.0, 0.0
    error = wrap(math.atan2(dy, dx) - heading)
    omega = heading_gain * error
    fraction = min(1.0, length / (d_max / math.sqrt(2.0)))
    v = cruise_speed * fraction * math.cos(error) if abs(error) < align_tolerance else 0.0
    return v, omega


def clamp(v: float, omega: float, max_linear: float, max_angular: float) -> tuple[float, float]:
    """Safety limit on |v| and |omega| (applied to every Twist sent)."""
    return max(-max_linear, min(max_linear, v)), max(-max_angular, min(max_angular, omega))
