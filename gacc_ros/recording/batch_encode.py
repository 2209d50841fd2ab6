"""One recorded epoch (a `Recording` of the batch world) -> CDR bytes per topic, in batches.

The same messages, byte for byte, as building each with gacc_ros.interface.messages and
io.markers and serializing it with rclpy (tests/test_cdr.py checks this), without a Python
message per sample: every topic is encoded with interface.cdr from the recording's arrays.
World states and markers change shape when blocks are picked up or placed; their steps are
grouped by shape, and the parts that stay the same within a group (structures, marker
namespaces, ...) come from the one builder of one sample of the group.
"""

from __future__ import annotations

import math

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


def interleave(columns: list, T: int) -> tuple[np.ndarray, np.ndarray]:
    """Per step, the message of each column after the one before, as one payload (bag order):
    columns each a list of (steps, (G, size) uint8) groups; a step a column has no group for
    holds nothing of it. Returns (payload uint8, (T, columns) int64 sizes)."""
    sizes = np.zeros((T, len(columns)), np.int64)
    for c, groups in enumerate(columns):
        for steps, rows in groups:
            sizes[steps, c] = rows.shape[1]
    starts = np.cumsum(sizes.reshape(-1)).reshape(sizes.shape) - sizes
    payload = np.empty(int(sizes.sum()), np.uint8)
    for c, groups in enumerate(columns):
        for steps, rows in groups:  # a slice copy a message: a few thousand an epoch
            size = rows.shape[1]
            for at, row in zip(starts[steps, c].tolist(), rows):
                payload[at:at + size] = row
    return payload, sizes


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


def _first(mask: np.ndarray, count: int) -> np.ndarray:
    """Per row of mask (G, m), the indices of its first `count` True entries, in order."""
    return np.argsort(~mask, axis=1, kind="stable")[:, :count]


def marker_arrays(rec, b: int, btype: np.ndarray, cfg: np.ndarray, seconds: np.ndarray,
                  block_size: float = 0.01) -> list[bytes]:
    """MarkerArray after each of the I+1 steps, as markers.build(markers.state_at(...)) draws it."""
    return messages_of(marker_groups(rec, b, btype, cfg, seconds, block_size), len(seconds))


def marker_groups(rec, b: int, btype: np.ndarray, cfg: np.ndarray, seconds: np.ndarray,
                  block_size: float = 0.01) -> list:
    """`marker_arrays` as groups of steps of one shape: (steps, (G, size) uint8) each."""
    T, n = rec.pose.shape[1], rec.pose.shape[2]
    blocks, pose, carry = rec.blocks[b], rec.pose[b], rec.carrying[b]
    state = blocks[:, :, 2].astype(np.int64)
    free_a = (state == F.FREE) & (btype == 0)
    free_b = (state == F.FREE) & (btype == 1)
    placed = state == F.PLACED
    holding = carry >= 0
    keys = np.stack([free_a.sum(1), free_b.sum(1), holding.sum(1), placed.sum(1)], axis=1)
    sec, nsec = messages.stamps(seconds)
    R = cfg[F.C_R]
    heading = pose[:, :, 2].ravel().tolist()
    cos = np.fromiter(map(math.cos, heading), float, T * n).reshape(T, n)  # math, as build
    sin = np.fromiter(map(math.sin, heading), float, T * n).reshape(T, n)
    rgba = np.array([D.COLOR_A, D.COLOR_B])
    out = []
    for t, steps in _groups(keys):
        ref = markers.build(markers.state_at(rec, b, t, btype), 0, cfg, messages.time(0.0), block_size=block_size)
        layout = wire.layout("visualization_msgs/msg/MarkerArray", cdr.shape_of(ref))
        values = {k: np.asarray(v) for k, v in cdr.values_of(ref).items()}
        G = len(steps)
        n_markers = len(ref.markers)
        values["markers.header.stamp.sec"] = np.repeat(sec[steps, None], n_markers, 1)
        values["markers.header.stamp.nanosec"] = np.repeat(nsec[steps, None], n_markers, 1)
        x, y, h_cos, h_sin = pose[steps, :, 0], pose[steps, :, 1], cos[steps], sin[steps]
        z = lambda v, like: np.full(like.shape, float(v))  # noqa: E731
        ia, ib = (_first(m[steps], int(keys[t, j])) for j, m in enumerate((free_a, free_b)))
        ic = _first(holding[steps], int(keys[t, 2]))
        ip = _first(placed[steps], int(keys[t, 3]))
        rows = np.arange(G)[:, None]
        bx, by = blocks[steps, :, 0], blocks[steps, :, 1]
        hx = x + D.HEADING_LENGTH * R * h_cos
        hy = y + D.HEADING_LENGTH * R * h_sin
        head = [np.stack(pair, axis=2).reshape(G, -1) for pair in ((x, hx), (y, hy))]
        cx, cy = x[rows, ic], y[rows, ic]
        bz = D.block_z(block_size)
        points = [  # (x, y, z) per marker, in build's order: arena, zone, blocks_a, blocks_b, robots, ...
            None, (bx[rows, ia], by[rows, ia], bz), (bx[rows, ib], by[rows, ib], bz), (x, y, D.ROBOT_Z),
            (head[0], head[1], D.HEADING_Z), (cx, cy, D.CARRIED_Z), (bx[rows, ip], by[rows, ip], bz)]
        arena = values["markers.points.x"][:5]
        for axis, k in (("x", 0), ("y", 1), ("z", 2)):
            parts = [np.broadcast_to(values[f"markers.points.{axis}"][:5], (G, len(arena)))]
            for p in points[1:]:
                parts.append(p[k] if k < 2 else z(p[2], p[0]))
            values[f"markers.points.{axis}"] = np.concatenate(parts, axis=1)
        carried_type = btype[np.maximum(carry[steps][rows, ic], 0)]
        placed_type = btype[ip]
        kind = np.concatenate([carried_type, placed_type], axis=1)
        robot_colors = values["markers.colors.r"][:n]
        for c, name in enumerate("rgba"):
            values[f"markers.colors.{name}"] = np.concatenate(
                [np.broadcast_to(values[f"markers.colors.{name}"][:n], (G, len(robot_colors))), rgba[kind, c]], axis=1)
        out.append((steps, layout.encode(values, G)))
    return out
