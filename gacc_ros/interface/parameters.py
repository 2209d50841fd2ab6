"""Node parameters: every node's table of params.Spec, declared as ROS parameters with their
descriptions and ranges, and the check of a ROS 2 params file.

A value from a params file or `-p` is checked before it is declared, so a wrong one is one
plain ConfigError line naming the parameter (the node's main prints it and exits 2).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

from gacc_ros import params as P
from gacc_ros.errors import ConfigError
from gacc_ros.params import Spec
from gacc_ros.validation.yamlfile import load_mapping

# Table 1 parameters the world and the manager both read: one place, so the params file's
# shared section (`/**:`) gives both the same values. The manager declares them all; the world
# only those of the world and the lifetime (each node declares what it uses), not the
# evolution's nor the batch world's contact passes.
TABLE1 = P.SPECS
EVOLUTION_ONLY = ("contact_iterations", "generations", "genotypes_per_population", "hidden", "elite_fraction",
                  "mutation_prob", "cauchy_scale", "budget", "individual_credit", "gene_range", "stagnation_v",
                  "stagnation_w", "stagnation_signal", "threshold_scale", "delta_gst", "delta_sst",
                  "specialization_threshold", "shaping_generations", "shaping_epochs", "shaping_population")
TABLE1_WORLD = {k: s for k, s in TABLE1.items() if k not in EVOLUTION_ONLY}
TF_CONVENTION = Spec("global", str, None, None, "global: one /tf for the domain, frames prefixed by the namespace, "
                     "under a common root 'world'; namespaced: the namespace's tf topic (/teamA/tf), plain frames "
                     "(gacc_ros/interface/tf.py)")

SHARED = {
    "env": Spec("1", str, None, None, "environment name, 1-10 (Table 3) or a shaping task (gacc_ros.task registry)"),
    "robots": Spec(3, int, 1, P.MAX_TEAM, "robots in the team (a shaping task's own count; another is refused)"),
    "seed": Spec(0, int, 0, P.MAX_SEED, "lifetime seed: epoch e starts from SeedSequence([seed, e])"),
}

WORLD = {
    "mode": Spec("lockstep", str, None, None, "lockstep: step t waits for every robot's command (or "
                 "command_timeout); free: step at rate_hz with whatever commands arrived"),
    "rate_hz": Spec(10.0, float, 0.01, 100000.0, "steps per second in free-running mode (10 = real time at iteration_dt 0.1 s)"),
    "command_timeout": Spec(1.0, float, 0.001, 600.0, "lockstep: seconds to wait for the commands of a step; a robot without one is a fault"),
    "start_timeout": Spec(10.0, float, 0.0, 600.0, "seconds to wait at an epoch's start for every robot's controller to connect"),
    "autostart": Spec(False, bool, None, None, "start epoch `epoch` of `seed` at startup (without a manager)"),
    "epoch": Spec(0, int, 0, 100000, "epoch autostart begins with"),
    "loop": Spec(False, bool, None, None, "after an epoch, start the next one by itself (up to `epochs`, then seed + 1)"),
    "state_every": Spec(1, int, 0, 1000000, "publish /world/state every k steps (0: only at an epoch's start and end)"),
    "markers_every": Spec(10, int, 0, 1000000, "publish /world/markers every k steps (0: never)"),
    "exit_when_done": Spec(False, bool, None, None, "exit when an autostarted run (epoch, or loop) is done"),
    "frame_prefix": Spec("", str, None, None, "put before every frame the world names (/tf, headers, markers), "
                         "e.g. 'teamA/'; not set: the namespace's ('/teamA' -> 'teamA/', root -> '') with "
                         "tf_convention global, none with namespaced"),
    "tf_convention": TF_CONVENTION,
}

CONTROLLER = {
    "robot_ids": Spec([0], list, None, None, "robots this controller runs (one process may run many)"),
    "weights_file": Spec("", str, None, None, "team or controller weights file (gacc_ros.io.weights); empty: wait for the manager"),
}

MANAGER = {
    "method": Spec("cone", str, None, None, "neuro-evolution method (gacc_ros.evolution.registry)"),
    "generations": Spec(1, int, 1, 100000, "generations to run"),
    "run_seed": Spec(0, int, 0, P.MAX_SEED, "seed of the evolution run"),
    "evaluator": Spec("graph", str, None, None, "graph: each lifetime through world_node + controller_node(s); embedded: in-process pymunk"),
    "out_dir": Spec("", str, None, None, "run directory (generations.jsonl, best_team.json, checkpoint.npz); empty: none"),
    "bag": Spec("", str, None, None, "MCAP bag directory to record to (must not exist); empty: no bag"),
    "record_steps": Spec(True, bool, None, None, "record /world/state of every step in the bag (graph evaluator)"),
    "lifetime_timeout": Spec(600.0, float, 1.0, 1e6, "seconds a lifetime through the graph may take before the run fails"),
    "connect_timeout": Spec(30.0, float, 1.0, 600.0, "seconds to wait for the world and the controllers to appear"),
    "world_timeout": Spec(5.0, float, 0.5, 600.0, "seconds without a /clock tick from the world during an epoch "
                          "before the run fails (keep it above the world's command_timeout)"),
    "tf_convention": TF_CONVENTION,  # where the world's /tf is, to record it
}

# every parameter a graph params file (config/graph.yaml) may set, in any section
GRAPH = {**TABLE1, **SHARED, **WORLD, **CONTROLLER, **MANAGER}

# parameters of rclpy itself, which any node accepts (`-p use_sim_time:=true`, QoS overrides)
STANDARD = ("use_sim_time", "start_type_description_service", "start_parameter_event_publisher")


def standard(name: str) -> bool:
    return name in STANDARD or name.startswith("qos_overrides.")


def coerce(name: str, spec: Spec, value: Any) -> Any:
    """The value as the spec's type (params.coerce, the one check of every parameter table)."""
    return P.coerce(name, value, f"parameter '{name}'", spec)


