"""Controllers as compiled policies: sensors in, (action, outputs) out.

KIND_NETWORK: the evolved recurrent network (3.3.5), action = argmax of its outputs.
KIND_NETWORK_DROPPER, KIND_NETWORK_FETCHER: the network under the dropper's or the fetcher's
behaviour in the zone (_zone_reflex), probes of what that division of labour pays an evolved team.
KIND_HEURISTIC: the lesion study's hand-written controller (6.2): light and IR always on, it
heads straight for the closest free block in sensor range, grips any block it reaches and
carries it to the zone centre, where it retries placement every iteration; otherwise it
wanders in a straight line in a random direction, turning away from walls.
KIND_RANDOM: uniform random outputs each iteration.
KIND_SENSED: the same heuristic limited to what the network gets (I-18a): its own 16 sensor
inputs, its light setting and gripper width as they start (A), no positions. It heads for the
brightest light quadrant, else away from the nearest IR obstacle (a random turn within 60
degrees of straight away), else straight on; the
persistent gripper (I-9) takes what it reaches, and the carrying frame (I-13) brings it home.
KIND_DROPPER, KIND_FETCHER, KIND_WAITER: the reference strategies, the heuristic with the
division of labour of 5.1 and 6.1 written in. A dropper drops its block at once when the
assembly rule refused it (a carrier still holding its block inside the zone: settle tried to
place it there and failed) and wanders on out of the zone: it ignores free blocks inside the
zone, else it is the heuristic. A fetcher is a dropper that, inside the zone with nothing in
hand, first fetches the closest free block in the zone that may be placed now (the per-world
flags `wanted`, world/actuators.wanted_types). A waiter goes to the zone and idles there,
fetching as a fetcher does; teams mix waiters and droppers (the idle constructors of 6.1).
The heuristics express their choice as network-like outputs so the same actuators apply.
"""

from __future__ import annotations

import math

import numba

from gacc_ros.control.network import forward, forward_robot_minor
from gacc_ros.control.rng import uniform
from gacc_ros.jit import kernel
from gacc_ros.core.layout import (C_KERNEL, BSTATE, C_LIGHT_THR, C_TYPE_CHOICE, SETTING, C_MOVE_WORLD_FRAME, C_DMAX, C_GRIP_THR, C_HOMING, C_L, C_RANGE, C_REACH, C_SENSOR_WORLD_FRAME, C_ZONE_HI, C_ZONE_LO, CARRY, FREE, HEADING, HIDDEN, KIND, KIND_DROPPER, KIND_FETCHER, KIND_HEURISTIC,
                                   KIND_NETWORK, KIND_NETWORK_DROPPER, KIND_NETWORK_FETCHER, KIND_SENSED, KIND_WAITER,
                                   WANDER, X, Y)


@numba.njit(cache=True, inline="always")
def _argmax4(o, i):
    """The first of the highest of row i's four outputs (3.3.5)."""
    best = 0
    for k in range(1, 4):
        if o[i, k] > o[i, best]:
            best = k
    return best


@numba.njit(cache=True)
def _move_towards(dx, dy, dmax, out):
    """Outputs that move by (dx, dy) in the move frame, each axis capped at the network's reach of dmax / 2."""
    cap = 0.5 * dmax * 0.999
    s = max(abs(dx), abs(dy))
    if s > cap:
        dx *= cap / s
        dy *= cap / s
    out[0] = 0.5 + dx / dmax
    out[1] = 0.5 + dy / dmax
    out[2] = 0.0
    out[3] = 0.0


@numba.njit(cache=True)
def _move_world(rf, i, dx, dy, cfg, out):
    """_move_towards for a world-frame (dx, dy), turned into the robot's frame if moves use it (I-8)."""
    if cfg[C_MOVE_WORLD_FRAME] == 0.0:
        c, s = math.cos(rf[i, HEADING]), math.sin(rf[i, HEADING])
        dx, dy = c * dx + s * dy, -s * dx + c * dy
    _move_towards(dx, dy, cfg[C_DMAX], out)


