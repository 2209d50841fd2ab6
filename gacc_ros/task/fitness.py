"""Fitness functions: the GACC task performance (3) and the shaping tasks' (4.2; I-11).

Each maps per-epoch statistics (T, E, NSTAT) to one value per lifetime (T,), the mean over
epochs. GACC: blocks placed in correct sequence. The paper gives no shaping fitness; ours:
  avoid          distance moved (as a fraction of the most possible) x (1 - time near obstacles)
  detect_x       per robot-iteration: 0.2 while the sensors are set for type x, plus 0.8 x the
                 best light reading then (so that choosing the setting is rewarded before the
                 block is in range)
  grip_x         1 if a type x block was gripped, plus up to 0.5 for the closest approach
  detect_grip_x  half of detect_x plus grip_x
  transport_x    detect_grip_x, plus up to 1 for bringing a gripped block towards the zone
                 centre (1 - its closest distance there / the arena's half diagonal) and 2 for
                 each block placed: 4.2's "gripping, transportation" behaviours in tasks 6 and 7, so
                 the shaped controller forages (I-11); transport_ab: the same for either type,
                 whichever the robot is set for (task 8, I-11b)
"""

from __future__ import annotations

import numpy as np

from gacc_ros.core import layout


def lifetime_fitness(kind: str, stats: np.ndarray, n: int, iterations: int, cfg: np.ndarray) -> np.ndarray:
    steps = float(n * iterations)
    if kind == "gacc":
        per_epoch = stats[..., layout.ST_PLACED]
    elif kind == "avoid":
        reach = steps * 0.5 * cfg[layout.C_DMAX]
        per_epoch = np.minimum(stats[..., layout.ST_MOVED] / reach, 1.0) * (1.0 - stats[..., layout.ST_NEAR] / steps)
    elif kind.startswith("transport_"):
        types = kind.split("_")[-1]  # a, b, or ab (I-11b: either type, whichever the robot is set for)
        per_epoch = 0.5 * _detect(types, stats, steps) + _grip(types, stats, cfg) + _transport(stats, cfg)
    elif kind.startswith("detect_grip_"):
        per_epoch = 0.5 * _detect(kind[-1], stats, steps) + _grip(kind[-1], stats, cfg)
    elif kind.startswith("detect_"):
        per_epoch = _detect(kind[-1], stats, steps)
    elif kind.startswith("grip_"):
        per_epoch = _grip(kind[-1], stats, cfg)
    else:
        raise ValueError(f"unknown fitness {kind!r}")
    return per_epoch.mean(axis=-1)


def _detect(types: str, stats, steps):
    """0.2 per robot-iteration set for one of `types` plus 0.8 x the best light reading then."""
    total = 0.0
    for t, (setting, light) in {"a": (layout.ST_SET_A, layout.ST_LIGHT_A), "b": (layout.ST_SET_B, layout.ST_LIGHT_B)}.items():
        if t in types:
            total = total + 0.2 * stats[..., setting] + 0.8 * stats[..., light]
    return total / steps


def _grip(types: str, stats, cfg):
    """1 if a block of one of `types` was gripped, plus up to 0.5 for the closest approach."""
    grips = sum(stats[..., layout.ST_GRIPS_A if t == "a" else layout.ST_GRIPS_B] for t in types)
    closest = np.minimum(stats[..., layout.ST_MIN_DIST], cfg[layout.C_RANGE]) / cfg[layout.C_RANGE]
    return (grips > 0).astype(float) + 0.5 * (1.0 - closest)


def _transport(stats, cfg):
    half_diagonal = 0.5 * np.sqrt(2.0) * cfg[layout.C_L]
    home = 1.0 - np.minimum(stats[..., layout.ST_HOME_DIST], half_diagonal) / half_diagonal
    return home + 2.0 * stats[..., layout.ST_PLACED]


def robot_fitness(kind: str, robot_placed: np.ndarray, team_fitness: np.ndarray, epochs: int) -> np.ndarray:
    """Each robot's own share (E-16), (T, n): in GACC the blocks it placed per epoch
    (robot_placed (T, n) summed over the lifetime); other tasks have no per-robot measure,
    so every robot gets the team's fitness (T,)."""
    if kind == "gacc":
        return np.asarray(robot_placed, dtype=np.float64) / epochs
    return np.repeat(np.asarray(team_fitness, dtype=np.float64)[:, None], robot_placed.shape[1], axis=1)



def robot_assists(kind: str, assists: np.ndarray, epochs: int) -> np.ndarray:
    """Per epoch, the blocks each robot dropped in the zone that another robot then placed
    (T, n) (E-17, provenance credit): GACC only; other tasks have no blocks to hand on, 0."""
    if kind == "gacc":
        return np.asarray(assists, dtype=np.float64) / epochs
    return np.zeros(np.shape(assists))
