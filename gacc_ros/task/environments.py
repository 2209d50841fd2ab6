"""The environment registry: GACC environments 1-10 (Table 3) and shaping tasks (4.2).

Environments are data in config/environments.yaml, validated here on load.
"""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

import numpy as np

from gacc_ros.errors import ConfigError
from gacc_ros.params import load_yaml
from gacc_ros.task import schema as schema_mod

CONFIG = Path(__file__).resolve().parents[2] / "config" / "environments.yaml"
FITNESS_KINDS = ("gacc", "avoid", "detect_a", "detect_b", "grip_a", "grip_b", "detect_grip_a", "detect_grip_b",
                 "transport_a", "transport_b", "transport_ab")


@dataclasses.dataclass(frozen=True)
class Environment:
    name: str
    blocks_a: int
    blocks_b: int
    structures: int  # most concurrent structures (Table 3)
    schema_text: str
    robots: int | None  # fixed robot count (shaping tasks); None: the team size decides
    fitness: str
    spawn_box: float | None  # side [m] of the box robots and blocks start in; None: whole arena
    light: int | None = None  # a shaping task's initial light setting (1 A, 2 B); None: initial_light decides

    @property
    def blocks(self) -> int:
        return self.blocks_a + self.blocks_b

    @functools.cached_property
    def schema(self):
        return schema_mod.parse(self.schema_text, f"environment {self.name}")

    @functools.cached_property
    def rule(self) -> np.ndarray:
        """The schema as the assembly kernel reads it, (L, 6) int64 (schema.rule_table)."""
        return schema_mod.rule_table(self.schema)

    @property
    def structure_size(self) -> int:
        return len(self.schema)

    def block_types(self) -> np.ndarray:
        """(Q,) int8: 0 = A for the first blocks_a blocks, then 1 = B."""
        return np.array([0] * self.blocks_a + [1] * self.blocks_b, dtype=np.int64)


def _config_path() -> Path:
    if CONFIG.exists():
        return CONFIG
    from ament_index_python.packages import get_package_share_directory  # installed, not editable

    return Path(get_package_share_directory("gacc_ros")) / "config" / "environments.yaml"


def _entry(name: str, raw: dict, schemas: dict, shaping: bool) -> Environment:
    where = f"environment {name!r}"
    if not isinstance(raw, dict):
        raise ConfigError(f"{where}: expected a mapping")
    known = {"blocks_a", "blocks_b", "structures", "schema", "robots", "fitness", "spawn_box", "light"}
    unknown = set(raw) - known
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {sorted(unknown)}")
    try:
        env = Environment(
            name=name,
            blocks_a=int(raw.get("blocks_a", 0)),
            blocks_b=int(raw.get("blocks_b", 0)),
            structures=int(raw.get("structures", 1)),
            schema_text=schemas[raw.get("schema", "s1")],
            robots=int(raw["robots"]) if "robots" in raw else None,
            fitness=str(raw.get("fitness", "gacc")),
            spawn_box=float(raw["spawn_box"]) if "spawn_box" in raw else None,
            light={"a": 1, "b": 2}[raw["light"]] if "light" in raw else None,
        )
    except KeyError as exc:
        if exc.args[0] == raw.get("light"):
            raise ConfigError(f"{where}: light must be a or b, got {raw['light']!r}") from None
        raise ConfigError(f"{where}: unknown schema {exc.args[0]!r}") from None
    except (TypeError, ValueError):
        raise ConfigError(f"{where}: counts must be whole numbers") from None
    if env.blocks_a < 0 or env.blocks_b < 0 or env.blocks > 1000 or env.structures < 1:
        raise ConfigError(f"{where}: block counts must be in [0, 1000] and structures >= 1")
    if env.fitness not in FITNESS_KINDS:
        raise ConfigError(f"{where}: fitness must be one of {FITNESS_KINDS}")
    if shaping != (env.robots is not None):
        raise ConfigError(f"{where}: shaping tasks, and only they, fix the robot count")
    env.schema  # validate now
    return env


@functools.lru_cache(maxsize=None)
def registry(path: str | None = None) -> dict[str, Environment]:
    data = load_yaml(path or _config_path())
    schemas = data.get("schemas", {})
    out = {}
    for section, shaping in (("environments", False), ("shaping", True)):
        for name, raw in (data.get(section) or {}).items():
            out[str(name)] = _entry(str(name), raw, schemas, shaping)
    return out


def get(name: str | int) -> Environment:
    """The registered environment; an unknown name raises ConfigError listing the known ones."""
    envs = registry()
    try:
        return envs[str(name)]
    except KeyError:
        raise ConfigError(f"unknown environment {str(name)!r}; known: {', '.join(envs)}") from None


def gacc_names() -> list[str]:
    return [n for n, e in registry().items() if e.robots is None]


def shaping_names() -> list[str]:
    return [n for n, e in registry().items() if e.robots is not None]


def team_size(name: str | int, requested: int, source: str = "team size") -> int:
    """The team size a run of environment `name` has: `requested`, which a shaping task (it
    fixes its own count) must equal; a mismatch is refused, never overridden."""
    robots = get(name).robots
    if robots is not None and robots != int(requested):
        raise ConfigError(f"{source}: environment '{name}' is a shaping task for {robots} robot(s), not {requested}")
    return int(requested)