@numba.njit(cache=True, inline="always")
def in_zone(x, y, cfg):
    """Inside the construction zone, edges included (where settle places)."""
    return cfg[C_ZONE_LO] <= x <= cfg[C_ZONE_HI] and cfg[C_ZONE_LO] <= y <= cfg[C_ZONE_HI]


@numba.njit(cache=True)
def _go_grip(i, k, rf, ri, bf, btype, cfg, out):
    """Towards block k, or, within reach, the action that grips it."""
    if math.hypot(bf[k, 0] - rf[i, X], bf[k, 1] - rf[i, Y]) <= cfg[C_REACH]:
        out[:] = 0.0
        if cfg[C_TYPE_CHOICE] > 0.0 and ri[i, SETTING] != btype[k] + 1:
            # one type choice (I-9a): a light action sets the type, the persistent gripper then grips
            out[3] = 0.5 * cfg[C_LIGHT_THR] if btype[k] == 0 else 1.0
            return 3
        out[2] = 0.5 * cfg[C_GRIP_THR] if btype[k] == 0 else 1.0  # half width for A, full for B
        return 2
    _move_world(rf, i, bf[k, 0] - rf[i, X], bf[k, 1] - rf[i, Y], cfg, out)
    return 0


@numba.njit(cache=True)
def _heuristic(i, rf, ri, bf, bi, btype, cfg, key, t, out, skip_zone=False):
    """skip_zone: free blocks inside the zone are not sought (the reference strategies)."""
    dmax = cfg[C_DMAX]
    x = rf[i, X]
    y = rf[i, Y]
    if ri[i, CARRY] >= 0:
        c = 0.5 * cfg[C_L]
        if cfg[C_HOMING] > 0.0:  # the carrying frame already points at the zone
            _move_towards(math.hypot(c - x, c - y), 0.0, dmax, out)
        else:
            _move_world(rf, i, c - x, c - y, cfg, out)
        return 0
    best = -1
    best_d = cfg[C_RANGE]
    for k in range(bf.shape[0]):
        if bi[k, BSTATE] == FREE and not (skip_zone and in_zone(bf[k, 0], bf[k, 1], cfg)):
            d = math.hypot(bf[k, 0] - x, bf[k, 1] - y)
            if d <= best_d:
                best, best_d = k, d
    if best >= 0:
        return _go_grip(i, best, rf, ri, bf, btype, cfg, out)
    a = rf[i, WANDER]
    step = 0.5 * dmax * 0.999
    nx = x + step * math.cos(a)
    ny = y + step * math.sin(a)
    margin = cfg[C_RANGE] * 0.5
    L = cfg[C_L]
    if nx < margin or ny < margin or nx > L - margin or ny > L - margin:
        # a new random heading pointing back into the arena
        a = math.atan2(0.5 * L - y, 0.5 * L - x) + (uniform(key, t * 7919 + i) - 0.5) * math.pi
        rf[i, WANDER] = a
    _move_world(rf, i, step * math.cos(a), step * math.sin(a), cfg, out)
    return 0


@numba.njit(cache=True)
def _sensed(i, rf, ri, inputs, cfg, key, t, out):
    dmax = cfg[C_DMAX]
    step = 0.5 * dmax * 0.999
    if ri[i, CARRY] >= 0:
        _move_towards(step, 0.0, dmax, out)  # +x of the carrying frame points at the zone (I-13)
        return 0
    light, ql, ir, qi = 0.0, 0, 0.0, 0
    for q in range(8):
        if inputs[i, 8 + q] > light:
            light, ql = inputs[i, 8 + q], q
        if inputs[i, q] > ir:
            ir, qi = inputs[i, q], q
    frame = 0.0 if cfg[C_SENSOR_WORLD_FRAME] > 0.0 else rf[i, HEADING]  # the quadrants' frame (I-5)
    if light > 0.0:
        a = frame + (ql + 0.5) * math.pi / 4
    elif ir > 0.5:
        # away from the obstacle, in a random direction within 60 degrees of straight away (6.2)
        a = frame + (qi + 0.5) * math.pi / 4 + math.pi + (uniform(key, t * 7919 + i) - 0.5) * math.pi / 1.5
    else:
        a = rf[i, HEADING]  # straight on
    _move_world(rf, i, step * math.cos(a), step * math.sin(a), cfg, out)
    return 0


