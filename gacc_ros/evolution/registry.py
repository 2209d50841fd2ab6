"""All neuro-evolution methods by name (sections 2.4, 4.4, 6.3): cone, mesp, ccga, cone-1..3."""

from __future__ import annotations

import numpy as np

from gacc_ros.errors import ConfigError
from gacc_ros.evolution.ccga import Ccga
from gacc_ros.evolution.cone import Cone, Cone1, Cone2, Cone3, Mesp

METHODS = {cls.name: cls for cls in (Cone, Mesp, Ccga, Cone1, Cone2, Cone3)}


def names() -> list[str]:
    return list(METHODS)


def _get(name: str):
    try:
        return METHODS[name]
    except KeyError:
        raise ConfigError(f"unknown method '{name}' (one of {', '.join(METHODS)})") from None


def create(name: str, team_size: int, params: dict, seed: int, init_controller: np.ndarray | None = None):
    """A new algorithm; init_controller (4, 24) seeds every population (4.4), None = uniform random."""
    if team_size < 1:
        raise ConfigError(f"team size must be at least 1, got {team_size}")
    return _get(name)(team_size, params, seed, init_controller)


def from_state(name: str, state: dict, params: dict):
    """The algorithm exactly as it was when `state()` was taken."""
    stored = str(state["name"])
    if stored != name:
        raise ConfigError(f"checkpoint holds method '{stored}', not '{name}'")
    return _get(name).from_state(state, params)
