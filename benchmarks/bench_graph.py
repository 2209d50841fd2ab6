"""Lockstep steps/s of the ROS 2 graph: world_node + one controller_node process running every
robot's network, per-robot /robot_<i>/sensors and /robot_<i>/motor_cmd topics (Fast DDS on
loopback), no /world/state or markers during the epoch. A driver node resets the world and
times the second epoch (the first warms up) until its final /world/state; the CPU time each node process spent in it is
read from /proc. Beside it, at each team size, the floor DDS itself sets: round trips/s of the
same topic pairs between two rclpy processes that do nothing but echo raw bytes.
`run()` returns records for 10, 50, 100 robots.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from common import conditions

ITERATIONS = 300
TRANSPORT = "Fast DDS loopback, per-robot topics, raw publish/subscribe"


def _cpu_s(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime + stime


def _stop(procs) -> None:
    for p in procs:
        p.send_signal(signal.SIGINT)
    for p in procs:
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            p.kill()


@contextlib.contextmanager
def _driver(name: str, executor: str, procs: list):
    """(node, executor) of a node of this process in its own rclpy context; on leaving, the
    context is shut down and the child processes procs are stopped."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.experimental.events_executor import EventsExecutor

    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = rclpy.create_node(name, context=ctx)
        ex = (EventsExecutor if executor == "events" else SingleThreadedExecutor)(context=ctx)
        ex.add_node(node)
        yield node, ex
    finally:
        rclpy.shutdown(context=ctx)
        _stop(procs)


def _one(n: int, domain: int, iterations: int = ITERATIONS) -> dict:
    import numpy as np
    from gacc_msgs.msg import WorldState
    from gacc_msgs.srv import ResetEpoch

    from gacc_ros.interface import topics
    from gacc_ros.io import weights as wio
    from gacc_ros.rosenv import ros_env

    tmp = Path(tempfile.mkdtemp(prefix="bench_graph_"))
    params = tmp / "graph.yaml"
    params.write_text(yaml.safe_dump({
        "/**": {"ros__parameters": {"env": "4", "robots": n, "epochs": 1, "iterations": iterations}},
        "world_node": {"ros__parameters": {"mode": "lockstep", "command_timeout": 5.0, "start_timeout": 30.0,
                                           "state_every": 0, "markers_every": 0}},
        "controller_0": {"ros__parameters": {"robot_ids": list(range(n))}}}))
    team = np.random.default_rng(0).uniform(-1, 1, (n, 4, 24))
    wio.save_team(tmp / "team.json", team, {"method": "random", "env": "4", "generation": 0, "seed": 0, "fitness": 0.0})
    env = ros_env(domain_id=domain)
    cmd = lambda mod, name, extra=(): [sys.executable, "-m", f"gacc_ros.nodes.{mod}", "--ros-args", "--params-file",  # noqa: E731
                                       str(params), "-r", f"__node:={name}", *extra]
    procs = [subprocess.Popen(cmd("world_node", "world_node"), env=env, stderr=subprocess.DEVNULL),
             subprocess.Popen(cmd("controller_node", "controller_0", ["-p", f"weights_file:={tmp / 'team.json'}"]),
                              env=env, stderr=subprocess.DEVNULL)]
    os.environ["ROS_DOMAIN_ID"] = str(domain)
    with _driver("bench_driver", "single", procs) as (node, ex):
        final = {}
        node.create_subscription(WorldState, topics.STATE, lambda m: final.setdefault("m", m) if m.done else None,
                                 topics.state_qos())
        client = node.create_client(ResetEpoch, topics.RESET_SERVICE)
        deadline = time.monotonic() + 60
        while not client.service_is_ready() and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.1)
        time.sleep(2.0)  # let the controller's topics match the world's
        for epoch in (0, 1):  # epoch 0 warms up (first matches, caches); epoch 1 is timed
            final.clear()
            cpu0 = [_cpu_s(p.pid) for p in procs]
            t0 = time.perf_counter()
            fut = client.call_async(ResetEpoch.Request(env="4", seed=1, epoch=epoch))
            while "m" not in final and time.monotonic() < deadline + 120:
                ex.spin_once(timeout_sec=0.05)
            dt = time.perf_counter() - t0
            cpu = [(_cpu_s(p.pid) - c) / iterations * 1e3 for p, c in zip(procs, cpu0)]
            m = final["m"]
            assert fut.done() and m.step == iterations and m.epoch == epoch
        faults = int(sum(m.faults))
    return {"name": f"lockstep steps/s, {n} robots", "value": round(iterations / dt, 1), "unit": "steps/s",
            "robots": n, "iterations": iterations, "faults": faults, "env": "4", "transport": TRANSPORT,
            "controller_processes": 1, "world_cpu_ms_per_step": round(cpu[0], 2),
            "controller_cpu_ms_per_step": round(cpu[1], 2), **conditions()}


