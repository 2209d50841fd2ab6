"""What the graph nodes (world_node, controller_node, evolution_manager) share: QoS profiles,
parameter declaration from a params file, message conversions, and the process entry point.

QoS (docs/graph.md explains the choices):
- SENSORS, COMMANDS: reliable, keep-last 10, volatile. A lockstep step waits for every robot's
  command, so a command must never be dropped silently; at most one step per robot is in flight,
  so 10 is several steps of slack. Volatile: a late joiner must not act on an old step.
- STATE: reliable, keep-last 100: a recorder (the manager, a bag) sees every step unless it
  falls 100 steps behind; viewers (RViz, Foxglove) subscribe with any reliability.
- MARKERS: reliable, keep-last 1, transient-local: RViz started later still draws the world.
- CLOCK: reliable, keep-last 1 (matches both best-effort and reliable /clock subscribers).
- LATCHED (generation summaries, weights): reliable, keep-last 100, transient-local.
"""

from __future__ import annotations

import math
import signal
import sys
from pathlib import Path
from typing import Any, Callable

import numpy as np

from gacc_ros import params as P
from gacc_ros.errors import ConfigError, GaccError

# -- QoS -----------------------------------------------------------------------------------------

def _qos(depth: int, transient: bool = False):
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if transient else DurabilityPolicy.VOLATILE)


def sensors_qos():
    return _qos(10)


def commands_qos():
    return _qos(10)


def state_qos():
    return _qos(100)


def markers_qos():
    return _qos(1, transient=True)


def clock_qos():
    return _qos(1)


def latched_qos():
    return _qos(100, transient=True)


def sensors_topic(i: int) -> str:
    return f"/robot_{i}/sensors"


def command_topic(i: int) -> str:
    return f"/robot_{i}/motor_cmd"


def load_service(i: int) -> str:
    return f"/robot_{i}/load_controller"


WEIGHTS_TOPIC = "/controllers/weights"
STATE_TOPIC = "/world/state"
MARKERS_TOPIC = "/world/markers"
RESET_SERVICE = "/world/reset_epoch"
GET_STATE_SERVICE = "/world/get_state"
SUMMARY_TOPIC = "/evolution/generation"
LIFETIME_TOPIC = "/evolution/lifetime"

# -- parameters ------------------------------------------------------------------------------------

# name -> (default, description, low, high); low/high None for strings, bools and arrays
Spec = tuple

# Table 1 parameters the world and the manager both read (gacc_ros.params): one place, so the
# params file's shared section (`/**:`) gives both the same values.
TABLE1 = {k: (s.default, s.doc, s.low, s.high) for k, s in P.SPECS.items()}

SHARED = {
    "env": ("1", "environment name, 1-10 (Table 3) or a shaping task (gacc_ros.task registry)", None, None),
    "robots": (3, "robots in the team (a shaping task fixes its own)", 1, 1000),
    "seed": (0, "lifetime seed: epoch e starts from SeedSequence([seed, e])", 0, 2**62),
}

WORLD = {
    "mode": ("lockstep", "lockstep: step t waits for every robot's command (or command_timeout); "
                         "free: step at rate_hz with whatever commands arrived", None, None),
    "rate_hz": (10.0, "steps per second in free-running mode (10 = real time at iteration_dt 0.1 s)", 0.01, 100000.0),
    "command_timeout": (1.0, "lockstep: seconds to wait for the commands of a step; a robot without one is a fault", 0.001, 600.0),
    "start_timeout": (10.0, "seconds to wait at an epoch's start for every robot's controller to connect", 0.0, 600.0),
    "autostart": (False, "start epoch `epoch` of `seed` at startup (without a manager)", None, None),
    "epoch": (0, "epoch autostart begins with", 0, 100000),
    "loop": (False, "after an epoch, start the next one by itself (up to `epochs`, then seed + 1)", None, None),
    "state_every": (1, "publish /world/state every k steps (0: only at an epoch's start and end)", 0, 1000000),
    "markers_every": (10, "publish /world/markers every k steps (0: never)", 0, 1000000),
    "exit_when_done": (False, "exit when an autostarted run (epoch, or loop) is done", None, None),
}

