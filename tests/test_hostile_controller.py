"""A hostile process against a real world node (real rclpy, DDS on loopback, this session's
domain): the world's command intake is its boundary (docs/limits.md).

- 30 malformed MotorCommand payloads (10 kinds, 3 each) on a robot's raw topic all reach the
  world and are all refused, and the log names the sender once, not 30 times;
- a controller process that answers the sensors with finite but absurd commands (outputs of
  1e308 and -1e308, outside [0, 1], an action that is not the argmax) moves no robot: each
  such robot stays where the epoch put it, inside the arena, while a robot sent sane commands
  moves; the world names each offender once per kind of fault.
"""

from __future__ import annotations

import struct
import sys
from pathlib import Path

import numpy as np
import pytest

from gacc_ros import params as P
from test_graph import Proc, node_cmd, spin_until, write_params

pytestmark = [pytest.mark.slow, pytest.mark.ros, pytest.mark.usefixtures("compiled_kernels")]

HERE = Path(__file__).resolve().parent
STEPS = 30


def malformed(robot: int) -> dict[str, bytes]:
    """Ten kinds of MotorCommand payloads for `robot` that the world must refuse. Each is a whole
    number of 4-byte words: Fast DDS drops a serialized payload of another length between
    processes before any subscriber sees it (83 bytes never arrived; 80 do)."""
    from rclpy.serialization import serialize_message

    from tests.generated_msgs import command_msg

    good = serialize_message(command_msg(0, robot, [0.9, 0.1, 0.1, 0.1], 0))
    five = serialize_message(command_msg(0, robot, [0.9, 0.1, 0.1, 0.1, 0.1], 0))
    outputs_len = len(good) - 4 * 8 - 4  # the outputs sequence's length field

    def put(fmt: str, at: int, value: int) -> bytes:
        b = bytearray(good)
        struct.pack_into(fmt, b, at, value)
        return bytes(b)

    noise = np.random.default_rng(1).integers(0, 256, 96, dtype=np.uint8).tobytes()
    return {"header only": good[:4], "truncated": good[:40], "64 trailing bytes": good + bytes(64),
            "frame_id length": put("<I", 12, 2**32 - 16), "outputs length": put("<I", outputs_len, 2**31),
            "noise": good[:4] + noise, "action 200": put("<B", outputs_len - 4, 200),
            "5 outputs, 64 trailing bytes": five + bytes(64), "encapsulation": b"\x00\x99" + good[2:],
            "four bytes short": good[:-4]}


def test_hostile_commands_never_move_a_robot(tmp_path, ros_workspace, ros_subprocess_env):
    import rclpy
    from gacc_msgs.msg import MotorCommand, WorldState
    from rclpy.duration import Duration
    from gacc_msgs.srv import ResetEpoch

    from gacc_ros.interface import topics as C

    params = write_params(tmp_path / "graph.yaml", iterations=STEPS, timeout=0.05, controllers=(),
                          world={"start_timeout": 3.0})
    world = Proc(node_cmd("world_node", "world_node", params), ros_subprocess_env)
    hostile = None
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    states: list = []
    try:
        node = rclpy.create_node("malformed_sender", context=ctx)
        raw = node.create_publisher(MotorCommand, C.command_topic(2), C.commands_qos())
        node.create_subscription(WorldState, C.STATE, states.append, C.state_qos())
        reset = node.create_client(ResetEpoch, C.RESET_SERVICE)
        ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
        ex.add_node(node)

        def spin(until, timeout):
            return spin_until(ex, until, timeout)

        def run_epoch(epoch: int) -> None:
            future = reset.call_async(ResetEpoch.Request(env="1", seed=5, epoch=epoch))
            assert spin(future.done, 30) and future.result().success, world.text()[-2000:]
            assert world.wait_for(f"epoch {epoch} of seed 5 done", 60), world.text()[-3000:]

        assert spin(lambda: raw.get_subscription_count() > 0 and reset.service_is_ready(), 30), world.text()[-2000:]
        for _ in range(3):  # three bursts of the ten kinds: each fits the topic's history depth (10) whole
            for data in malformed(2).values():
                raw.publish(data)
            assert raw.wait_for_all_acked(Duration(seconds=30)), "the world did not take the commands"
            spin(lambda: False, 0.5)  # its callbacks take them before the next burst, however busy the machine
        run_epoch(0)  # no controller: the world starts after start_timeout; its summary counts the refusals
        assert "30 refused commands" in world.text(), world.text()[-3000:]
        lines = [line for line in world.text().splitlines() if "refused motor command" in line]
        # bytes, and action 200; the sender is named once the world has discovered its node (it may lag a message)
        assert len(lines) == 2 and all("robot 2:" in line and "/robot_2/motor_cmd" in line for line in lines), lines

        node.destroy_publisher(raw)
        hostile = Proc([sys.executable, str(HERE / "hostile_controller.py"), "3"], ros_subprocess_env)
        first = len(states)
        run_epoch(1)
        assert spin(lambda: any(s.done and s.epoch == 1 for s in states[first:]), 15)
    finally:
        rclpy.shutdown(context=ctx)
        codes = (world.stop(), hostile.stop() if hostile else None)
    text = world.text()
    epoch = [s for s in states if s.epoch == 1]
    assert epoch[-1].step == STEPS and codes[0] == 0, (codes, text[-2000:])
    pose = np.array([[(r.pose.x, r.pose.y, r.pose.theta) for r in s.robots] for s in epoch])
    arena = P.defaults()["arena_size"]
    assert np.isfinite(pose).all() and (pose[:, :, :2] >= 0).all() and (pose[:, :, :2] <= arena).all()
    assert (pose[:, :2] == pose[0, :2]).all()  # robots 0 and 1: every command refused, never moved
    assert np.abs(pose[-1, 2, :2] - pose[0, 2, :2]).max() > 0.01  # robot 2's sane commands were obeyed
    named = [line for line in text.splitlines() if "refused motor command" in line and "robot 2:" not in line]
    assert len(named) == 2, named  # robot 0 (outside [0, 1]) and robot 1 (not the argmax), once each
    assert any("robot 0:" in line and "not all in [0, 1]" in line for line in named)
    assert any("robot 1:" in line and "not the argmax" in line for line in named)
    counted = int(text.split(f"epoch 1 of seed 5 done")[1].split(" refused commands")[0].rsplit(" ", 1)[1])
    assert 30 < counted <= 30 + 2 * STEPS, counted  # every refusal counted, whenever the last ones arrived
