"""Core arrays <-> gacc_msgs messages (SI units, REP 103): the one place each message is built.

Message classes come from the generated interface package (msg_defs/gacc_msgs, built by
`make setup`); nothing here starts ROS.
"""

from __future__ import annotations

import json
import math

import numpy as np

from gacc_ros.core import layout
from gacc_ros.interface import tf
from gacc_ros.interface.cdr import fill


def _msgs():
    import gacc_msgs.msg as m

    return m


def stamp(seconds: float) -> tuple[int, int]:
    """(sec, nanosec) of a simulated time [s], rounded to the nanosecond."""
    ns = int(round(seconds * 1e9))
    return ns // 1_000_000_000, ns % 1_000_000_000


def stamps(seconds) -> tuple[np.ndarray, np.ndarray]:
    """`stamp` of each time of an array [s]: (sec, nanosec) int64 arrays of its shape."""
    ns = np.round(np.asarray(seconds, dtype=np.float64) * 1e9).astype(np.int64)
    return ns // 1_000_000_000, ns % 1_000_000_000


def time(seconds: float):
    """builtin_interfaces/Time of a simulated time [s] (`stamp`)."""
    from builtin_interfaces.msg import Time

    sec, nanosec = stamp(seconds)
    return Time(sec=sec, nanosec=nanosec)


def header(seconds: float, frame_id: str):
    """std_msgs/Header at a simulated time [s] in a frame (gacc_ros.interface.tf names them)."""
    from std_msgs.msg import Header

    return Header(stamp=time(seconds), frame_id=str(frame_id))


def sensors_fields(step, robot, inputs, light_setting, gripper_setting, carried_block, carried_type) -> dict:
    """RobotSensors' fields but its header: the one statement of which value goes where, read by
    wire.SensorsWire and recording/batch_encode. Scalars for one robot, or arrays
    with leading axes for many at once; inputs (..., 16): 8 IR then 8 light readings (paper
    3.3.1, 3.3.2); carried_type 0 none, 1 A, 2 B."""
    inputs = np.asarray(inputs)
    return {"step": step, "robot_id": robot, "ir": inputs[..., :8], "light": inputs[..., 8:16],
            "light_setting": light_setting, "gripper_setting": gripper_setting, "carried_type": carried_type,
            "carried_block": carried_block}


def carried_type(block: int, btype) -> int:
    """RobotSensors.carried_type of a carried block index (-1: none)."""
    return 0 if block < 0 else int(btype[block]) + 1


def carried_types(carried_block, btype) -> np.ndarray:
    """carried_type of each carried block index (any shape; -1: none), as `carried_type`."""
    padded = np.append(np.asarray(btype, dtype=np.int64), 0)  # -1 reads the pad (worlds without blocks too)
    carried_block = np.asarray(carried_block)
    return np.where(carried_block < 0, 0, padded[carried_block] + 1)


def sensor_inputs(msg) -> np.ndarray:
    """The 16 network inputs of a RobotSensors message, in the core's order (8 IR, 8 light)."""
    out = np.empty(16)
    out[:8] = msg.ir
    out[8:] = msg.light
    return out


# The MotorCommand field each argument of `command_fields` fills, in argument order, each
# argument one field as given: the per-step packer (wire.CommandWire) is laid out from this
# tuple, and tests/test_codec.py checks it names every field of msg_defs' MotorCommand but
# the header (a field added there needs its line here).
COMMAND_ARGUMENTS = ("step", "robot_id", "outputs", "action")


def command_fields(step, robot, outputs, action) -> dict:
    """MotorCommand's fields but its header (`COMMAND_ARGUMENTS`; read by wire.CommandWire and
    recording/batch_encode): outputs (..., 4) MO-0..MO-3, action their argmax (paper 3.3.5)."""
    return dict(zip(COMMAND_ARGUMENTS, (step, robot, outputs, action)))


