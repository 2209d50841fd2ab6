"""Lockstep steps/s of the ROS 2 graph: world_node + one controller_node process running every
robot's network, per-robot /robot_<i>/sensors and /robot_<i>/motor_cmd topics (Fast DDS on
loopback), no /world/state or markers during the epoch. A driver node resets the world and
times the epoch until its final /world/state. `run()` returns records for 10, 50, 100 robots.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ITERATIONS = int(__import__("os").environ.get("BENCH_GRAPH_ITER", 300))


def _one(n: int, domain: int) -> dict:
    import rclpy
    from gacc_msgs.msg import WorldState
    from gacc_msgs.srv import ResetEpoch

    from gacc_ros.interface import topics
    from gacc_ros.rosenv import ros_env

    tmp = Path(tempfile.mkdtemp(prefix="bench_graph_"))
    params = tmp / "graph.yaml"
    params.write_text(yaml.safe_dump({
        "/**": {"ros__parameters": {"env": "4", "robots": n, "epochs": 1, "iterations": ITERATIONS}},
        "world_node": {"ros__parameters": {"mode": "lockstep", "command_timeout": 5.0, "start_timeout": 30.0,
                                           "state_every": 0, "markers_every": 0}},
        "controller_0": {"ros__parameters": {"robot_ids": list(range(n))}}}))
    import numpy as np

    from gacc_ros.io import weights as wio

    team = np.random.default_rng(0).uniform(-1, 1, (n, 4, 24))
    wio.save_team(tmp / "team.json", team, {"method": "random", "env": "4", "generation": 0, "seed": 0, "fitness": 0.0})
    env = ros_env(domain_id=domain)
    cmd = lambda mod, name, extra=(): [sys.executable, "-m", f"gacc_ros.nodes.{mod}", "--ros-args", "--params-file",  # noqa: E731
                                       str(params), "-r", f"__node:={name}", *extra]
    procs = [subprocess.Popen(cmd("world_node", "world_node"), env=env, stderr=subprocess.DEVNULL),
             subprocess.Popen(cmd("controller_node", "controller_0", ["-p", f"weights_file:={tmp / 'team.json'}"]),
                              env=env, stderr=subprocess.DEVNULL)]
    os.environ["ROS_DOMAIN_ID"] = str(domain)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = rclpy.create_node("bench_driver", context=ctx)
        from rclpy.executors import SingleThreadedExecutor

        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        final = {}
        node.create_subscription(WorldState, topics.STATE, lambda m: final.setdefault("m", m) if m.done else None,
                                 topics.state_qos())
        client = node.create_client(ResetEpoch, topics.RESET_SERVICE)
        deadline = time.monotonic() + 60
        while not client.service_is_ready() and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.1)
        time.sleep(2.0)  # let the controller's topics match the world's
        t0 = time.perf_counter()
        fut = client.call_async(ResetEpoch.Request(env="4", seed=1, epoch=0))
        while "m" not in final and time.monotonic() < deadline + 120:
            ex.spin_once(timeout_sec=0.05)
        dt = time.perf_counter() - t0
        m = final["m"]
        assert fut.done() and m.step == ITERATIONS
        faults = int(sum(m.faults))
    finally:
        rclpy.shutdown(context=ctx)
        for p in procs:
            p.send_signal(signal.SIGINT)
        for p in procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
    return {"name": f"lockstep steps/s, {n} robots", "value": round(ITERATIONS / dt, 1), "unit": "steps/s",
            "robots": n, "iterations": ITERATIONS, "faults": faults, "env": "4",
            "transport": "Fast DDS loopback, per-robot topics, 1 controller process", "cpus": os.cpu_count()}


def run() -> list[dict]:
    from gacc_ros.rosenv import default_domain_id

    domain = int(os.environ.get("ROS_DOMAIN_ID") or default_domain_id())
    return [_one(n, domain) for n in (10, 50, 100)]


if __name__ == "__main__":
    for r in run():
        print(r)
