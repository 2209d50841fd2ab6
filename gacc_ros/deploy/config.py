"""robot_controller parameters: one table of defaults, ranges and descriptions.

The node declares every entry as a ROS parameter (with its description and range), so a
params file such as config/epuck2.yaml can set any of them; `check()` then verifies what a
ROS range cannot express (list lengths, ordered pairs). Defaults are the e-puck2 profile;
the paper's values (Table 1, Table 4) come from gacc_ros.params.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Mapping

from gacc_ros import params as sim_params
from gacc_ros.errors import ConfigError
from gacc_ros.params import Spec

_SIM = sim_params.defaults()
# e-puck2 ps0..ps7 (and ls0..ls7, same housings) beam bearings [rad], CCW from the heading (REP 103):
# about -17, -46, -90, -151, 151, 90, 46, 17 deg (Webots' E-puck.proto sensor orientations; the
# housings themselves sit at about -18, -49, -90, -153 deg ... around the body).
EPUCK_BEARINGS = [-0.30, -0.80, -math.pi / 2, -2.64, 2.64, math.pi / 2, 0.80, 0.30]
CARRYING_TYPES = ("bool", "uint8")
# Parameters of earlier versions, with what replaced them (the node names it instead of 'unknown').
REMOVED = {
    "move_frame": "replaced by 'move_world_frame' (1 - the old value)",
    "ir_quadrants": "replaced by 'ir_bearings' (each sensor's bearing in radians, CCW from the heading; "
                    "the quadrant now follows the odometry heading, docs/deploy.md)",
    "light_quadrants": "replaced by 'light_bearings' (each sensor's bearing in radians, CCW from the heading; "
                       "the quadrant now follows the odometry heading, docs/deploy.md)",
}


def Param(default: Any, low: float | None, high: float | None, doc: str) -> Spec:  # noqa: N802 - reads as a type
    """A params.Spec whose kind is the default's type (which is the ROS parameter type)."""
    return Spec(default, type(default), low, high, doc)