def command_fault(msg, robot: int) -> tuple[str, str] | None:
    """None for a usable MotorCommand for `robot`, else (kind, why) it is refused: the
    documented ranges (docs/messages.md) are the world's boundary, so a controller that sends
    absurd but finite values (1e308, an output outside the sigmoid's [0, 1], an action that is
    not the argmax of its outputs) never moves a robot. kind names the fault for logging once."""
    outputs = [float(v) for v in msg.outputs]  # plain floats: this runs per robot and step
    if len(outputs) != 4:
        return "size", f"outputs has {len(outputs)} values, expected 4"
    if not all(map(math.isfinite, outputs)):
        return "finite", f"outputs {outputs} contain NaN or infinity"
    if not all(0.0 <= v <= 1.0 for v in outputs):
        return "range", f"outputs {outputs} are not all in [0, 1] (sigmoid activations)"
    action = int(msg.action)
    if action > 3:
        return "action", f"action {action} is not 0..3"
    if outputs[action] != max(outputs):
        return "argmax", f"action {action} is not the argmax of outputs {outputs} (paper 3.3.5)"
    if int(msg.robot_id) != robot:
        return "robot_id", f"robot_id {int(msg.robot_id)} on robot {robot}'s topic"
    return None


def check_command(msg, robot: int) -> str | None:
    """None for a usable MotorCommand for `robot`, else why it is refused (`command_fault`)."""
    fault = command_fault(msg, robot)
    return None if fault is None else fault[1]


def structure(structure_id: int, block_ids, block_types, correct: int | None = None, required: int | None = None):
    """Structure: its blocks in placement order; block_types 1 A, 2 B; correct defaults to the
    number of blocks; required None = not known (a recording)."""
    m = _msgs().Structure()
    m.structure_id = int(structure_id)
    m.block_ids = [int(k) for k in block_ids]
    m.block_types = [int(c) for c in block_types]
    m.correct = len(m.block_ids) if correct is None else int(correct)
    if required is not None:
        m.required, m.complete = int(required), m.correct >= required
    return m


def world_state_fields(step, pose, light, carried, blocks, btype, fitness, actions=None, outputs=None) -> dict:
    """WorldState's fields of a world's state, as path -> values: the one statement of which
    value goes where, read by `world_state` and recording/batch_encode.world_states. One state
    (step, fitness scalars; pose (n, 3) x, y, heading; light, carried (n,) setting and carried
    block, -1 none; blocks (Q, 4) x, y, state, structure; btype (Q,) 0 A, 1 B; actions (n,) and
    outputs (n, 4) of the last step) or T states with a leading axis on every argument but btype
    (step, fitness (T, 1), pose (T, n, 3), ...). Every value has the states' leading axes."""
    pose, carried, blocks = np.asarray(pose), np.asarray(carried), np.asarray(blocks)
    lead, Q = pose.shape[:-2], blocks.shape[-2]
    out = {"step": step, "fitness": fitness,
           "robots.robot_id": np.broadcast_to(np.arange(pose.shape[-2]), pose.shape[:-1]),
           "robots.pose.x": pose[..., 0], "robots.pose.y": pose[..., 1], "robots.pose.theta": pose[..., 2],
           "robots.light_setting": light, "robots.carried_block": carried,
           "blocks.block_id": np.broadcast_to(np.arange(Q), lead + (Q,)),
           "blocks.type": np.broadcast_to(np.asarray(btype) + 1, lead + (Q,)),
           "blocks.pose.x": blocks[..., 0], "blocks.pose.y": blocks[..., 1], "blocks.carried_by": carriers(carried, Q),
           "blocks.placed": blocks[..., 2].astype(int) == layout.PLACED,
           "blocks.structure_id": blocks[..., 3].astype(np.int64)}
    if actions is not None:
        out["robots.last_action"], out["robots.outputs"] = actions, outputs
    return out


def carriers(carried, Q: int) -> np.ndarray:
    """(..., Q) the robot carrying each block (-1 none) from carried (..., n); if two robots
    claim one block, the later robot wins."""
    carried = np.asarray(carried)
    flat = carried.reshape(-1, carried.shape[-1])
    out = np.full((len(flat), Q), -1, np.int64)
    for i in range(flat.shape[1]):
        rows = np.flatnonzero(flat[:, i] >= 0)
        out[rows, flat[rows, i]] = i
    return out.reshape(carried.shape[:-1] + (Q,))


