"""world_node as a ROS 2 user runs it: under a namespace (two graphs in one domain),
with use_sim_time, with rclpy's standard parameters, and with live parameter changes.

Two free-running worlds, /teamA (use_sim_time, its /clock remapped into the namespace) and
/teamB (standard parameters on the command line), in this session's domain.
"""

from __future__ import annotations

import sys
import time

import pytest
import rclpy
import yaml
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter, parameter_value_to_python

from tests.test_graph import Proc

pytestmark = [pytest.mark.slow, pytest.mark.ros, pytest.mark.usefixtures("compiled_kernels")]

SEEDS = {"teamA": 11, "teamB": 22}
EXTRA = {"teamA": ["-p", "use_sim_time:=true", "-r", "/clock:=/teamA/clock"],
         "teamB": ["-p", "start_type_description_service:=false",
                   "-p", "qos_overrides./teamB/world/state.publisher.depth:=100"]}


@pytest.fixture(scope="module")
def worlds(tmp_path_factory, ros_workspace, ros_subprocess_env):
    tmp = tmp_path_factory.mktemp("worlds")
    procs = {}
    for ns, seed in SEEDS.items():
        params = tmp / f"{ns}.yaml"
        params.write_text(yaml.safe_dump({"/**": {"ros__parameters": {
            "env": "1", "robots": 3, "iterations": 100000, "seed": seed, "mode": "free", "rate_hz": 50.0,
            "autostart": True, "start_timeout": 0.0, "state_every": 1, "markers_every": 0}}}))
        cmd = [sys.executable, "-m", "gacc_ros.nodes.world_node", "--ros-args", "--params-file", str(params),
               "-r", f"__ns:=/{ns}", *EXTRA[ns]]
        procs[ns] = Proc(cmd, ros_subprocess_env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node("package_probe", context=ctx)
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    yield node, ex, procs
    ex.shutdown()
    node.destroy_node()
    rclpy.shutdown(context=ctx)
    for proc in procs.values():
        proc.stop()


def spin(ex, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        ex.spin_once(timeout_sec=0.02)


def logs(procs):
    return "".join(proc.text()[-1500:] for proc in procs.values())


def test_two_namespaced_worlds_step_apart_and_sim_time_world_steps(worlds):
    from gacc_msgs.msg import WorldState
    from rosgraph_msgs.msg import Clock

    node, ex, procs = worlds
    got = {name: [] for name in ("/teamA/world/state", "/teamB/world/state", "/world/state",
                                 "/teamA/clock", "/teamB/clock", "/clock")}
    for name in got:
        kind = Clock if name.endswith("clock") else WorldState
        node.create_subscription(kind, name, lambda m, name=name: got[name].append(m), 100)
    end = time.monotonic() + 120  # the first steps wait for numba's compile
    while time.monotonic() < end and not all(got[f"/{ns}/world/state"] and got[f"/{ns}/world/state"][-1].step > 5
                                             for ns in SEEDS):
        spin(ex, 0.2)
    for name in got:
        got[name].clear()
    spin(ex, 3.0)
    assert all(proc.p.poll() is None for proc in procs.values()), logs(procs)
    for ns, seed in SEEDS.items():
        states = got[f"/{ns}/world/state"]
        assert len(states) >= 20, logs(procs)  # ~50 steps/s each
        assert {m.seed for m in states} == {seed}  # no state of the other team
        steps = [m.step for m in states]
        assert steps == sorted(steps) and steps[-1] > steps[0]
    assert got["/world/state"] == [] and got["/clock"] == []  # nothing in the default namespace
    # the use_sim_time world steps (its timer is on the steady clock, not on its own /clock)
    clock = [m.clock.sec + 1e-9 * m.clock.nanosec for m in got["/teamA/clock"]]
    assert len(clock) >= 20 and clock == sorted(clock) and clock[-1] > clock[0]


def set_params(node, ex, target, params):
    from rcl_interfaces.srv import SetParameters

    client = node.create_client(SetParameters, f"{target}/set_parameters")
    assert client.wait_for_service(timeout_sec=20)
    future = client.call_async(SetParameters.Request(parameters=[p.to_parameter_msg() for p in params]))
    end = time.monotonic() + 20
    while not future.done() and time.monotonic() < end:
        ex.spin_once(timeout_sec=0.05)
    node.destroy_client(client)
    return future.result().results


def get_param(node, ex, target, name):
    from rcl_interfaces.srv import GetParameters

    client = node.create_client(GetParameters, f"{target}/get_parameters")
    assert client.wait_for_service(timeout_sec=20)
    future = client.call_async(GetParameters.Request(names=[name]))
    end = time.monotonic() + 20
    while not future.done() and time.monotonic() < end:
        ex.spin_once(timeout_sec=0.05)
    node.destroy_client(client)
    return parameter_value_to_python(future.result().values[0])


def test_live_parameters_structure_is_read_only_and_bad_values_are_refused(worlds):
    node, ex, _ = worlds
    world = "/teamA/world_node"
    (mode,) = set_params(node, ex, world, [Parameter("mode", value="bogus")])
    assert not mode.successful and "read-only" in mode.reason and "mode" in mode.reason
    (robots,) = set_params(node, ex, world, [Parameter("robots", value=7)])
    assert not robots.successful and "read-only" in robots.reason
    (bad,) = set_params(node, ex, world, [Parameter("state_every", value=-1)])
    assert not bad.successful and bad.reason
    (wrong_type,) = set_params(node, ex, world, [Parameter("command_timeout", value="soon")])
    assert not wrong_type.successful and wrong_type.reason
    (ok,) = set_params(node, ex, world, [Parameter("command_timeout", value=2.5)])
    assert ok.successful, ok.reason
    assert get_param(node, ex, world, "command_timeout") == 2.5
    assert get_param(node, ex, world, "mode") == "free"
