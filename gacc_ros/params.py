"""Simulation and neuro-evolution parameters (paper Table 1), with ranges and descriptions.

Every parameter has the paper's value (or our documented reading of it, see
docs/interpretations.md) as its default. Values come from YAML files and CLI flags; unknown
keys and out-of-range values raise ConfigError naming the key. All lengths are metres, times
seconds, angles radians (REP 103).
"""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path
from typing import Any, Mapping

from gacc_ros.errors import ConfigError
from gacc_ros.validation.yamlfile import load_mapping

# Documented maxima (docs/limits.md): they bound the memory and time one command can take.
MAX_TEAM = 1000  # robots in a team (the graph nodes' cap too)
MAX_LIFETIMES = 10000  # test or simulate lifetimes in one command
MAX_RUNS = 1000  # runs per (method, env, team) of an experiment grid
MAX_SEED = 2**62 - 1  # run seeds, like the evaluation seeds the algorithms draw
MAX_GENOTYPES = 500_000  # robots x genotypes per population (Table 1: 10000); 380 MB of genes


def max_workers() -> int:
    """Evaluation processes: at most 4 per CPU core and 64 in all."""
    return min(64, 4 * (os.cpu_count() or 1))


@dataclasses.dataclass(frozen=True)
class Spec:
    default: Any
    kind: type
    low: float | None
    high: float | None
    doc: str


