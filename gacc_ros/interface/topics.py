"""Topic and service names and their QoS profiles (docs/graph.md explains the choices).

- SENSORS, COMMANDS: reliable, keep-last 10, volatile. A lockstep step waits for every robot's
  command, so a command must never be dropped silently; at most one step per robot is in flight,
  so 10 is several steps of slack. Volatile: a late joiner must not act on an old step.
- STATE: reliable, keep-last 100: a recorder (the manager, a bag) sees every step unless it
  falls 100 steps behind; viewers (RViz, Foxglove) subscribe with any reliability.
- MARKERS: reliable, keep-last 1, transient-local: RViz started later still draws the world.
- CLOCK: reliable, keep-last 1 (matches both best-effort and reliable /clock subscribers).
- LATCHED (run settings, generation summaries, weights, lifetimes): reliable, keep-last 100,
  transient-local.
- /tf, /tf_static: as tf2's broadcasters offer them (interface/tf.py).
`offered_qos(topic)` is the one answer to "what does this topic's publisher offer"; a bag
records it as the topic's offered_qos_profiles, so `ros2 bag play` and `gacc replay` offer the
same (a late RViz still gets the latched markers and summaries).
"""

from __future__ import annotations

import re

from gacc_ros.interface import tf

STATE = "/world/state"
MARKERS = "/world/markers"
CLOCK = "/clock"
RESET_SERVICE = "/world/reset_epoch"
GET_STATE_SERVICE = "/world/get_state"
WEIGHTS = "/controllers/weights"  # weights for any controller_node (latched)
RUN = "/gacc/run"  # a recorded run's settings, JSON (std_msgs/String)
SUMMARY = "/evolution/generation_summary"  # one GenerationSummary per generation
LIFETIME = "/evolution/lifetime"  # one LifetimeResult per evaluated (or recorded) lifetime
# the team of each recorded lifetime, one ControllerWeights per robot (robot 0 first): `gacc
# evolve` records each selected generation's fittest team, the graph's manager every team it
# evaluates. One name for both paths, so one verify/replay/render reads either bag.
TEAM = "/evolution/team"

# message type of each fixed topic (what a bag declares)
TYPES = {
    STATE: "gacc_msgs/msg/WorldState",
    MARKERS: "visualization_msgs/msg/MarkerArray",
    CLOCK: "rosgraph_msgs/msg/Clock",
    WEIGHTS: "gacc_msgs/msg/ControllerWeights",
    RUN: "std_msgs/msg/String",
    SUMMARY: "gacc_msgs/msg/GenerationSummary",
    LIFETIME: "gacc_msgs/msg/LifetimeResult",
    TEAM: "gacc_msgs/msg/ControllerWeights",
}
SENSORS_TYPE = "gacc_msgs/msg/RobotSensors"
COMMAND_TYPE = "gacc_msgs/msg/MotorCommand"


def sensors_topic(i: int) -> str:
    return f"/robot_{i}/sensors"


def command_topic(i: int) -> str:
    return f"/robot_{i}/motor_cmd"


def load_service(i: int) -> str:
    return f"/robot_{i}/load_controller"


def node_relative(name: str) -> str:
    """The name as a node creates it: relative, so the node's namespace prefixes it and
    `-r __ns:=/teamA` moves a whole graph (/clock included: remap `/clock:=/teamA/clock` for
    use_sim_time nodes there). The absolute names above are those of the default namespace,
    which bags record."""
    return name.lstrip("/")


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


_LATCHED = (RUN, SUMMARY, LIFETIME, TEAM, WEIGHTS)


def offered_qos(topic: str):
    """The QoS profile the graph's publisher of `topic` (a default-namespace name) offers."""
    fixed = {STATE: state_qos, MARKERS: markers_qos, CLOCK: clock_qos, tf.TF: tf.qos, tf.TF_STATIC: tf.static_qos}
    if topic in fixed:
        return fixed[topic]()
    if topic in _LATCHED:
        return latched_qos()
    if re.fullmatch(r"/robot_\d+/(sensors|motor_cmd)", topic):
        return sensors_qos() if topic.endswith("sensors") else commands_qos()
    raise KeyError(f"no publisher of the graph offers {topic}")