CONTROLLER = {
    "robot_ids": ([0], "robots this controller runs (one process may run many)", None, None),
    "weights_file": ("", "team or controller weights file (gacc_ros.io.weights); empty: wait for the manager", None, None),
}

MANAGER = {
    "method": ("cone", "neuro-evolution method (gacc_ros.evolution.registry)", None, None),
    "generations": (1, "generations to run", 1, 100000),
    "run_seed": (0, "seed of the evolution run", 0, 2**62),
    "evaluator": ("graph", "graph: each lifetime through world_node + controller_node(s); embedded: in-process pymunk", None, None),
    "out_dir": ("", "run directory (generations.jsonl, best_team.json); empty: none", None, None),
    "bag": ("", "MCAP bag directory to record to (must not exist); empty: no bag", None, None),
    "record_steps": (True, "record /world/state of every step in the bag (graph evaluator)", None, None),
    "lifetime_timeout": (600.0, "seconds a lifetime through the graph may take before the run fails", 1.0, 1e6),
    "connect_timeout": (30.0, "seconds to wait for the world and the controllers to appear", 1.0, 600.0),
    "world_timeout": (5.0, "seconds without a /clock tick from the world during an epoch before the run fails "
                      "(keep it above the world's command_timeout)", 0.5, 600.0),
    "max_teams": (0, "evaluate at most this many teams per ask (0: all; for tests and demos)", 0, 1000000),
}

KNOWN = set(TABLE1) | set(SHARED) | set(WORLD) | set(CONTROLLER) | set(MANAGER) | {"use_sim_time"}


def _type_name(value: Any) -> str:
    return {bool: "bool", int: "integer", float: "double", str: "string"}.get(type(value), "array")


def _coerce(name: str, spec: Spec, value: Any) -> Any:
    default, doc, low, high = spec
    if isinstance(default, bool):
        ok = isinstance(value, bool)
    elif isinstance(default, int):
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif isinstance(default, float):
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        value = float(value) if ok else value
    elif isinstance(default, str):
        ok = isinstance(value, str)
    else:
        value = list(value) if isinstance(value, (list, tuple)) or hasattr(value, "tolist") else value
        ok = isinstance(value, list) and all(isinstance(v, int) and not isinstance(v, bool) for v in value)
    if not ok:
        raise ConfigError(f"parameter '{name}' must be {_type_name(default)}, got {value!r} ({doc})")
    if isinstance(value, float) and math.isnan(value):
        raise ConfigError(f"parameter '{name}' is NaN ({doc})")
    if low is not None and not (low <= value <= high):
        raise ConfigError(f"parameter '{name}' = {value!r} is outside [{low}, {high}] ({doc})")
    return value