# name -> Spec. Grouped by the part of the system that reads it.
SPECS: dict[str, Spec] = {
    # --- world (section 3.1, Table 1) ---
    "arena_size": Spec(10.0, float, 0.5, 100.0, "arena width and height [m] (Table 1: 10 m)"),
    "zone_size": Spec(1.0, float, 0.05, 10.0, "construction-zone side, centred [m] (3.1: 100 cm)"),
    "robot_radius": Spec(0.0275, float, 0.001, 0.5, "Khepera radius [m] (3.1: 5.5 cm diameter)"),
    "block_size": Spec(0.01, float, 0.001, 0.5, "block side [m] (3.1: 1 cm)"),
    "sensor_range_frac": Spec(0.05, float, 0.01, 0.5, "IR/light range as a fraction of arena width (Table 1)"),
    "move_range_frac": Spec(0.01, float, 0.001, 0.51, "d_max as a fraction of arena width (Table 1)"),
    "distance_bound": Spec(0.01, float, 0.0, 0.5, "delta of equation 2: distances below it read as it [m]"),
    "grip_reach": Spec(0.05, float, 0.0, 0.5, "robot-centre to block-centre distance within which a block can be gripped [m]"),
    "iteration_dt": Spec(0.1, float, 1e-4, 10.0, "simulated seconds per iteration (sets /clock and velocities)"),
    "light_intensity_a": Spec(0.5, float, 0.0, 1.0, "light intensity on type A blocks (low, 3.1)"),
    "light_intensity_b": Spec(1.0, float, 0.0, 1.0, "light intensity on type B blocks (high, 3.1)"),
    "light_threshold": Spec(0.55, float, 0.0, 1.0, "MO-3 value below which the light setting is A (0.1), else B (1.0) (Table 4)"),
    "gripper_threshold": Spec(0.75, float, 0.0, 1.0, "MO-2 value below which the gripper is at half width (A), else full (B) (Table 4)"),
    "gripper_persistent": Spec(1, int, 0, 1, "1: the gripper keeps its last width and grips a block of that type that comes within reach (I-9); 0: only a gripper action grips"),
    "idle_epsilon": Spec(0.005, float, 0.0, 0.1, "a move shorter than this [m] changes nothing and counts as idle (I-8: a twentieth of d_max, so that a network can stand still)"),
    "carry_light": Spec(1, int, 0, 2, "what the light sensors make of the block a robot holds, if the setting selects its type (I-7b): 1 a block at contact in the front quadrant, where the gripper holds it; 2 in all eight quadrants; 0 nothing"),
    "placed_light": Spec(1, int, 0, 1, "1: placed blocks keep their lights, so robots at the zone see the structures' blocks of their light setting's type (I-7b); 0: only free blocks are seen"),
    "sensor_world_frame": Spec(0, int, 0, 1, "1: sensor quadrants are fixed to the world axes; 0: they turn with the robot, quadrant 0 ahead (I-5)"),
    "move_world_frame": Spec(0, int, 0, 1, "frame of the dx, dy moves (I-8): 0 the robot's own (+x its heading, so a move with dy != 0 turns it), 1 the world's axes"),
    "carry_homing": Spec(1, int, 0, 1, "1: while carrying, the move frame's +x points at the zone (a priori zone knowledge, I-13)"),
    "initial_light": Spec(3, int, 0, 3, "light setting at the start of an epoch: 0 off, 1 A, 2 B, 3 A or B at random, like the IR sensors' random start (I-7a: robots start out searching with their light sensors, 3.4)"),
    "initial_gripper": Spec(1, int, 0, 3, "gripper width at the start of an epoch: 0 closed, 1 half (A), 2 full (B), 3 A or B at random (I-9, like initial_light)"),
    "type_choice": Spec(1, int, 0, 1, "1: a light action (MO-3) chooses the block type, setting the light sensors and the gripper width together, and a gripper action (MO-2) grips or drops (I-9a); 0: separate light and gripper thresholds, and the other width drops"),
    "drop_reading": Spec(0, int, 0, 1, "what a gripper action that releases a block leaves (I-9b): 0 a closed gripper until the next type choice (the robot is out for the rest of the epoch unless it chooses a type again); 1 the gripper open at the type's width, the released block barred to that robot for regrip_delay iterations"),
    "regrip_delay": Spec(50, int, 0, 100000, "with drop_reading 1: iterations after a drop during which the robot cannot grip the block it released (I-9b: one activity period, 5 s)"),
    "assembly_rule": Spec(1, int, 0, 2, "1: each structure is built in its schema's order, one wanted type at a time (I-3b); 2: the same, grown at either end; 0: local schema pairs on any face (I-3)"),
    "specialization_period": Spec(50, int, 1, 100000, "iterations per activity period of equation 1: S counts switches between the dominant categories of consecutive periods (I-17)"),
    "switch_categories": Spec(1, int, 0, 1, "what S switches between (I-17): 1 behaviour categories (move, carry, grip, detect, idle); 0 actions (move, gripper, light)"),
    "epochs": Spec(10, int, 1, 1000, "epochs per lifetime (Table 1)"),
    "iterations": Spec(1000, int, 1, 100000, "iterations per epoch (Table 1)"),
    "contact_iterations": Spec(2, int, 0, 16, "relaxation passes of the batch world's contact resolution"),
    "kernel": Spec(1, int, 1, 3, "the world kernel's version (world/versions.py): 1 the reference arithmetic; 2 the heading a unit vector, no cos, sin or atan2 in a robot-step, the logistic's exponential in SIMD lanes; 3 version 2 with every robot whose rim is in IR range seen (1 and 2 miss some two grid cells away); a run never resumes across versions"),
    # --- neuro-evolution (sections 2, 4.4, Table 1) ---
    "generations": Spec(100, int, 1, 100000, "generations per run (Table 1)"),
    "genotypes_per_population": Spec(0, int, 0, 100000, "genotypes per population; 0 = Table 1 (10000 / team size)"),
    "hidden": Spec(4, int, 1, 16, "hidden neurons per controller (Table 1)"),
    "elite_fraction": Spec(0.2, float, 0.01, 1.0, "population elite portion (Table 1: 20%)"),
    "mutation_prob": Spec(0.05, float, 0.0, 1.0, "per-gene burst-mutation probability (Table 1)"),
    "cauchy_scale": Spec(0.3, float, 1e-6, 10.0, "scale of the Cauchy burst-mutation distribution"),
    "budget": Spec(0, int, 0, 1, "evaluation budget per generation (E-12a): 0 'genotypes', 4.4's count, every genotype once plus the elite round, Table 1's population for every method; 1 'lifetimes', every method the same team lifetimes (CCGA's population shrinks to P / hidden)"),
    "credit": Spec(1, int, 0, 2, "what a genotype receives (E-16, E-17): 1 'individual', its robot's own blocks placed per epoch; 0 'team', its team's fitness; 2 'provenance', its robot's blocks placed plus provenance_weight for each block it dropped in the zone that another robot then placed"),
    "provenance_weight": Spec(0.5, float, 0.0, 1.0, "with credit 'provenance': what a block placed by another robot pays the robot that dropped it in the zone (E-17)"),
    "gene_range": Spec(1.0, float, 0.01, 100.0, "genes are clipped to [-gene_range, gene_range] (Table 1)"),
    "stagnation_v": Spec(5, int, 1, 1000, "V: generations without progress before GST adapts (2.3.1)"),
    "stagnation_w": Spec(10, int, 1, 1000, "W: generations without progress before SST adapts (2.3.2)"),
    "stagnation_signal": Spec(1, int, 0, 1, "what 'not progressed in V/W generations' watches (E-10a): 1 each population's fittest controller (2.4 step 7: 'one of the fittest controllers'); 0 the fittest team's fitness"),
    "threshold_scale": Spec(1, int, 0, 1, "what GST and SST measure (E-10b): 1 quantiles of each generation's GDM distances and S differences, in [0.1, 0.9]; 0 absolute distances (GST in [0, 2 gene_range], SST in [0, 1])"),
    "delta_gst": Spec(0.05, float, 0.0, 1.0, "fixed GST step (2.3)"),
    "delta_sst": Spec(0.05, float, 0.0, 1.0, "fixed SST step (2.3)"),
    "specialization_threshold": Spec(0.5, float, 0.0, 1.0, "S below this is specialised (2.2, 3.4)"),
    "shaping_generations": Spec(20, int, 1, 100000, "CONE generations per shaping task (4.2 gives none; our choice)"),
    "shaping_epochs": Spec(4, int, 0, 1000, "epochs per lifetime in the shaping tasks (4.2 gives none); 0 = epochs. A lone robot's fitness over 2 epochs is too noisy to select on, and its lifetimes are cheap"),
    "shaping_tasks": Spec(7, int, 7, 8, "shaping tasks run in order (4.2): 7 the paper's seven; 8 adds task 8, the whole task of environment 4 for one robot with both types and a random light setting (I-11b)"),
    "shaping_restarts": Spec(16, int, 1, 1000, "times the shaping chain is run, each from its own seed; the shaped controller is the chain's result that places most blocks cloned over a validation team (I-11a: 20 robots in environment 4, 5 lifetimes of 2 x 1000 iterations on seeds no test uses). 1: one chain, as before"),
    "shaping_population": Spec(200, int, 2, 100000, "genotypes per population in a shaping task unless genotypes_per_population is set (4.2 gives none; Table 1's size for 50 robots)"),
}