SPECS: dict[str, Spec] = {
    # --- what to run ---
    "weights_file": Param("", None, None, "weights file (gacc export); a team file needs 'robot'"),
    "robot": Param(0, 0, sim_params.MAX_TEAM - 1, "which robot of a team file to run (0-based); 0 for a controller file"),
    "control_rate_hz": Param(1.0 / _SIM["iteration_dt"], 0.1, 200.0,
                             "network iterations per second (paper: one per iteration_dt)"),
    # --- topics ---
    "ir_topics": Param([f"ps{i}" for i in range(8)], None, None, "8 IR proximity topics (sensor_msgs/Range)"),
    "light_topics": Param([f"ls{i}" for i in range(8)], None, None, "8 light topics (sensor_msgs/Illuminance)"),
    "odom_topic": Param("odom", None, None, "odometry (nav_msgs/Odometry): heading and position"),
    "cmd_vel_topic": Param("cmd_vel", None, None, "wheel command (geometry_msgs/Twist)"),
    "gripper_topic": Param("gripper", None, None, "gripper width setting, std_msgs/Float64 (0.5 half, 1.0 full; Table 4)"),
    "light_setting_topic": Param("light_setting", None, None, "light-sensor setting, std_msgs/UInt8 (0 off, 1 A, 2 B)"),
    "carrying_topic": Param("carrying", None, None, "whether the gripper holds a block (see carrying_type); "
                            "not carrying until a message arrives"),
    "carrying_type": Param("bool", None, None, "message type of carrying_topic: 'bool' (std_msgs/Bool) or "
                           "'uint8' (std_msgs/UInt8, non-zero = carrying)"),
    "trace_topic": Param("~/network_trace", None, None, "per-iteration inputs/hidden/outputs/action (Float64MultiArray)"),
    "publish_trace": Param(True, None, None, "publish the network trace (for logging and tests)"),
    # --- sensor mapping (section 3.3.1, 3.3.2) ---
    "ir_bearings": Param(list(EPUCK_BEARINGS), None, None,
                         "[rad] bearing of each IR topic's sensor, CCW from the robot's heading (REP 103)"),
    "light_bearings": Param(list(EPUCK_BEARINGS), None, None,
                            "[rad] bearing of each light topic's sensor, CCW from the robot's heading"),
    "sensor_world_frame": Param(int(_SIM["sensor_world_frame"]), 0, 1,
                                "0: quadrant q = bearings [45q, 45q+45) deg from the robot's heading (the "
                                "simulation's default); 1: from odom +x"),
    "move_world_frame": Param(int(_SIM["move_world_frame"]), 0, 1,
                              "0: the network's dx, dy are in the robot's frame, +x its heading (the simulation's "
                              "default); 1: in odom axes"),
    "ir_range_from_message": Param(True, None, None, "use each Range message's min_range/max_range for scaling"),
    "ir_min_range": Param(0.005, 0.0, 10.0, "[m] range at or below which proximity reads 1"),
    "ir_max_range": Param(0.07, 0.0, 10.0, "[m] range at or beyond which proximity reads 0"),
    "light_lux_ambient": Param(0.0, 0.0, 1e6, "[lux] illuminance with no block light in view (reads 0)"),
    "light_lux_full": Param(1000.0, 0.0, 1e6, "[lux] illuminance of a full-intensity (type B) light at contact (reads 1)"),
    "light_a_max": Param(_SIM["light_intensity_a"], 0.0, 1.0,
                         "setting A sees scaled light values up to this (dim, type A lights); brighter reads 0"),
    "light_b_min": Param(_SIM["light_intensity_a"], 0.0, 1.0,
                         "setting B sees scaled light values from this up (bright, type B lights); dimmer reads 0"),
    # --- action semantics (section 3.3.3-3.3.5, Table 4) ---
    "d_max": Param(_SIM["move_range_frac"] * _SIM["arena_size"], 1e-6, 100.0,
                   "[m] simulated move per iteration the network was evolved with (Table 1)"),
    "idle_epsilon": Param(_SIM["idle_epsilon"], 0.0, 100.0,
                          "[m] a simulated move shorter than this is idle: the robot stands still (I-8)"),
    "light_threshold": Param(_SIM["light_threshold"], 0.0, 1.0, "MO-3 below this selects light setting A, else B"),
    "gripper_threshold": Param(_SIM["gripper_threshold"], 0.0, 1.0, "MO-2 below this sets half width (A), else full (B)"),
    "carry_homing": Param(int(_SIM["carry_homing"]), 0, 1,
                          "1: while carrying, the move frame's +x points at the zone centre "
                          "(as evolved, I-13); 0: off"),
    "zone_x": Param(0.0, -1e6, 1e6, "[m] construction-zone centre in the odometry frame (carry_homing)"),
    "zone_y": Param(0.0, -1e6, 1e6, "[m] construction-zone centre in the odometry frame (carry_homing)"),
    # --- motion law ---
    "cruise_speed": Param(0.12, 0.0, 10.0, "[m/s] forward speed for the longest move (|dx, dy| = d_max / sqrt 2)"),
    "heading_gain": Param(4.0, 0.0, 100.0, "[1/s] angular speed per radian of heading error"),
    "align_tolerance": Param(0.35, 0.0, math.pi, "[rad] drive forward only when the heading error is below this"),
    # --- safety ---
    "max_linear_speed": Param(0.12, 0.0, 10.0, "[m/s] |v| is clamped to this (e-puck2 wheels: 0.154 m/s)"),
    "max_angular_speed": Param(3.0, 0.0, 100.0, "[rad/s] |omega| is clamped to this"),
    "command_timeout": Param(0.25, 0.01, 60.0, "[s] a Twist is replaced by zero this long after it was computed"),
    "sensor_timeout": Param(0.5, 0.01, 60.0, "[s] any sensor or odometry older than this stops the robot"),
}


@dataclasses.dataclass(frozen=True)
class DeployConfig:
    """The checked parameter values, as attributes (names as in SPECS)."""

    values: Mapping[str, Any]

    def __getattr__(self, name: str) -> Any:
        try:
            return self.values[name]
        except KeyError:
            raise AttributeError(name) from None


def check(values: Mapping[str, Any]) -> DeployConfig:
    """Cross-field checks a ROS range cannot express; ConfigError names the parameter."""
    missing = [k for k in SPECS if k not in values]
    if missing:
        raise ConfigError(f"missing parameter '{missing[0]}'")
    for key in ("ir_topics", "light_topics", "ir_bearings", "light_bearings"):
        if len(values[key]) != 8:
            raise ConfigError(f"parameter '{key}' needs 8 entries, got {len(values[key])}")
    for key in ("ir_bearings", "light_bearings"):
        bad = [b for b in values[key] if not (math.isfinite(b) and abs(b) <= 2 * math.pi)]
        if bad:
            raise ConfigError(f"parameter '{key}' has bearing {bad[0]!r} outside [-2 pi, 2 pi] rad "
                              "(give radians, not degrees)")
    if values["carrying_type"] not in CARRYING_TYPES:
        raise ConfigError(f"parameter 'carrying_type' = {values['carrying_type']!r} is not one of "
                          f"{', '.join(CARRYING_TYPES)}")
    if not values["ir_min_range"] < values["ir_max_range"]:
        raise ConfigError("parameter 'ir_min_range' must be below 'ir_max_range'")
    if not values["light_lux_ambient"] < values["light_lux_full"]:
        raise ConfigError("parameter 'light_lux_ambient' must be below 'light_lux_full'")
    if not values["weights_file"]:
        raise ConfigError("parameter 'weights_file' is not set (give a file from 'gacc export')")
    return DeployConfig(dict(values))
