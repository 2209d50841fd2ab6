"""Faults in the ROS 2 graph (real processes, real DDS on loopback, this session's domain):

- the controller refuses a RobotSensors message with a NaN or infinite reading, or for a step
  it has answered already, logs it, sends no command, and its hidden state stays clean: the
  next good step's command equals the network's output computed without the bad message;
- a manager whose world is killed mid-run says so and exits within seconds, not 600;
- `gacc graph` names the node that died, whichever it is, and how.
"""

from __future__ import annotations

import os
import signal
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from gacc_ros.control.network import robot_step
from gacc_ros.io import weights as wio
from test_graph import Proc, node_cmd, spin_until, write_params

pytestmark = [pytest.mark.slow, pytest.mark.ros, pytest.mark.usefixtures("compiled_kernels")]


def _children(pid: int) -> dict[str, int]:
    """Node module name -> pid of the direct children of `pid`."""
    out = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            ppid = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            cmd = (entry / "cmdline").read_bytes().split(b"\0")
        except (OSError, IndexError, ValueError):
            continue
        if ppid == pid:
            for arg in cmd:
                if arg.startswith(b"gacc_ros.nodes."):
                    out[arg.decode().rsplit(".", 1)[1]] = int(entry.name)
    return out


def test_controller_refuses_nan_and_stale_sensors(tmp_path, ros_workspace, ros_subprocess_env):
    import rclpy
    from gacc_msgs.msg import MotorCommand, RobotSensors

    from gacc_ros.interface import topics as C

    w = np.random.default_rng(4).uniform(-1, 1, (1, 4, 24))
    team = wio.save_team(tmp_path / "team.json", w, {"method": "cone", "env": "1", "generation": 0, "seed": 0,
                                                     "fitness": 0.0})
    params = tmp_path / "graph.yaml"
    params.write_text(yaml.safe_dump({"controller_0": {"ros__parameters": {"robot_ids": [0], "weights_file": str(team)}}}))
    ctrl = Proc(node_cmd("controller_node", "controller_0", params), ros_subprocess_env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    got: list = []
    try:
        node = rclpy.create_node("fake_world", context=ctx)
        pub = node.create_publisher(RobotSensors, C.sensors_topic(0), C.sensors_qos())
        node.create_subscription(MotorCommand, C.command_topic(0), got.append, C.commands_qos())
        ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
        ex.add_node(node)

        def spin(until, timeout):
            return spin_until(ex, until, timeout)

        assert spin(lambda: pub.get_subscription_count() > 0 and node.count_publishers(C.command_topic(0)) > 0, 30), \
            ctrl.text()[-2000:]
        rng = np.random.default_rng(5)
        r0, r1 = rng.uniform(0, 1, 16), rng.uniform(0, 1, 16)

        def send(step, readings):
            pub.publish(RobotSensors(step=step, robot_id=0, ir=readings[:8].tolist(), light=readings[8:].tolist(),
                                     carried_block=-1))

        send(0, r0)
        assert spin(lambda: len(got) == 1, 15), ctrl.text()[-2000:]
        poisoned = r1.copy()
        poisoned[2] = np.nan
        send(1, poisoned)
        assert ctrl.wait_for("refused sensors: step 1: input SI-2 is nan", 15), ctrl.text()[-2000:]
        infinite = r1.copy()
        infinite[9] = np.inf
        send(1, infinite)
        assert ctrl.wait_for("input SI-9 is inf", 15), ctrl.text()[-2000:]
        pub.publish(b"\x00\x01\x00\x00" + bytes(7))  # raw bytes that are no RobotSensors: refused, node lives on
        assert ctrl.wait_for("bytes that are no RobotSensors", 15), ctrl.text()[-2000:]
        send(1, r1)
        assert spin(lambda: len(got) == 2, 15), ctrl.text()[-2000:]
        send(1, r0)  # the same step again: stale
        assert ctrl.wait_for("step 1 is stale or out of order", 15), ctrl.text()[-2000:]
        send(0, r1)  # a new epoch is always taken
        assert spin(lambda: len(got) == 3, 15), ctrl.text()[-2000:]
        spin(lambda: False, 0.3)  # no command may follow a refused message
    finally:
        rclpy.shutdown(context=ctx)
        code = ctrl.stop()
    out0, h1, out1, h2, out_new = (np.empty(4) for _ in range(5))
    robot_step(w[0], r0, np.zeros(4), out0, h1)
    robot_step(w[0], r1, h1, out1, h2)  # as if the NaN, inf and stale messages never came
    robot_step(w[0], r1, np.zeros(4), out_new, np.empty(4))
    assert [(m.step, np.array_equal(m.outputs, o)) for m, o in zip(got, (out0, out1, out_new))] == \
        [(0, True), (1, True), (0, True)]
    assert len(got) == 3 and code == 0


def test_manager_says_so_when_its_world_is_killed(tmp_path, ros_workspace, ros_subprocess_env):
    params = write_params(tmp_path / "graph.yaml", iterations=3000, timeout=0.05, controllers=((0, 1, 2),),
                          manager={"generations": 5, "world_timeout": 2.0})
    env = ros_subprocess_env
    world = Proc(node_cmd("world_node", "world_node", params), env)
    ctrl = Proc(node_cmd("controller_node", "controller_0", params), env)
    manager = Proc(node_cmd("evolution_manager", "evolution_manager", params), env)
    try:
        assert world.wait_for("done:", 60), world.text()[-2000:]  # an epoch ran
        assert _clock_ticks(env, 30), "the world did not step on after its first epoch"  # the next is under way
        world.p.kill()
        manager.p.wait(timeout=60)  # world_timeout is 2 s: a manager that never notices fails here
    finally:
        manager.stop()
        ctrl.stop()
        world.stop()
    text = manager.text()
    assert manager.p.returncode == 2, text[-2000:]
    assert "evolution_manager: error:" in text and "world" in text.split("evolution_manager: error:")[1], text[-2000:]


def _clock_ticks(env: dict, timeout: float) -> bool:
    """Whether a /clock message arrives within `timeout` (the world is stepping)."""
    import rclpy
    from rosgraph_msgs.msg import Clock

    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(env["ROS_DOMAIN_ID"]))
    try:
        node = rclpy.create_node("test_clock_watch", context=ctx)
        got = []
        node.create_subscription(Clock, "/clock", got.append, 10)
        executor = rclpy.executors.SingleThreadedExecutor(context=ctx)
        executor.add_node(node)
        deadline = time.monotonic() + timeout
        while not got and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        return bool(got)
    finally:
        rclpy.shutdown(context=ctx)