# Parameters added after files were first written, with the value that reproduces what such a
# file's run did: a bag or checkpoint without them is read with these, not today's defaults.
RECORDED_BEFORE = {"type_choice": 0, "assembly_rule": 0, "specialization_period": 1, "switch_categories": 0,
                   "stagnation_signal": 0, "carry_light": 0, "placed_light": 0, "threshold_scale": 0,
                   "drop_reading": 0, "shaping_restarts": 1, "kernel": 1}


def recorded(values: Mapping[str, Any], source: str = "recorded parameters") -> dict[str, Any]:
    """The full parameter dict of a recorded run (bag, checkpoint): RECORDED_BEFORE fills the
    parameters its writer did not know yet."""
    return merge(defaults(), {**RECORDED_BEFORE, **values}, source)


def defaults() -> dict[str, Any]:
    """Every parameter at its default, of its spec's kind (like every value merge hands out)."""
    return {k: coerce(k, s.default, f"default of '{k}'") for k, s in SPECS.items()}


# Integer parameters that also take a name (YAML and flags): `budget: lifetimes`, `--budget lifetimes`.
NAMES = {"budget": {"genotypes": 0, "lifetimes": 1},
         "credit": {"team": 0, "individual": 1, "provenance": 2}}


def named(key: str, value: Any) -> Any:
    """A parameter's value with its name (NAMES) replaced by the number; anything else unchanged."""
    return NAMES.get(key, {}).get(value, value) if isinstance(value, str) else value


KIND_NAMES = {bool: "true or false", int: "a whole number", float: "a number", str: "text"}