def _descriptor(name: str, spec: Spec, read_only: bool, allowed: tuple | None = None):
    """rcl_interfaces/ParameterDescriptor: description, range, and the allowed values of a
    parameter with choices (in additional_constraints, the field ROS has for that)."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor

    d = ParameterDescriptor(name=name, description=spec.doc, read_only=read_only)
    if allowed:
        d.additional_constraints = f"one of {', '.join(repr(a) for a in allowed)}"
    if spec.low is not None and spec.kind is float:
        d.floating_point_range = [FloatingPointRange(from_value=float(spec.low), to_value=float(spec.high), step=0.0)]
    elif spec.low is not None and spec.kind is int and spec.high < 2**63:
        d.integer_range = [IntegerRange(from_value=int(spec.low), to_value=int(spec.high), step=1)]
    return d


def _check_choice(name: str, value: Any, choices: Mapping[str, tuple]) -> None:
    allowed = choices.get(name)
    if allowed is not None and value not in allowed:
        raise ConfigError(f"parameter '{name}' must be {' or '.join(repr(a) for a in allowed)}, got {value!r}")


def declare(node, specs: Mapping[str, Spec], known=None, removed: Mapping[str, str] | None = None,
            live=(), choices: Mapping[str, tuple] | None = None, overrides: Mapping[str, Any] | None = None
            ) -> dict[str, Any]:
    """Declare each parameter with its description and range; check the given value first.
    known: the names a params file may set for this node (default: specs); removed: names of
    earlier versions -> what replaced them; live: the names that may change while the node
    runs (the others, the structure, are read-only); choices: parameter -> its allowed values.
    overrides: the node's given values (`given`), for a node that declares in several calls.
    Returns name -> value; a live change that passes the same checks updates it, a bad one is
    refused with the reason."""
    from rcl_interfaces.msg import SetParametersResult

    overrides = given(node) if overrides is None else overrides
    allowed = set(specs if known is None else known)
    unknown = sorted(k for k in overrides if k not in allowed)
    gone = [k for k in unknown if k in (removed or {})]
    if gone:
        raise ConfigError(f"parameter '{gone[0]}' is no longer used: {removed[gone[0]]}")
    if unknown:
        raise ConfigError(f"unknown parameter '{unknown[0]}' for {node.get_name()}")
    out = {}
    for name, spec in specs.items():
        value = coerce(name, spec, overrides[name]) if name in overrides else spec.default
        _check_choice(name, value, choices or {})
        descriptor = _descriptor(name, spec, name not in live, (choices or {}).get(name))
        value = node.declare_parameter(name, value, descriptor, ignore_override=True).value
        out[name] = list(value) if spec.kind is list else value

    def on_set(changes):
        checked = {}
        for p in changes:
            if p.name in specs:
                try:
                    checked[p.name] = coerce(p.name, specs[p.name], p.value)
                    _check_choice(p.name, checked[p.name], choices or {})
                except ConfigError as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
        out.update(checked)
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(on_set)
    return out


def given(node) -> dict[str, Any]:
    """The values the command line and params files give the node, taken back from it.

    Every node is made with automatically_declare_parameters_from_overrides=True, so rclpy has
    declared each given value as it came (its type as written: `-p rate_hz:=50` an integer).
    They are undeclared here, so that `declare` checks each one and declares it again with its
    own type, range and description, and so that a value meant for another node of the same
    params file (the shared `/**` section) is not left declared on this one. rclpy's own
    parameters stay as rclpy declared them."""
    out = {}
    for name in node.list_parameters([], 0).names:
        if standard(name):
            continue
        out[name] = node.get_parameter(name).value
        node.undeclare_parameter(name)
    return out


def declare_graph(node, section: Mapping[str, Spec], choices: Mapping[str, tuple] | None = None, live=(),
                  table: Mapping[str, Spec] = TABLE1, overrides: Mapping[str, Any] | None = None):
    """A graph node's parameters (the Table 1 ones of `table`, SHARED and its own section; any
    name of GRAPH may be in its params file). choices: parameter -> its allowed values; live,
    overrides: see declare. Returns (values, the gacc_ros.params dict)."""
    values = declare(node, {**table, **SHARED, **section}, known=GRAPH, live=live, choices=choices,
                     overrides=overrides)
    return values, table1(values)


def table1(values: Mapping[str, Any]) -> dict[str, Any]:
    """The gacc_ros.params dict out of declared values (checked again by params.merge)."""
    return P.merge(P.defaults(), {k: values[k] for k in TABLE1 if k in values}, "parameters")


MAX_NAME = 100  # characters of a node name, a namespace or a frame prefix (topics under them stay within ROS's 255)


def check_frame_prefix(value: str) -> None:
    """A frame prefix is empty or ROS name tokens, each followed by '/' ('teamA/'): a tab, a
    space, a leading '/' or 10 kB would reach every frame id of /tf."""
    import re

    if value and (len(value) > MAX_NAME or not re.fullmatch(r"([A-Za-z_][A-Za-z0-9_]*/)+", value)):
        raise ConfigError(f"parameter 'frame_prefix' must be empty or names each ending in '/' (e.g. 'teamA/'), "
                          f"at most {MAX_NAME} characters, got {value[:MAX_NAME]!r}")


TEXT_CHECKS = {"frame_prefix": check_frame_prefix}  # text parameters with a form beyond their kind


def check_params_file(path: str | Path, specs: Mapping[str, Spec] = GRAPH) -> dict:
    """A ROS 2 params file: a mapping of node names (or /**) to {ros__parameters: {...}}, each
    key one of `specs`. Any problem is one ConfigError line naming the file."""
    path = Path(path)
    data = load_mapping(path, "params file")
    if not isinstance(data, dict) or not data:
        raise ConfigError(f"{path}: expected a mapping of node names to 'ros__parameters' sections")
    for node, section in data.items():
        if not isinstance(section, dict) or not isinstance(section.get("ros__parameters"), dict):
            raise ConfigError(f"{path}: section '{node}' has no 'ros__parameters' mapping")
        for key, value in section["ros__parameters"].items():
            if standard(key):
                continue
            if key not in specs:
                raise ConfigError(f"{path}: unknown parameter '{key}' in section '{node}'")
            try:
                coerce(key, specs[key], value)
                TEXT_CHECKS.get(key, lambda v: None)(value)
            except ConfigError as exc:
                raise ConfigError(f"{path}: section '{node}': {exc}") from None
    return data


def params_files(argv: list[str]) -> list[str]:
    """The --params-file arguments of a ROS command line."""
    return [argv[i + 1] for i, a in enumerate(argv[:-1]) if a == "--params-file"]
