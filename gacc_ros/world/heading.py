"""The heading of version 2 of the kernel (world/versions.py): a unit vector, turned by each move.

Version 1 keeps the heading as an angle: every iteration the sensing takes its cos and sin
(the quadrants turn with the robot, I-5) and the move sets it to atan2(dy, dx) (I-8). Version 2
keeps (cos, sin) themselves in rf HEADING_COS, HEADING_SIN: a move of (dx, dy) sets them to
(dx, dy) / |(dx, dy)|, the same direction with no transcendental, and the angle rf HEADING is
atan2 of that vector, written only where something reads it (`angle`, `angles`). The vector
is of heading rf HEADING_TRIG; a heading set from outside (a new epoch, a test) is not, and
is turned into its vector once.
"""

from __future__ import annotations

import math

import numba

from gacc_ros.core.layout import HEADING, HEADING_COS, HEADING_SIN, HEADING_TRIG


@numba.njit(cache=True, inline="always")
def vector(rf, i):
    """Robot i's heading as (cos, sin): the kept vector, or that of rf HEADING where the vector
    is not of it (a zero vector is never one)."""
    h = rf[i, HEADING]
    if rf[i, HEADING_TRIG] == h and (rf[i, HEADING_COS] != 0.0 or rf[i, HEADING_SIN] != 0.0):
        return rf[i, HEADING_COS], rf[i, HEADING_SIN]
    c, s = math.cos(h), math.sin(h)
    rf[i, HEADING_TRIG], rf[i, HEADING_COS], rf[i, HEADING_SIN] = h, c, s
    return c, s


@numba.njit(cache=True, inline="always")
def towards(ux, uy):
    """The unit vector of (ux, uy); (1, 0) for the zero vector, as atan2(0, 0) = 0."""
    r = math.sqrt(ux * ux + uy * uy)
    if r > 0.0:
        return ux / r, uy / r
    return 1.0, 0.0


@numba.njit(cache=True, inline="always")
def angle(rf, i):
    """rf HEADING from robot i's kept vector, which stays the vector of it."""
    c, s = vector(rf, i)
    h = math.atan2(s, c)
    rf[i, HEADING] = h
    rf[i, HEADING_TRIG] = h


@numba.njit(cache=True, inline="always")
def turn(rf, i, dx, dy, dist, write_angle):
    """After robot i's move by (dx, dy) of length dist: the heading is the move's direction.
    Without write_angle rf HEADING keeps its old value (and the vector stays of it) until
    `angles` writes it."""
    if dist > 0.0:
        rf[i, HEADING_COS], rf[i, HEADING_SIN] = dx / dist, dy / dist
    else:
        rf[i, HEADING_COS], rf[i, HEADING_SIN] = 1.0, 0.0
    if write_angle:
        angle(rf, i)


@numba.njit(cache=True)
def angles(rf):
    """rf HEADING of every robot from its kept vector (before anything reads the angles)."""
    for i in range(rf.shape[0]):
        angle(rf, i)
