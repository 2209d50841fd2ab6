"""One recorded epoch (a `Recording` of the batch world) -> CDR bytes per topic, in batches.

The same messages, byte for byte, as building each with gacc_ros.interface.messages and
io.markers and serializing it with rclpy (tests/test_cdr.py checks this), without a Python
message per sample: every topic is encoded with interface.cdr from the recording's arrays.
World states and markers change shape when blocks are picked up or placed; their steps are
grouped by shape. A world state's structures come from the one builder of one sample of its
group; the markers are drawn from the arrays by the scene description (io/drawing.py).
"""

from __future__ import annotations

import numpy as np

from gacc_ros.core import layout as F
from gacc_ros.interface import cdr, messages, tf, wire
from gacc_ros.io import drawing as D
from gacc_ros.io import markers


def clock(seconds: np.ndarray) -> list[bytes]:
    """rosgraph_msgs/Clock at each time (T,) [s]."""
    return messages_of(clock_groups(seconds), len(seconds))


def clock_groups(seconds: np.ndarray) -> list:
    """`clock` as groups (one: every step)."""
    sec, nsec = messages.stamps(seconds)
    return [(np.arange(len(seconds)), wire.layout("rosgraph_msgs/msg/Clock").encode(
        {"clock.sec": sec[:, None], "clock.nanosec": nsec[:, None]}, len(seconds)))]


def messages_of(groups: list, T: int) -> list[bytes]:
    """The messages of groups ((steps, (G, size) uint8) each) as one bytes object per step."""
    out: list = [None] * T
    for steps, buf in groups:
        for t, data in zip(steps.tolist(), cdr.split(buf)):
            out[t] = data
    return out


def interleave(columns: list, T: int) -> tuple[bytes, np.ndarray]:
    """Per step, the message of each column after the one before, as one payload (bag order):
    columns each a list of (steps, (G, size) uint8) groups; a step a column has no group for
    holds nothing of it. Returns (payload, (T, columns) int64 sizes)."""
    sizes = np.zeros((T, len(columns)), np.int64)
    pieces = [b""] * (T * len(columns))  # in bag order: step-major, then column
    for c, groups in enumerate(columns):
        for steps, rows in groups:
            size = rows.shape[1]
            sizes[steps, c] = size
            flat = memoryview(np.ascontiguousarray(rows)).cast("B")
            for j, at in enumerate((steps * len(columns) + c).tolist()):
                pieces[at] = flat[j * size:(j + 1) * size]
    return b"".join(pieces), sizes  # one copy, no zeroed buffer filled row by row


def _per_robot_step(fields: dict, I: int, n: int) -> dict:
    """Field values broadcast over steps and robots ((I, n, k) or less) as (I * n, k), step-major."""
    out = {}
    for path, v in fields.items():
        v = np.asarray(v)
        v = v if v.ndim == 3 else v[..., None]
        out[path] = np.broadcast_to(v, (I, n, v.shape[-1])).reshape(I * n, -1)
    return out


def _sensor_values(rec, b: int, btype: np.ndarray) -> dict:
    I, n = rec.actions.shape[1:3]
    carry = rec.carrying[b, :I]
    return _per_robot_step(messages.sensors_fields(  # a Recording keeps no gripper width
        np.arange(I)[:, None], np.arange(n)[None, :], rec.inputs[b], rec.setting[b, :I], 0, carry,
        messages.carried_types(carry, btype)), I, n)


def _command_values(rec, b: int) -> dict:
    I, n = rec.actions.shape[1:3]
    return _per_robot_step(messages.command_fields(np.arange(I)[:, None], np.arange(n)[None, :], rec.outputs[b],
                                                   rec.actions[b]), I, n)


