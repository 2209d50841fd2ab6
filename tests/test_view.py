"""The live view (docs/view.md): real `gacc view` and `gacc evolve --live` processes, a real
WebSocket client speaking the Foxglove protocol (tests/foxglove_client.py), payloads decoded
with the schemas the server advertised, by decoders that are not ours."""

from __future__ import annotations

import os
import socket
import subprocess
import sys

import numpy as np
import pytest

from gacc_ros.cli import main
from tests.foxglove_client import Client, addresses, read_url, rest_of_output
from tests.generated_msgs import GACC_CLI, ROOT

pytestmark = [pytest.mark.fast, pytest.mark.ros, pytest.mark.usefixtures("compiled_kernels")]

SAMPLE = ROOT / "bags" / "sample"  # 10 robots, 2 recorded lifetimes of 400 steps


def _gacc(*args: str) -> subprocess.Popen:
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    return subprocess.Popen([sys.executable, "-c", GACC_CLI, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=env, cwd=ROOT)


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.kill()
    proc.wait(timeout=60)


def _robots(client: Client, payloads) -> list[np.ndarray]:
    """(n, 2) robot positions of each SceneUpdate, from the entities named robot_<i>."""
    out = []
    for _, data in payloads:
        update = client.decode("/world/scene", data)
        robots = sorted((int(e.id.split("_")[1]), e) for e in update.entities if e.id.startswith("robot_"))
        assert {e.frame_id for e in update.entities} == {"world"}
        out.append(np.array([[e.cylinders[0].pose.position.x, e.cylinders[0].pose.position.y] for _, e in robots]))
    return out


def test_a_bag_plays_to_a_websocket_client_as_scenes_and_ros2msg_channels():
    proc = _gacc("view", str(SAMPLE), "--port", "0", "--rate", "20")
    try:
        client = Client(addresses(read_url(proc)))
        wanted = ["/world/scene", "/robot_0/sensors", "/robot_0/motor_cmd", "/evolution/generation_summary", "/tf"]
        client.wait_for_topics(wanted)
        assert "time" in client.server_info["capabilities"]  # serverInfo came first
        sensors = client.channels["/robot_0/sensors"]
        assert (sensors["encoding"], sensors["schemaEncoding"], sensors["schemaName"]) == \
            ("cdr", "ros2msg", "gacc_msgs/msg/RobotSensors")
        assert client.channels["/world/scene"]["schemaName"] == "foxglove.SceneUpdate"
        client.subscribe(wanted)  # the view starts playing at the first subscription
        got = client.collect(lambda g: len(g["/world/scene"]) >= 10 and len(g["/robot_0/sensors"]) >= 10
                             and len(g["/evolution/generation_summary"]) >= 1 and len(g["/tf"]) >= 10, timeout=300)
        client.close()
    finally:
        _stop(proc)
    assert client.channels["/tf"]["schemaName"] == "tf2_msgs/msg/TFMessage"
    tf = client.decode("/tf", got["/tf"][-1][1]).transforms  # the recorded frames, for a 3D panel by frame
    assert [(t.header.frame_id, t.child_frame_id) for t in tf] == [("world", f"robot_{i}/odom") for i in range(10)] + \
        [(f"robot_{i}/odom", f"robot_{i}/base_link") for i in range(10)]
    assert all(0 <= t.transform.translation.x <= 10 and 0 <= t.transform.translation.y <= 10 for t in tf)
    positions = _robots(client, got["/world/scene"])
    assert all(p.shape == (10, 2) for p in positions)  # one entity per robot of the recorded team
    assert not np.allclose(positions[0], positions[-1])  # they move
    assert all((0 <= p).all() and (p <= 10).all() for p in positions)  # in the 10 m arena
    update = client.decode("/world/scene", got["/world/scene"][0][1])
    assert {"arena", "zone", "blocks_a", "blocks_b", "structures"} <= {e.id for e in update.entities}
    blocks = {e.id: len(e.cubes) for e in update.entities if e.id.startswith("blocks_")}
    assert sum(blocks.values()) > 0 and all(v > 0 for v in blocks.values())  # both block types drawn
    s = client.decode("/robot_0/sensors", got["/robot_0/sensors"][0][1])
    assert s.robot_id == 0 and len(s.ir) == 8 and len(s.light) == 8
    c = client.decode("/robot_0/motor_cmd", got["/robot_0/motor_cmd"][0][1])
    assert c.robot_id == 0 and len(c.outputs) == 4 and 0 <= c.action <= 3
    g = client.decode("/evolution/generation_summary", got["/evolution/generation_summary"][0][1])
    assert g.method == "cone" and np.isfinite(g.best_fitness)
    times = [t for t, _ in got["/robot_0/sensors"]]
    assert times == sorted(times) and times[-1] > times[0]  # simulated time, as recorded


@pytest.mark.slow
def test_a_viewer_that_unsubscribes_and_disconnects_leaves_no_errors():
    """Unsubscribing and disconnecting are ordinary events: no 'Callback failed' per channel."""
    proc = _gacc("view", str(SAMPLE), "--port", "0", "--rate", "20", "--loop")
    try:
        url = addresses(read_url(proc))
        wanted = ["/world/scene", "/robot_0/sensors", "/robot_1/sensors"]
        first = Client(url)
        first.wait_for_topics(wanted)
        first.subscribe(wanted)
        first.collect(lambda g: len(g["/robot_0/sensors"]) >= 3)
        first.unsubscribe(["/robot_1/sensors"])
        first.collect(lambda g: len(g["/robot_0/sensors"]) >= 3)
        first.close()  # a disconnect with two channels still subscribed
        second = Client(url)  # the server carries on after both
        second.wait_for_topics(wanted)
        second.subscribe(["/robot_0/sensors"])
        got = second.collect(lambda g: len(g["/robot_0/sensors"]) >= 3)
        second.close()
        third = Client(url)  # and once more, so the second's disconnect has been handled
        third.wait_for_topics(wanted)
        third.close()
    finally:
        _stop(proc)
    err = proc.stderr.read()
    assert len(got["/robot_0/sensors"]) >= 3
    assert "Callback failed" not in err and "AttributeError" not in err, err


@pytest.mark.slow
def test_a_running_evolution_streams_its_fittest_teams_lifetimes(tmp_path):
    proc = _gacc("evolve", "--method", "cone", "--env", "4", "--team", "3", "--generations", "3", "--seed", "1",
                 "--population", "6", "--epochs", "1", "--iterations", "100", "--no-bag", "--quiet",
                 "--out", str(tmp_path / "run"),
                 "--live", "--port", "0", "--live-rate", "1")
    try:
        client = Client(addresses(read_url(proc)))
        wanted = ["/world/scene", "/robot_2/sensors", "/evolution/generation_summary", "/tf"]
        client.wait_for_topics(wanted, timeout=300)  # advertised once the recorder has added them
        client.subscribe(wanted)
        got = client.collect(lambda g: len(g["/world/scene"]) >= 20 and len(g["/robot_2/sensors"]) >= 5
                             and len(g["/evolution/generation_summary"]) >= 1 and len(g["/tf"]) >= 5, timeout=300)
        client.close()
        out, err = rest_of_output(proc)
    finally:
        _stop(proc)
    assert proc.returncode == 0, err
    assert "fittest team fitness" in out
    positions = _robots(client, got["/world/scene"])
    assert all(p.shape == (3, 2) for p in positions)
    assert not np.allclose(positions[0], positions[-1])
    s = client.decode("/robot_2/sensors", got["/robot_2/sensors"][-1][1])
    assert s.robot_id == 2 and len(s.ir) == 8
    tf = client.decode("/tf", got["/tf"][-1][1]).transforms
    assert [t.child_frame_id for t in tf] == [f"robot_{i}/{k}" for k in ("odom", "base_link") for i in range(3)]
    g = client.decode("/evolution/generation_summary", got["/evolution/generation_summary"][0][1])
    assert g.method == "cone" and g.env == "4" and 1 <= g.generation <= 3


def test_a_port_in_use_and_a_bad_bag_are_one_line_errors(capsys, tmp_path):
    with socket.socket() as held:
        held.bind(("127.0.0.1", 0))
        held.listen()
        port = held.getsockname()[1]
        assert main(["view", str(SAMPLE), "--port", str(port), "--no-wait"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"--port {port}: address already in use" in err[0], err
    assert main(["view", str(tmp_path / "nope"), "--port", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no such bag" in err[0]
    assert main(["replay", "--live", str(SAMPLE), "--topics", "/nope", "--port", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no topic /nope" in err[0]
    assert main(["evolve", "--method", "cone", "--env", "4", "--team", "3", "--out", str(tmp_path / "r"),
                 "--live-rate", "2"]) == 2
    assert "--live-rate applies to --live only" in capsys.readouterr().err


@pytest.mark.parametrize("host", ["example.org", "300.1.1.1"])
def test_the_host_must_be_an_ip_address(capsys, host):
    assert main(["view", str(SAMPLE), "--host", host]) == 2
    assert "must be an IP address" in capsys.readouterr().err