def declare(node, specs: dict[str, Spec]) -> dict[str, Any]:
    """Declare each parameter with its description and range; check the params file's value
    first, so a bad one is one plain line (ConfigError). Returns name -> value."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    from rclpy.parameter import Parameter

    overrides = node._parameter_overrides
    unknown = sorted(k for k in overrides if k not in KNOWN)
    if unknown:
        raise ConfigError(f"unknown parameter '{unknown[0]}' for {node.get_name()}")
    out = {}
    for name, spec in specs.items():
        default, doc, low, high = spec
        given = overrides.get(name)
        if given is not None:
            value = _coerce(name, spec, given.value)
            overrides[name] = Parameter(name, Parameter.Type.from_parameter_value(default if not isinstance(default, list) else [0]), value)
        d = ParameterDescriptor(name=name, description=doc)
        if low is not None and isinstance(default, float):
            d.floating_point_range = [FloatingPointRange(from_value=float(low), to_value=float(high), step=0.0)]
        elif low is not None and isinstance(default, int) and not isinstance(default, bool) and high < 2**63:
            d.integer_range = [IntegerRange(from_value=int(low), to_value=int(high), step=1)]
        value = node.declare_parameter(name, default, d).value
        out[name] = list(value) if isinstance(default, list) else value
    return out


def table1(values: dict[str, Any]) -> dict[str, Any]:
    """The gacc_ros.params dict out of declared values (checked again by params.merge)."""
    return P.merge(P.defaults(), {k: values[k] for k in TABLE1 if k in values}, "parameters")


def check_params_file(path: str | Path) -> dict:
    """A ROS 2 params file: a mapping of node names (or /**) to {ros__parameters: {...}}.
    Any problem is one ConfigError line naming the file."""
    from gacc_ros.validation.yamlfile import load_mapping

    path = Path(path)
    data = load_mapping(path, "params file")
    if not isinstance(data, dict) or not data:
        raise ConfigError(f"{path}: expected a mapping of node names to 'ros__parameters' sections")
    for node, section in data.items():
        if not isinstance(section, dict) or not isinstance(section.get("ros__parameters"), dict):
            raise ConfigError(f"{path}: section '{node}' has no 'ros__parameters' mapping")
        for key, value in section["ros__parameters"].items():
            if key not in KNOWN:
                raise ConfigError(f"{path}: unknown parameter '{key}' in section '{node}'")
            spec = {**TABLE1, **SHARED, **WORLD, **CONTROLLER, **MANAGER}.get(key)
            if spec is not None:
                try:
                    _coerce(key, spec, value)
                except ConfigError as exc:
                    raise ConfigError(f"{path}: section '{node}': {exc}") from None
    return data


def params_file_from_argv(argv: list[str]) -> list[str]:
    return [argv[i + 1] for i, a in enumerate(argv[:-1]) if a == "--params-file"]


# -- message conversions -----------------------------------------------------------------------------

def sensors_msg(msg_cls, step: int, robot: int, inputs_row: np.ndarray, setting: int, gripper: int,
                carried: int, btype: np.ndarray):
    m = msg_cls()
    m.step = int(step)
    m.robot_id = int(robot)
    m.ir = inputs_row[:8]
    m.light = inputs_row[8:16]
    m.light_setting = int(setting)
    m.gripper_setting = int(gripper)
    m.carried_block = int(carried)
    m.carried_type = 0 if carried < 0 else int(btype[carried]) + 1
    return m


def command_inputs(msg) -> np.ndarray:
    """The 16 network inputs of a RobotSensors message, in the core's order (8 IR, 8 light)."""
    out = np.empty(16)
    out[:8] = msg.ir
    out[8:] = msg.light
    return out


def check_command(msg, robot: int) -> str | None:
    """None for a usable MotorCommand for `robot`, else why it is refused."""
    outputs = np.asarray(msg.outputs, dtype=np.float64)
    if outputs.shape != (4,):
        return f"outputs has {outputs.size} values, expected 4"
    if not np.isfinite(outputs).all():
        return f"outputs {outputs.tolist()} contain NaN or infinity"
    if int(msg.action) > 3:
        return f"action {int(msg.action)} is not 0..3"
    if int(msg.robot_id) != robot:
        return f"robot_id {int(msg.robot_id)} on robot {robot}'s topic"
    return None


def time_msg(seconds: float):
    from builtin_interfaces.msg import Time

    ns = int(round(seconds * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


# -- the process entry point ---------------------------------------------------------------------

def run_node(prog: str, make_node: Callable, argv: list[str] | None = None, executor: str = "single") -> int:
    """rclpy.init, make_node(), spin until done or Ctrl-C/SIGTERM; a bad params file or
    parameter prints one line `prog: error: ...` and returns 2."""
    import rclpy
    import rclpy.exceptions
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

    argv = list(sys.argv if argv is None else argv)
    try:
        for path in params_file_from_argv(argv):
            check_params_file(path)
    except GaccError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    rclpy.init(args=argv, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    stop = {"flag": False}

    def on_signal(signum, frame):
        stop["flag"] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    node = None
    code = 0
    try:
        node = make_node()
        if executor == "events":
            from rclpy.experimental.events_executor import EventsExecutor

            ex = EventsExecutor()
        else:
            ex = SingleThreadedExecutor()
        ex.add_node(node)
        while not stop["flag"] and not getattr(node, "finished", False) and rclpy.ok():
            ex.spin_once(timeout_sec=0.1)
        code = int(getattr(node, "exit_code", 0))
    except (GaccError, rclpy.exceptions.ParameterException) as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        code = 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            close = getattr(node, "close", None)
            if callable(close):
                try:
                    close()
                except Exception as exc:  # noqa: BLE001 - report, still shut down
                    print(f"{prog}: error while closing: {exc}", file=sys.stderr)
                    code = code or 1
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return code