def world_state(seconds: float, env: str, seed: int, epoch: int, step: int, iterations: int, done: bool,
                pose, light, carried, blocks, btype, structures, fitness: float, actions=None, outputs=None,
                gripper=None, speeds=None, faults_now=None, counts: dict | None = None):
    """WorldState of one world: `world_state_fields` of one state, stamped `seconds` [s], and
    structures (Structure messages). Optional: gripper (n,); speeds ((n,), (n,)) linear [m/s]
    and angular [rad/s]; faults_now (n,) bool; counts: stats, behaviour, switches, robot_placed,
    faults, robot_counts (flat arrays of the epoch so far).
    """
    values = {"env": str(env), "seed": seed, "epoch": epoch, "iterations": iterations, "done": done,
              **world_state_fields(step, pose, light, carried, blocks, btype, fitness, actions, outputs)}
    if gripper is not None:
        values["robots.gripper_setting"] = gripper
    if speeds is not None:
        values["robots.linear_speed"], values["robots.angular_speed"] = speeds
    if faults_now is not None:
        values["robots.fault"] = faults_now
    values.update(counts or {})
    ws = fill(_msgs().WorldState(header=header(seconds, tf.WORLD)), values)
    ws.structures = list(structures)
    return ws


def recorded_world_state(rec, b: int, t: int, btype, env: str, seed: int, epoch: int, dt: float, iterations: int,
                         stamp: float | None = None):
    """WorldState after t iterations of world b of a Recording (gacc_ros.world.batch), stamped
    `stamp` seconds (default t * dt: the epoch's own time)."""
    last = {} if t == 0 else {"actions": rec.actions[b, t - 1], "outputs": rec.outputs[b, t - 1]}
    return world_state(t * dt if stamp is None else stamp, env, seed, epoch, t, iterations, t >= iterations, rec.pose[b, t], rec.setting[b, t],
                       rec.carrying[b, t], rec.blocks[b, t], btype, recorded_structures(rec, b, t, btype),
                       rec.placed[b, t], **last)


def recorded_structures(rec, b: int, t: int, btype):
    """Structures so far, blocks in placement order (the step each first showed as placed)."""
    placed = rec.blocks[b, : t + 1, :, 2] == layout.PLACED  # (t+1, Q)
    first = np.where(placed.any(axis=0), placed.argmax(axis=0), -1)
    struct = rec.blocks[b, t, :, 3].astype(int)
    out = []
    for s in sorted(set(struct[first >= 0].tolist())):
        ids = [k for k in np.argsort(first, kind="stable") if first[k] >= 0 and struct[k] == s]
        out.append(structure(s, ids, [int(btype[k]) + 1 for k in ids]))
    return out


def weights(method: str, robot: int, generation: int, controller: np.ndarray):
    m = _msgs().ControllerWeights()
    m.method, m.robot_id, m.generation = str(method), int(robot), int(generation)
    m.shape = list(controller.shape)
    m.data = [float(v) for v in np.asarray(controller, dtype=np.float64).ravel()]
    return m


def generation_summary(method: str, env: str, summary: dict, best_so_far: float, evaluations: int, seconds: float):
    """GenerationSummary of an algorithm's generation metrics (gacc_ros.evolution.base)."""
    m = _msgs().GenerationSummary()
    m.method, m.env = str(method), str(env)
    m.generation = int(summary["generation"])
    m.best_fitness, m.mean_fitness = float(summary["best"]), float(summary["mean"])
    m.best_fitness_so_far = float(best_so_far)
    m.gst = float(summary.get("gst") or 0.0)
    m.sst = float(summary.get("sst") or 0.0)
    m.recombinations_between = int(summary.get("inter") or 0)
    m.recombinations_within = int(summary.get("intra") or 0)
    m.evaluations = int(evaluations)
    m.elapsed = float(seconds)
    return m


def lifetime_result(env: str, seed: int, generation: int, result, b: int = 0, faults=None, team_index=None):
    """LifetimeResult of lifetime b of an EvalResult; faults (n,) steps without a valid command;
    team_index (default b): the lifetime's index among its generation's."""
    m = _msgs().LifetimeResult()
    m.env, m.seed, m.generation = str(env), int(seed), int(generation)
    m.team_index = int(b if team_index is None else team_index)
    n = result.switches.shape[1]
    m.robots = n
    m.fitness = float(result.fitness[b])
    m.placed = [int(v) for v in result.placed[b]]
    m.behaviour = [int(v) for v in result.behaviour[b].ravel()]
    m.switches = [int(v) for v in result.switches[b]]
    m.possible_switches = [int(result.possible_switches)] * n
    m.specialization = [float(v) for v in result.specialization()[b]]
    if faults is not None:
        m.faults = [int(v) for v in faults]
    return m


def json_string(data: dict):
    from std_msgs.msg import String

    return String(data=json.dumps(data, sort_keys=True))