@pytest.mark.parametrize("victim", ["evolution_manager", "world_node"])
def test_gacc_graph_names_the_node_that_died(tmp_path, ros_workspace, ros_subprocess_env, victim):
    params = write_params(tmp_path / "graph.yaml", iterations=3000, timeout=0.05, controllers=((0, 1, 2),),
                          manager={"generations": 50})
    graph = Proc([sys.executable, "-m", "gacc_ros.cli", "graph", "--params", str(params), "--grace", "3"],
                 ros_subprocess_env)  # the nodes write to its stderr too
    try:
        deadline = time.monotonic() + 60
        kids = {}
        while len(kids) < 3 and time.monotonic() < deadline and graph.p.poll() is None:
            kids = _children(graph.p.pid)
            time.sleep(0.1)
        assert set(kids) == {"world_node", "controller_node", "evolution_manager"}, kids
        assert graph.wait_for("done:", 60), graph.text()[-2000:]  # the nodes are up: an epoch of the run ran
        os.kill(kids[victim], signal.SIGKILL)
        graph.p.wait(timeout=60)
        graph.t.join(timeout=10)
        err = graph.text()
    finally:
        if graph.p.poll() is None:
            graph.p.kill()
            graph.p.wait()
    assert graph.p.returncode == 1, err[-2000:]
    assert f"gacc graph: {victim} was killed by SIGKILL" in err, err[-2000:]
