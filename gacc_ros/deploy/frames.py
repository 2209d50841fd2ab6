"""The two frame rules of the simulation, for a robot that knows its pose from odometry.

1. Sensor quadrants (gacc_ros.world.sensors, interpretation I-5). With sensor_world_frame = 0
   (the simulation's default) the quadrants turn with the robot: floor((b mod 2 pi) / 45 deg)
   for a sensor at bearing b, whatever the heading. With sensor_world_frame = 1 network input q
   of each sensor group covers the WORLD bearings [q*45, (q+1)*45) deg counter-clockwise from
   +x (odom). A
   physical sensor sits at a fixed bearing b in the robot frame (REP 103: radians, CCW from the
   robot's +x, its heading); with odometry heading theta it looks along world bearing b + theta,
   so its reading feeds quadrant floor(((b + theta) mod 2 pi) / 45 deg), recomputed every
   iteration. Several readings on one quadrant: the largest counts
   (gacc_ros.deploy.sensors.assemble), as the simulation keeps the closest object.
2. Carry homing (gacc_ros.world.actuators, I-13; "a priori knowledge of the location of the
   construction zone", section 3). With carry_homing = 1, while the robot carries a block the
   move (dx, dy) read from the outputs is expressed in a frame whose +x axis points from the
   robot at the zone centre: it is rotated by phi = atan2(zone_y - y, zone_x - x) before it
   becomes a Twist. Not carrying, or carry_homing = 0: with move_world_frame = 0 (the simulation's
   default, I-8) the move is in the robot's own frame, +x its heading: it is rotated by the
   odometry heading; with move_world_frame = 1 it is already in world (odom) axes.

Pure functions of plain floats; the tests compare them with the simulation's own kernels.
"""

from __future__ import annotations

import math
from typing import Sequence

TWO_PI = 2.0 * math.pi
QUADRANT = math.pi / 4.0


def sensor_quadrant(bearing: float, heading: float, world_frame: bool = True) -> int:
    """Network quadrant (0..7) fed by a sensor at `bearing` [rad, robot frame] at `heading` [rad]."""
    a = bearing + heading if world_frame else bearing
    a = a - TWO_PI * math.floor(a / TWO_PI)  # [0, 2 pi]; 2 pi itself when a is a tiny negative
    return min(int(a / QUADRANT), 7)


def sensor_quadrants(bearings: Sequence[float], heading: float, world_frame: bool = True) -> list[int]:
    """sensor_quadrant for each bearing: the per-iteration topic -> input mapping."""
    return [sensor_quadrant(b, heading, world_frame) for b in bearings]


def zone_bearing(x: float, y: float, zone_x: float, zone_y: float) -> float:
    """phi: world bearing [rad] of the zone centre seen from (x, y); 0 at the centre itself."""
    return math.atan2(zone_y - y, zone_x - x)


def homing_move(dx: float, dy: float, x: float, y: float, zone_x: float, zone_y: float) -> tuple[float, float]:
    """A carrying robot's move (dx, dy), the frame's +x pointed at the zone, in world (odom) axes."""
    phi = zone_bearing(x, y, zone_x, zone_y)
    c, s = math.cos(phi), math.sin(phi)
    return c * dx - s * dy, s * dx + c * dy


def world_move(dx: float, dy: float, x: float, y: float, heading: float, carrying: bool, carry_homing: bool,
               move_world_frame: bool, zone_x: float, zone_y: float) -> tuple[float, float]:
    """The move to drive, in odometry axes: homed while carrying (if carry_homing), else turned
    by the heading in the robot's frame (move_world_frame False), else as given (gacc_ros.world.actuators.act)."""
    if carrying and carry_homing:
        return homing_move(dx, dy, x, y, zone_x, zone_y)
    if not move_world_frame:
        c, s = math.cos(heading), math.sin(heading)
        return c * dx - s * dy, s * dx + c * dy
    return dx, dy
