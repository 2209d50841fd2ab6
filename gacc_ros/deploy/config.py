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

_SIM = sim_params.defaults()
EPUCK_QUADRANTS = [7, 6, 5, 4, 3, 2, 1, 0]  # ps0 (front right, -17 deg) .. ps7 (front left, +17 deg)


@dataclasses.dataclass(frozen=True)
class Param:
    default: Any  # its Python type is the ROS parameter type
    low: float | None
    high: float | None
    doc: str


SPECS: dict[str, Param] = {
    # --- what to run ---
    "weights_file": Param("", None, None, "weights file (gacc export); a team file needs 'robot'"),
    "robot": Param(0, 0, 1000, "which robot of a team file to run (0-based); 0 for a controller file"),
    "control_rate_hz": Param(1.0 / _SIM["iteration_dt"], 0.1, 200.0,
                             "network iterations per second (paper: one per iteration_dt)"),
    # --- topics ---
    "ir_topics": Param([f"ps{i}" for i in range(8)], None, None, "8 IR proximity topics (sensor_msgs/Range)"),
    "light_topics": Param([f"ls{i}" for i in range(8)], None, None, "8 light topics (sensor_msgs/Illuminance)"),
    "odom_topic": Param("odom", None, None, "odometry (nav_msgs/Odometry) giving the heading"),
    "cmd_vel_topic": Param("cmd_vel", None, None, "wheel command (geometry_msgs/Twist)"),
    "gripper_topic": Param("gripper", None, None, "gripper width setting, std_msgs/Float64 (0.5 half, 1.0 full; Table 4)"),
    "light_setting_topic": Param("light_setting", None, None, "light-sensor setting, std_msgs/UInt8 (0 off, 1 A, 2 B)"),
    "trace_topic": Param("~/network_trace", None, None, "per-iteration inputs/hidden/outputs/action (Float64MultiArray)"),
    "publish_trace": Param(True, None, None, "publish the network trace (for logging and tests)"),
    # --- sensor mapping (section 3.3.1, 3.3.2) ---
    "ir_quadrants": Param(list(EPUCK_QUADRANTS), 0, 7,
                          "network IR input (quadrant, CCW from heading in 45 deg steps) fed by each IR topic"),
    "light_quadrants": Param(list(EPUCK_QUADRANTS), 0, 7, "network light input fed by each light topic"),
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
    "light_threshold": Param(_SIM["light_threshold"], 0.0, 1.0, "MO-3 below this selects light setting A, else B"),
    "gripper_threshold": Param(_SIM["gripper_threshold"], 0.0, 1.0, "MO-2 below this sets half width (A), else full (B)"),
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
    for key in ("ir_topics", "light_topics", "ir_quadrants", "light_quadrants"):
        if len(values[key]) != 8:
            raise ConfigError(f"parameter '{key}' needs 8 entries, got {len(values[key])}")
    for key in ("ir_quadrants", "light_quadrants"):
        bad = [q for q in values[key] if not 0 <= q <= 7]
        if bad:
            raise ConfigError(f"parameter '{key}' has quadrant {bad[0]} outside 0..7")
    if not values["ir_min_range"] < values["ir_max_range"]:
        raise ConfigError("parameter 'ir_min_range' must be below 'ir_max_range'")
    if not values["light_lux_ambient"] < values["light_lux_full"]:
        raise ConfigError("parameter 'light_lux_ambient' must be below 'light_lux_full'")
    if not values["weights_file"]:
        raise ConfigError("parameter 'weights_file' is not set (give a file from 'gacc export')")
    return DeployConfig(dict(values))