def coerce(key: str, value: Any, where: str | None = None, spec: Spec | None = None) -> Any:
    """`value` as parameter `key`'s kind (SPECS[key], or `spec` for a node's own table): a whole
    number for an int (1.0 is refused), any number for a float, a bool, text, or a list of the
    default's element kind; finite and within [low, high]. ConfigError naming `where`
    (default "parameters: 'key'") otherwise. The one check of every parameter table."""
    spec = spec or SPECS[key]
    where = where or f"parameters: '{key}'"
    value = named(key, value)
    kind = spec.kind
    if kind in (int, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            names = f" or one of {', '.join(NAMES[key])}" if key in NAMES else ""
            raise ConfigError(f"{where} must be a number{names}, got {value!r}")
        if kind is int and not isinstance(value, int):
            raise ConfigError(f"{where} must be a whole number, got {value!r}")
        try:
            value = kind(value)
        except OverflowError:  # an int too large for a float
            raise ConfigError(f"{where} must be finite, got a number too large for a float ({spec.doc})") from None
        if not math.isfinite(value):
            raise ConfigError(f"{where} must be finite, got {value!r} ({spec.doc})")
    elif kind in (bool, str):
        if not isinstance(value, kind):
            raise ConfigError(f"{where} must be {KIND_NAMES[kind]}, got {value!r} ({spec.doc})")
    else:
        value = list(value) if isinstance(value, (list, tuple)) or hasattr(value, "tolist") else value
        element = type(spec.default[0]) if spec.default else float
        if not isinstance(value, list) or not all(_fits(v, element) for v in value):
            raise ConfigError(f"{where} must be a list of {KIND_NAMES[element]}s, got {value!r} ({spec.doc})")
        value = [float(v) for v in value] if element is float else value
    if spec.low is not None and not spec.low <= value <= spec.high:
        raise ConfigError(f"{where} = {value!r} is outside [{spec.low}, {spec.high}] ({spec.doc})")
    return value


def _fits(v: Any, kind: type) -> bool:
    if isinstance(v, bool):
        return kind is bool
    return isinstance(v, kind) or (kind is float and isinstance(v, int))


# old name -> (new name, value map): files written before a rename still load
ALIASES = {"move_frame": ("move_world_frame", lambda v: 1 - v),  # 1 meant the robot's frame
           "individual_credit": ("credit", lambda v: v)}  # its 0 / 1 are credit's team / individual


def merge(base: Mapping[str, Any], overrides: Mapping[str, Any], source: str = "parameters") -> dict[str, Any]:
    """Return base updated with validated overrides; unknown keys are refused. Every value of a
    SPECS key comes out of its spec's kind (coerce), the base's too, so that consumers read
    params["iterations"] as an int and params["arena_size"] as a float without casting."""
    out = {k: coerce(k, v, f"{source}: '{k}'") if k in SPECS else v for k, v in base.items()}
    for key, value in overrides.items():
        if key in ALIASES:
            key, value = ALIASES[key][0], ALIASES[key][1](coerce(ALIASES[key][0], value, f"{source}: '{key}'"))
        if key not in SPECS:
            raise ConfigError(f"{source}: unknown parameter '{key}'")
        out[key] = coerce(key, value, f"{source}: '{key}'")
    return out


def load_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping (gacc_ros.validation.yamlfile), every failure one ConfigError line."""
    return load_mapping(path)


def load_section(path: str | Path) -> dict[str, Any]:
    """A parameter file's parameters: its `gacc:` section if present, else the whole mapping."""
    data = load_yaml(path)
    if "gacc" in data:
        data = data["gacc"]
        if not isinstance(data, dict):
            raise ConfigError(f"{path}: section 'gacc' must be a mapping of parameters, got {data!r}")
    return data


def load(path: str | Path | None = None, **overrides: Any) -> dict[str, Any]:
    """Defaults, then a YAML file (its `gacc:` section if present), then keyword overrides."""
    params = defaults()
    if path is not None:
        params = merge(params, load_section(path), str(path))
    return merge(params, {k: v for k, v in overrides.items() if v is not None}, "command line")


def check_size(params: Mapping[str, Any], team_size: int, source: str) -> None:
    """Refuse a team or a population that would not fit in memory (docs/limits.md)."""
    if not 1 <= team_size <= MAX_TEAM:
        raise ConfigError(f"{source}: team size {team_size} is outside [1, {MAX_TEAM}]")
    total = team_size * population_size(params, team_size)
    if total > MAX_GENOTYPES:
        raise ConfigError(f"{source}: {team_size} robots x {total // team_size} genotypes = {total} genotypes, "
                          f"more than the limit of {MAX_GENOTYPES}")


def population_size(params: Mapping[str, Any], team_size: int) -> int:
    """Genotypes per population: the explicit value, else Table 1's 10000 / team size."""
    explicit = params["genotypes_per_population"]
    return explicit if explicit > 0 else max(2, 10000 // team_size)