def robot_steps(rec, b: int, btype: np.ndarray, seconds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each step's sensors and commands of robots 0..n-1 in bag order (robot 0's RobotSensors,
    its MotorCommand, robot 1's, ...): ((I, m) uint8, the (2n,) message sizes of a row). The
    sensors with gripper 0 (a Recording keeps no gripper width), step t
    stamped seconds[t]; each command with the header of the sensors it answers."""
    I, n = rec.actions.shape[1:3]
    sensed = wire.SensorsWire().encode_steps(_sensor_values(rec, b, btype), I, n, seconds)
    commanded = wire.CommandWire().encode_steps(_command_values(rec, b), I, n, seconds)
    rows, sizes = [], []
    for (_, s), (_, c) in zip(sensed, commanded):
        rows.append(np.concatenate([s, c], axis=2).reshape(I, -1))
        sizes += [s.shape[2], c.shape[2]] * s.shape[1]
    return np.concatenate(rows, axis=1), np.array(sizes, np.int64)


def _groups(keys: np.ndarray):
    """Steps grouped by equal rows of keys (T, m): (representative step, steps) per group. Rows
    change only at a few steps, so runs of equal rows are found first and only those compared."""
    keys = np.ascontiguousarray(keys)
    starts = np.concatenate([[0], np.flatnonzero((keys[1:] != keys[:-1]).any(axis=1)) + 1])
    found: dict = {}
    run_group = np.array([found.setdefault(keys[t].tobytes(), len(found)) for t in starts.tolist()], np.int64)
    group = np.repeat(run_group, np.diff(np.append(starts, len(keys))))
    order = np.argsort(group, kind="stable")
    for steps in np.split(order, np.flatnonzero(np.diff(group[order])) + 1):
        yield int(steps[0]), steps


def _merge(values: dict, extra: dict, prefix: str) -> None:
    for path, v in extra.items():
        values.setdefault(prefix + path, []).extend(v)


def world_states(rec, b: int, btype: np.ndarray, env: str, seed: int, epoch: int, dt: float,
                 iterations: int, seconds: np.ndarray) -> list[bytes]:
    """WorldState after each of the I+1 steps, as messages.recorded_world_state; seconds (I+1,) the stamps."""
    return messages_of(world_state_groups(rec, b, btype, env, seed, epoch, dt, iterations, seconds), len(seconds))


def world_state_groups(rec, b: int, btype: np.ndarray, env: str, seed: int, epoch: int, dt: float,
                       iterations: int, seconds: np.ndarray) -> list:
    """`world_states` as groups of steps of one shape: (steps, (G, size) uint8) each."""
    T, n, Q = rec.pose.shape[1], rec.pose.shape[2], rec.blocks.shape[2]
    blocks = rec.blocks[b]
    placed_at = blocks[:, :, 2] == F.PLACED  # (T, Q)
    first = np.where(placed_at.any(axis=0), placed_at.argmax(axis=0), T)
    shown = first[None, :] <= np.arange(T)[:, None]  # placed by step t: in a structure
    keys = np.concatenate([shown, np.where(shown, blocks[:, :, 3].astype(int), 0)], axis=1)
    sec, nsec = messages.stamps(seconds)
    actions = np.zeros((T, n), np.int64)
    outputs = np.zeros((T, n, 4))
    actions[1:], outputs[1:] = rec.actions[b], rec.outputs[b]
    t_all = np.arange(T)
    per_step = messages.world_state_fields(t_all[:, None], rec.pose[b], rec.setting[b], rec.carrying[b], blocks, btype,
                                           rec.placed[b][:, None].astype(float), actions, outputs)
    per_step.update({"header.stamp.sec": sec[:, None], "header.stamp.nanosec": nsec[:, None],
                     "done": (t_all >= iterations)[:, None]})
    fixed = {"header.frame_id": tf.WORLD, "env": str(env), "seed": int(seed), "epoch": int(epoch),
             "iterations": int(iterations)}
    out = []
    for t, steps in _groups(keys):
        structures = messages.recorded_structures(rec, b, t, btype)
        values = dict(fixed)
        for s in structures:
            _merge(values, cdr.values_of(s), "structures.")
        layout = wire.layout("gacc_msgs/msg/WorldState", {"header": {"frame_id": len(tf.WORLD)},
                                                         "env": len(str(env).encode()), "robots": n, "blocks": Q,
                                                         "structures": [cdr.shape_of(s) for s in structures]})
        values.update({k: np.asarray(v)[steps].reshape(len(steps), -1) for k, v in per_step.items()})
        out.append((steps, layout.encode(values, len(steps))))
    return out


def marker_arrays(rec, b: int, btype: np.ndarray, cfg: np.ndarray, seconds: np.ndarray,
                  block_size: float = 0.01) -> list[bytes]:
    """MarkerArray after each of the I+1 steps, as markers.build(markers.state_at(...)) draws it."""
    return messages_of(marker_groups(rec, b, btype, cfg, seconds, block_size), len(seconds))


def marker_groups(rec, b: int, btype: np.ndarray, cfg: np.ndarray, seconds: np.ndarray,
                  block_size: float = 0.01) -> list:
    """`marker_arrays` as groups of steps of one shape (the scene's element counts): (steps,
    (G, size) uint8) each, drawn by io/drawing.py's `draw` and laid out by markers.array_fields."""
    g = D.Geometry.of_cfg(cfg, block_size)
    blocks, pose, carry = rec.blocks[b], rec.pose[b], rec.carrying[b]
    keys = D.counts(carry, blocks[:, :, 2].astype(np.int64), btype)
    sec, nsec = messages.stamps(seconds)
    out = []
    for _, steps in _groups(keys):
        drawn = D.draw(g, pose[steps], carry[steps], blocks[steps, :, :3], btype)
        shape, values = markers.array_fields(g, drawn, sec[steps], nsec[steps])
        out.append((steps, wire.layout("visualization_msgs/msg/MarkerArray", shape).encode(values, len(steps))))
    return out