@numba.njit(cache=True)
def _drop_refused(i, rf, ri, btype, cfg, out):
    """A carrier still holding its block inside the zone was refused (settle tries every carrier
    there): set out to the gripper action that drops it and return True. The other width
    releases it under both type readings (world/actuators.act)."""
    k = ri[i, CARRY]
    if k < 0 or not in_zone(rf[i, X], rf[i, Y], cfg):
        return False
    out[:] = 0.0
    out[2] = 1.0 if btype[k] == 0 else 0.5 * cfg[C_GRIP_THR]
    return True


@numba.njit(cache=True)
def _fetch_wanted(i, rf, ri, bf, bi, btype, cfg, out, wanted):
    """In the zone with nothing in hand: go for the closest free zone block that may be placed
    now (wanted) and return the action, or -1 where there is none."""
    if ri[i, CARRY] >= 0 or not in_zone(rf[i, X], rf[i, Y], cfg):
        return -1
    best = -1
    best_d = math.inf
    for q in range(bf.shape[0]):
        if bi[q, BSTATE] == FREE and wanted[btype[q]] != 0 and in_zone(bf[q, 0], bf[q, 1], cfg):
            d = math.hypot(bf[q, 0] - rf[i, X], bf[q, 1] - rf[i, Y])
            if d < best_d:
                best, best_d = q, d
    if best < 0:
        return -1
    return _go_grip(i, best, rf, ri, bf, btype, cfg, out)


@numba.njit(cache=True)
def _drop_or_fetch(i, rf, ri, bf, bi, btype, cfg, out, wanted, fetch):
    """The zone behaviour the reference strategies share: drop a refused block, else (with
    fetch) go for a zone block that may be placed now; the action, or -1 for neither."""
    if _drop_refused(i, rf, ri, btype, cfg, out):
        return 2
    if fetch:
        return _fetch_wanted(i, rf, ri, bf, bi, btype, cfg, out, wanted)
    return -1


@numba.njit(cache=True)
def _zone_reflex(i, rf, ri, bf, bi, btype, cfg, out, action, wanted, fetch):
    """The dropper's zone behaviour over a network's choice (KIND_NETWORK_DROPPER): drop a
    refused block; in the zone with nothing in hand, move as the network would, without its
    gripper or light action (a gripper closed by the drop stays closed, so the robot leaves
    without taking the block back). With fetch (KIND_NETWORK_FETCHER) the fetcher's: first
    take a zone block that may be placed now."""
    a = _drop_or_fetch(i, rf, ri, bf, bi, btype, cfg, out, wanted, fetch)
    if a >= 0:
        return a
    if action >= 2 and ri[i, CARRY] < 0 and in_zone(rf[i, X], rf[i, Y], cfg):
        out[2] = 0.0
        out[3] = 0.0
        return 0 if out[0] >= out[1] else 1
    return action


@numba.njit(cache=True)
def _reference(i, rf, ri, bf, bi, btype, cfg, key, t, out, wanted, fetch, wait):
    """The dropper (neither flag), the fetcher (fetch) and the waiter (fetch and wait); see
    the module docstring (5.1, 6.1)."""
    a = _drop_or_fetch(i, rf, ri, bf, bi, btype, cfg, out, wanted, fetch)
    if a >= 0:
        return a
    k = ri[i, CARRY]
    zone = in_zone(rf[i, X], rf[i, Y], cfg)
    c = 0.5 * cfg[C_L]
    if k < 0 and wait:
        if zone:
            _move_towards(0.0, 0.0, cfg[C_DMAX], out)  # idle
        else:
            _move_world(rf, i, c - rf[i, X], c - rf[i, Y], cfg, out)
        return 0
    # otherwise the heuristic, blind to the zone's free blocks: a robot in the zone with nothing
    # to fetch wanders on (its wander heading is straight) and so leaves it
    return _heuristic(i, rf, ri, bf, bi, btype, cfg, key, t, out, True)


