"""Real sensor readings -> the network's 16 inputs in [0, 1] (sections 3.3, 3.3.1, 3.3.2).

Input order is the genotype's (docs/architecture.md): 0-7 IR proximity, 8-15 light, input q
of each group being sensor quadrant q, bearings [q*45, (q+1)*45) deg counter-clockwise from
the heading (sensor_world_frame = 0, the simulation's default) or from the world +x axis (1).
A robot's sensors sit at fixed bearings in its own frame, so which quadrant a topic feeds
depends on the odometry heading: gacc_ros.deploy.frames.sensor_quadrants gives the mapping
each iteration, `assemble` applies it. A quadrant no topic feeds reads 0, and two topics on
one quadrant give the larger reading (the closer obstacle or block, as in the simulation).

Light-setting semantics on a real robot. In the simulation a light setting (MO-3) makes the
sensors see only one block type: setting A the dim type A lights, setting B the bright type B
lights, off nothing (Table 4). A real light sensor sees every lamp, so the setting becomes a
brightness window on the scaled reading n = (lux - ambient) / (full - ambient), clipped to
[0, 1], which is the simulation's intensity x proximity. Setting A keeps n <= light_a_max
(a type A lamp is never brighter than that), setting B keeps n >= light_b_min, anything outside
the window reads 0, and off reads 0. A far type B lamp can look like a near type A lamp; choose
lamps whose illuminance bands do not overlap inside the sensing range (docs/deploy.md).
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

LIGHT_OFF, LIGHT_A, LIGHT_B = 0, 1, 2


def ir_proximity(range_m: float, min_range: float, max_range: float) -> float:
    """Range [m] -> proximity: 1 at or below min_range, 0 at or beyond max_range, linear between.

    Our reading of 'inversely proportional to the distance, normalised by the maximum' (3.3,
    3.3.2). REP 117: +inf means nothing in range (0), -inf too close to measure (1); NaN is an
    invalid reading and counts as nothing seen.
    """
    if math.isnan(range_m):
        return 0.0
    if range_m <= min_range:
        return 1.0
    if range_m >= max_range:
        return 0.0
    return (max_range - range_m) / (max_range - min_range)


def light_scaled(lux: float, ambient: float, full: float) -> float:
    """Illuminance [lux] -> [0, 1]: ambient reads 0, a full-intensity lamp at contact reads 1."""
    if not math.isfinite(lux):
        return 0.0
    return min(1.0, max(0.0, (lux - ambient) / (full - ambient)))


def light_input(scaled: float, setting: int, a_max: float, b_min: float) -> float:
    """Apply the light setting (0 off, 1 A, 2 B) to a scaled reading; see the module docstring."""
    if setting == LIGHT_A:
        return scaled if scaled <= a_max else 0.0
    if setting == LIGHT_B:
        return scaled if scaled >= b_min else 0.0
    return 0.0


def assemble(ir_prox: Sequence[float], light_vals: Sequence[float],
             ir_quadrants: Sequence[int], light_quadrants: Sequence[int]) -> np.ndarray:
    """Per-topic values (already in [0, 1]) -> inputs (16,): max per quadrant, IR first."""
    inputs = np.zeros(16)
    for value, q in zip(ir_prox, ir_quadrants):
        inputs[q] = max(inputs[q], value)
    for value, q in zip(light_vals, light_quadrants):
        inputs[8 + q] = max(inputs[8 + q], value)
    return inputs
