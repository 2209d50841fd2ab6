"""Safety rules of robot_controller, as plain functions of time (no ROS clock here).

- Stale data: every sensor topic and the odometry must have arrived within sensor_timeout;
  otherwise the robot stops and the network is not stepped (its inputs would be made up).
  Times are receipt times on the controller's clock, so a robot whose clock is not
  synchronised with the controller's still works.
- Command timeout: a Twist is valid for command_timeout after it was computed; a watchdog
  then sends zero. This also makes one move last about one iteration, as in 3.3.3.
- Clamp: gacc_ros.deploy.commands.clamp, applied to every Twist.
"""

from __future__ import annotations

from typing import Mapping


def stale_topics(last_seen: Mapping[str, float | None], now: float, timeout: float) -> list[str]:
    """Names whose last message is missing or older than timeout seconds, in the given order."""
    return [name for name, t in last_seen.items() if t is None or now - t > timeout]


def command_expired(last_command: float | None, now: float, timeout: float) -> bool:
    """True once the last non-zero command is older than timeout (or there was none)."""
    return last_command is None or now - last_command > timeout