# -- the DDS floor: two processes echoing raw bytes over n topic pairs --------------------------
ROUNDS = 300


def _echo_qos():
    from gacc_ros.interface import topics

    return topics.sensors_qos()


def _echo(n: int) -> None:
    """The far side: each /bench_fwd<i> sample goes back on /bench_back<i>, until SIGINT."""
    import rclpy
    from rclpy.experimental.events_executor import EventsExecutor
    from rclpy.task import Future
    from std_msgs.msg import UInt8MultiArray

    rclpy.init()
    node = rclpy.create_node("bench_echo")
    pubs = [node.create_publisher(UInt8MultiArray, f"/bench_back{i}", _echo_qos()) for i in range(n)]
    for i in range(n):
        node.create_subscription(UInt8MultiArray, f"/bench_fwd{i}", pubs[i].publish, _echo_qos(), raw=True)
    ex = EventsExecutor()
    ex.add_node(node)
    idle = Future()
    try:
        while rclpy.ok():
            ex.spin_until_future_complete(idle, timeout_sec=0.1)  # returns to Python, so SIGINT is seen
    except (KeyboardInterrupt, Exception):  # noqa: BLE001 - SIGINT ends the echo either way
        pass


def _floor(n: int, domain: int) -> dict:
    from rclpy.serialization import serialize_message
    from rclpy.task import Future
    from std_msgs.msg import UInt8MultiArray

    from gacc_ros.rosenv import ros_env

    far = subprocess.Popen([sys.executable, __file__, "--echo", str(n)], env=ros_env(domain_id=domain),
                           stderr=subprocess.DEVNULL)
    with _driver("bench_floor", "events", [far]) as (node, ex):
        pubs = [node.create_publisher(UInt8MultiArray, f"/bench_fwd{i}", _echo_qos()) for i in range(n)]
        state = {"got": 0, "done": Future()}

        def back(_):
            state["got"] += 1
            if state["got"] == n:
                state["done"].set_result(True)

        subs = [node.create_subscription(UInt8MultiArray, f"/bench_back{i}", back, _echo_qos(), raw=True) for i in range(n)]
        deadline = time.monotonic() + 60
        while (any(p.get_subscription_count() == 0 for p in pubs) or any(s.get_publisher_count() == 0 for s in subs)) \
                and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.1)
        time.sleep(1.0)
        data = serialize_message(UInt8MultiArray(data=bytes(150)))  # about a RobotSensors' size
        cpu0 = [time.process_time(), _cpu_s(far.pid)]
        t0 = time.perf_counter()
        for _ in range(ROUNDS):
            state["got"], state["done"] = 0, Future()
            for p in pubs:
                p.publish(data)
            ex.spin_until_future_complete(state["done"], timeout_sec=5.0)
            assert state["done"].done(), "the echo did not answer"
        dt = time.perf_counter() - t0
        cpu = [(now - c) / ROUNDS * 1e3 for now, c in zip([time.process_time(), _cpu_s(far.pid)], cpu0)]
    return {"name": f"DDS floor: round trips/s of {n} topic pairs, no work", "value": round(ROUNDS / dt, 1),
            "unit": "round trips/s", "robots": n, "rounds": ROUNDS, "transport": TRANSPORT,
            "sender_cpu_ms_per_round": round(cpu[0], 2), "echo_cpu_ms_per_round": round(cpu[1], 2), **conditions()}


def run() -> list[dict]:
    from gacc_ros.rosenv import default_domain_id

    domain = int(os.environ.get("ROS_DOMAIN_ID") or default_domain_id())
    out = []
    for n in (10, 50, 100):
        out += [_one(n, domain), _floor(n, domain)]
    return out


if __name__ == "__main__":
    if sys.argv[1:2] == ["--echo"]:
        _echo(int(sys.argv[2]))
    else:
        sys.path.insert(0, str(Path(__file__).parent))
        for r in run():
            print(r)