@numba.njit(cache=True)
def decide(rf, ri, bf, bi, btype, cfg, weights, inputs, key, t, outputs, actions, wanted):
    """One world: fill outputs (n, 4) and actions (n,) from each robot's controller kind.
    wanted (2,): 1 where a block of that type may be placed now (world/actuators.wanted_types)."""
    n = rf.shape[0]
    lanes = cfg[C_KERNEL] > 1.0  # kernels 2 and 3: their logistic (network.sigmoid)
    for i in range(n):
        kind = ri[i, KIND]
        if kind == KIND_NETWORK or kind == KIND_NETWORK_DROPPER or kind == KIND_NETWORK_FETCHER:
            forward(weights, i, inputs, i, rf, i, HIDDEN, outputs, i, rf, i, HIDDEN, lanes)  # hidden state in place
            actions[i] = _argmax4(outputs, i)
            if kind != KIND_NETWORK:
                actions[i] = _zone_reflex(i, rf, ri, bf, bi, btype, cfg, outputs[i], actions[i], wanted,
                                          kind == KIND_NETWORK_FETCHER)
        elif kind == KIND_HEURISTIC:
            actions[i] = _heuristic(i, rf, ri, bf, bi, btype, cfg, key, t, outputs[i])
        elif kind == KIND_SENSED:
            actions[i] = _sensed(i, rf, ri, inputs, cfg, key, t, outputs[i])
        elif kind == KIND_DROPPER or kind == KIND_FETCHER or kind == KIND_WAITER:
            actions[i] = _reference(i, rf, ri, bf, bi, btype, cfg, key, t, outputs[i], wanted, kind != KIND_DROPPER,
                                    kind == KIND_WAITER)
        else:
            for k in range(4):
                outputs[i, k] = uniform(key, (t * n + i) * 4 + k)
            actions[i] = _argmax4(outputs, i)


@numba.njit(cache=True)
def all_networks(ri):
    """True if every robot of one world runs the evolved network (decide_networks applies)."""
    for i in range(ri.shape[0]):
        if ri[i, KIND] != KIND_NETWORK:
            return False
    return True


@kernel
def decide_lanes(weights_t, xin, hid, out, actions, lanes=False):
    """decide() for a world whose robots are all networks, with the network run across robots
    (network.forward_robot_minor), in its layout: xin (20, n) holds the sensor inputs in rows
    0..15 (the sensing writes them there through xin.T) and the hidden state in rows 16..19,
    which it updates (the caller keeps rf HIDDEN, see hidden_lanes); the outputs are left in
    out (4, n). The same outputs, actions and hidden state as decide, bit for bit.

    weights_t (24, 4, n) robot-minor (network.robot_minor); hid (4, n) is scratch; lanes:
    kernel 2's logistic (network.sigmoid).
    """
    n = xin.shape[1]
    forward_robot_minor(weights_t, xin, hid, out, lanes)
    for k in range(4):
        for r in range(n):
            xin[16 + k, r] = hid[k, r]
    outputs = out.T
    for r in range(n):
        actions[r] = _argmax4(outputs, r)


@kernel
def hidden_lanes(rf, xin, to_lanes):
    """The hidden state between rf HIDDEN (decide's place for it) and xin's rows 16..19
    (decide_lanes'): into the lanes if to_lanes, else back into rf."""
    for k in range(4):
        for r in range(rf.shape[0]):
            if to_lanes:
                xin[16 + k, r] = rf[r, HIDDEN + k]
            else:
                rf[r, HIDDEN + k] = xin[16 + k, r]


@kernel
def decide_networks(rf, weights_t, inputs, outputs, actions, xin, hid, out, lanes=False):
    """decide_lanes with inputs (n, 16) and outputs (n, 4) in decide's layout; xin (20, n),
    hid (4, n), out (4, n) are scratch arrays."""
    n = rf.shape[0]
    for r in range(n):
        for q in range(16):
            xin[q, r] = inputs[r, q]
    hidden_lanes(rf, xin, True)
    decide_lanes(weights_t, xin, hid, out, actions, lanes)
    hidden_lanes(rf, xin, False)
    for r in range(n):
        for k in range(4):
            outputs[r, k] = out[k, r]
