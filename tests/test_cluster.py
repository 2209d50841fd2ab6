"""A real two-node Ray cluster on this machine runs a tiny grid through `gacc experiment
--address`, and its table equals the local run's, bit for bit (timings aside).

Both nodes are `ray start --block` processes in sessions of their own, so the test stops
exactly them (never `ray stop`, which would stop every Ray instance of the machine)."""

from __future__ import annotations

import json
import os
import secrets
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
import yaml

from gacc_ros.experiment import grid
from test_grid import TIMING, TINY, finish, gacc, kill_session, read

pytestmark = [pytest.mark.slow, pytest.mark.usefixtures("compiled_kernels")]

RAY = Path(sys.executable).with_name("ray")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# A node's first start on a new machine imports and byte-compiles all of Ray (and a busy machine
# slows that down several times); later starts take seconds. The wait ends as soon as the
# cluster is up, or when a node's process has ended.
FIRST_START_S = 300


def ray_node(log: Path, *args) -> subprocess.Popen:
    env = {**os.environ, "RAY_USAGE_STATS_ENABLED": "0"}
    with open(log, "wb") as fh:
        return subprocess.Popen([str(RAY), "start", "--block", "--num-cpus", "1", "--disable-usage-stats", *args],
                                stdout=fh, stderr=subprocess.STDOUT, start_new_session=True, env=env)


def nodes_alive(address: str) -> int:
    code = ("import ray; ray.init(address=%r, include_dashboard=False, log_to_driver=False); "
            "print(sum(n['Alive'] for n in ray.nodes()))" % address)
    try:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        return 0
    return int(out.stdout.strip().splitlines()[-1]) if out.returncode == 0 and out.stdout.strip() else 0


def wait_for_nodes(address: str, want: int, procs: list, logs: list, seconds: float = FIRST_START_S) -> None:
    """Until `want` nodes are alive; fails naming the node that ended, or after `seconds`."""
    deadline = time.monotonic() + seconds
    while nodes_alive(address) < want:
        for p, log in zip(procs, logs):
            assert p.poll() is None, f"a Ray node ended ({p.returncode}): {log.read_text()[-2000:]}"
        assert time.monotonic() < deadline, f"the two-node cluster did not come up in {seconds} s ({want} node(s) awaited)"
        time.sleep(1)


@pytest.fixture
def cluster(monkeypatch):
    port = free_port()
    address = f"127.0.0.1:{port}"
    temp = tempfile.mkdtemp(prefix="ray", dir="/tmp")  # short: Ray's socket paths must fit 107 bytes
    # Ray's token authentication: `ray start --head` refuses to start without a token (only a
    # bare ray.init makes one), so on a new machine the cluster gets its own, shared by its
    # nodes and drivers through the environment, and ~/.ray is left alone.
    token = Path(temp) / "auth_token"
    token.write_text(secrets.token_hex(32))
    token.chmod(0o600)
    monkeypatch.setenv("RAY_AUTH_TOKEN_PATH", str(token))
    monkeypatch.delenv("RAY_AUTH_TOKEN", raising=False)
    # Ray takes the machine's own address for its nodes (a --node-ip-address of 127.0.0.1
    # leaves drivers waiting for a raylet on the other address); both nodes are this machine.
    logs = [Path(temp) / "head.log", Path(temp) / "worker.log"]
    head = ray_node(logs[0], "--head", "--port", str(port), "--temp-dir", temp,
                    "--include-dashboard", "false")
    procs = [head]
    try:
        wait_for_nodes(address, 1, procs, logs)
        procs.append(ray_node(logs[1], "--address", address))
        wait_for_nodes(address, 2, procs, logs)
        yield address
    finally:
        for p in reversed(procs):
            kill_session(p.pid)
            p.wait(timeout=30)
    assert all(p.poll() is not None for p in procs)


def test_grid_on_a_two_node_cluster_equals_the_local_run(tmp_path, cluster):
    config = tmp_path / "pair.yaml"  # the tiny grid, smaller: the cluster is what is tested
    raw = yaml.safe_load(TINY.read_text())
    raw.update(methods=["cone", "ccga"], test_lifetimes=2, params={**raw["params"], "iterations": 20})
    config.write_text(yaml.safe_dump(raw))
    rc, log = finish(gacc("experiment", "--config", config, "--out", tmp_path / "cluster", "--address", cluster),
                     timeout=300)
    assert rc == 0, log
    rc, log = finish(gacc("experiment", "--config", config, "--out", tmp_path / "local", "--num-cpus", 2), timeout=300)
    assert rc == 0, log
    a, b = read(tmp_path / "cluster" / grid.RESULTS), read(tmp_path / "local" / grid.RESULTS)
    assert len(a) == len(b) > 0
    strip = lambda rows: [{k: v for k, v in r.items() if k not in TIMING} for r in rows]  # noqa: E731
    assert strip(a) == strip(b)
    nodes = set()
    for s in grid.load_config(config).specs():  # the fittest teams, byte for byte
        name = "best_team.json"
        assert (s.directory(tmp_path / "cluster") / name).read_bytes() == (s.directory(tmp_path / "local") / name).read_bytes()
        nodes.add(json.loads((s.directory(tmp_path / "cluster") / grid.MARKER).read_text())["node"])
    assert len(nodes) == 2  # both nodes ran runs
