"""The ROS 2 graph as a ROS user meets it (issue 38): nodes that stop on a signal, bags that
replay, TF that tf2 accepts, discovery and parameters as the user sets them.

Real processes on real DDS (loopback, this session's ROS_DOMAIN_ID), MCAP read back with the
mcap library.
"""

from __future__ import annotations

import signal
import sys
import time
from pathlib import Path

import pytest
import rclpy
import yaml
from rclpy.executors import SingleThreadedExecutor

from tests.test_graph import Proc, spin_until

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def probe(ros_workspace):
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node("trust_probe", context=ctx)
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    yield node, ex
    ex.shutdown()
    node.destroy_node()
    rclpy.shutdown(context=ctx)


def mcap_topics(bag: Path) -> dict[str, int]:
    """Messages per topic of a closed bag, by the mcap library's summary (None: not closed)."""
    from mcap.reader import make_reader

    (path,) = bag.glob("*.mcap")
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.statistics is not None, f"{path} has no summary: not closed"
    names = {c.id: c.topic for c in summary.channels.values()}
    return {names[k]: n for k, n in summary.statistics.channel_message_counts.items()}


# ---------------------------------------------------------------- item 2: the embedded manager stops

def _embedded_manager(tmp_path: Path, env: dict) -> tuple[Proc, Path]:
    params = tmp_path / "manager.yaml"
    bag = tmp_path / "bag"
    params.write_text(yaml.safe_dump({"/**": {"ros__parameters": {
        "env": "1", "robots": 3, "epochs": 1, "iterations": 3000, "genotypes_per_population": 2,
        "method": "cone", "generations": 1000, "evaluator": "embedded", "bag": str(bag),
        "out_dir": str(tmp_path / "run")}}}))
    cmd = [sys.executable, "-m", "gacc_ros.nodes.evolution_manager", "--ros-args", "--params-file", str(params),
           "-r", "__ns:=/stop_test"]
    return Proc(cmd, env), bag


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_ends_the_embedded_manager_with_a_closed_bag(tmp_path, probe, ros_subprocess_env, signum):
    """The embedded evaluator never spins the node: still, the manager answers its parameter
    service while it evaluates, and a signal in the middle of a lifetime ends it with its bag
    closed (the mcap library reads the summary), exit 130."""
    from tests.test_ros_package import get_param

    node, ex = probe
    proc, bag = _embedded_manager(tmp_path, ros_subprocess_env)
    try:
        assert proc.wait_for("parameters:", 120), proc.text()[-3000:]
        assert get_param(node, ex, "/stop_test/evolution_manager", "evaluator") == "embedded"
        time.sleep(1.0)  # well inside the first lifetime (3000 iterations)
        sent = time.monotonic()
        proc.p.send_signal(signum)
        proc.p.wait(timeout=10)
        took = time.monotonic() - sent
    finally:
        proc.stop()
    assert proc.p.returncode == 130, proc.text()[-3000:]
    assert "Traceback" not in proc.text(), proc.text()[-3000:]
    counts = mcap_topics(bag)
    assert counts.get("/gacc/run") == 1 and counts.get("/evolution/team", 0) >= 3, counts
    print(f"stopped {took:.2f} s after the signal")
