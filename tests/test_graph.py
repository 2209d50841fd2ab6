"""The ROS 2 graph: world_node, controller_node(s) and evolution_manager in separate
processes on real DDS (loopback, this session's ROS_DOMAIN_ID).

- a lifetime through the graph equals the embedded pymunk evaluator step for step (poses,
  actions, outputs) and in fitness, for the same seeds and genotypes (read back from the
  manager's MCAP bag);
- a controller killed mid-run: the world goes on with timeouts, faults are recorded, all exit 0;
- NaN / bad motor commands are refused with an error naming the robot;
- a bad params file: one line on stderr, non-zero exit.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from gacc_ros.world import versions
from gacc_ros import params as P
from gacc_ros.control.network import robot_step
from gacc_ros.evaluation import make_evaluator
from gacc_ros.task import environments
from gacc_ros.core import layout
from gacc_ros.world.pymunk_world import PymunkWorld
from gacc_ros.world.state import new_epoch

pytestmark = [pytest.mark.slow, pytest.mark.ros, pytest.mark.usefixtures("compiled_kernels")]

ROOT = Path(__file__).resolve().parent.parent


def write_params(path: Path, iterations=30, timeout=2.0, controllers=((0, 1), (2,)), manager=None, world=None,
                 shared=None) -> Path:
    data = {"/**": {"ros__parameters": {"env": "1", "robots": 3, "epochs": 1, "iterations": iterations,
                                        "genotypes_per_population": 2, **(shared or {})}},
            "world_node": {"ros__parameters": {"mode": "lockstep", "command_timeout": timeout, "start_timeout": 20.0,
                                               "state_every": 1, "markers_every": 10, **(world or {})}}}
    for k, ids in enumerate(controllers):
        data[f"controller_{k}"] = {"ros__parameters": {"robot_ids": list(ids)}}
    if manager is not None:
        data["evolution_manager"] = {"ros__parameters": {"method": "cone", "generations": 1, "run_seed": 3,
                                                         "evaluator": "graph", **manager}}
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def node_cmd(module: str, name: str, params: Path) -> list[str]:
    return [sys.executable, "-m", f"gacc_ros.nodes.{module}", "--ros-args", "--params-file", str(params),
            "-r", f"__node:={name}"]


class Proc:
    """A node process whose stderr is collected by a thread (so it never blocks on a full pipe)."""

    def __init__(self, cmd, env):
        self.p = subprocess.Popen(cmd, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.PIPE, text=True)
        self.lines: list[str] = []
        self.t = threading.Thread(target=self._read, daemon=True)
        self.t.start()

    def _read(self):
        for line in self.p.stderr:
            self.lines.append(line)

    def text(self) -> str:
        return "".join(self.lines)

    def wait_for(self, needle: str, timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if needle in self.text():
                return True
            if self.p.poll() is not None:
                time.sleep(0.2)
                return needle in self.text()
            time.sleep(0.05)
        return False

    def stop(self, timeout=10.0) -> int:
        if self.p.poll() is None:
            self.p.send_signal(signal.SIGINT)
        try:
            self.p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.p.kill()
            self.p.wait()
        self.t.join(timeout=5)
        return self.p.returncode


def spin_until(ex, until, timeout: float) -> bool:
    """Spin an rclpy executor until until() holds or timeout seconds pass; until()'s last value."""
    deadline = time.monotonic() + timeout
    while not until() and time.monotonic() < deadline:
        ex.spin_once(timeout_sec=0.02)
    return until()


def read_bag(bag: Path) -> dict[str, list]:
    from gacc_ros.io.bag_reader import read_messages

    out: dict[str, list] = {}
    for topic, _, _, msg in read_messages(bag):
        out.setdefault(topic, []).append(msg)
    return out


@pytest.mark.parametrize("kernel", sorted(versions.VERSIONS))
def test_split_step_equals_step(kernel):
    """PymunkWorld.sense + robot_step + apply is the embedded iteration, bit for bit (no ROS),
    in either kernel version (the world node's split step)."""
    p = P.load(epochs=1, iterations=60, kernel=kernel)
    n, seed = 4, 11
    team = np.random.default_rng(5).uniform(-1, 1, (1, n, 4, 24))
    recs = []
    result = make_evaluator("1", n, p, kind="pymunk").evaluate(team, np.array([seed]), on_epoch=lambda e, s, r: recs.append(r))
    spec, cfg = environments.get("1"), layout.make_cfg(p)
    st = new_epoch(spec, n, cfg, np.array([seed]), 0, np.zeros((1, n), dtype=np.int64))
    w = PymunkWorld(st, 0, cfg, spec.rule, p, np.zeros((n, 4, 24)))
    stats = np.zeros(layout.NSTAT)
    stats[layout.ST_MIN_DIST] = np.inf
    beh, sw, hidden = np.zeros((n, 8), dtype=np.int64), np.zeros(n, dtype=np.int64), np.zeros((n, 4))
    for t in range(60):
        inputs = w.sense(t).copy()
        out, act = np.zeros((n, 4)), np.zeros(n, dtype=np.int64)
        for i in range(n):
            nh = np.empty(4)
            robot_step(np.ascontiguousarray(team[0, i]), inputs[i], hidden[i], out[i], nh, kernel)
            hidden[i], act[i] = nh, int(np.argmax(out[i]))
        w.apply(t, out, act, beh, sw, stats)
        assert np.array_equal(out, recs[0].outputs[0, t]) and np.array_equal(act, recs[0].actions[0, t])
        assert np.array_equal(st.rf[0][:, [layout.X, layout.Y, layout.HEADING]], recs[0].pose[0, t + 1])
    assert np.array_equal(beh, result.behaviour[0]) and np.array_equal(sw, result.switches[0])


def test_world_state_carries_every_epoch_statistic(ros_workspace):
    """The graph evaluator computes fitness from the final WorldState's stats: all of them."""
    from gacc_msgs.msg import WorldState

    assert len(WorldState().stats) == layout.NSTAT == len(layout.STAT_NAMES)


@pytest.mark.parametrize("kernel", sorted(versions.VERSIONS))
def test_graph_lifetimes_equal_embedded_evaluator(tmp_path, ros_workspace, ros_subprocess_env, kernel):
    bag = tmp_path / "bag"
    params = write_params(tmp_path / "graph.yaml", iterations=30, manager={"bag": str(bag)}, shared={"kernel": kernel})
    run = subprocess.run([sys.executable, "-c", "import sys; from gacc_ros.cli import main; sys.exit(main())", "graph", "--params", str(params)],
                         env=ros_subprocess_env, capture_output=True, text=True, timeout=90)
    assert run.returncode == 0, run.stderr[-3000:]
    msgs = read_bag(bag)
    weights, states, lifetimes = msgs["/evolution/team"], msgs["/world/state"], msgs["/evolution/lifetime"]
    assert len(lifetimes) >= 2 and len(weights) == 3 * len(lifetimes)
    p = P.load(epochs=1, iterations=30, genotypes_per_population=2, kernel=kernel)
    ev = make_evaluator("1", 3, p, kind="pymunk")
    for k, life in enumerate(lifetimes):
        team = np.array([np.asarray(w.data).reshape(4, 24) for w in weights[3 * k: 3 * k + 3]])[None]
        assert [w.robot_id for w in weights[3 * k: 3 * k + 3]] == [0, 1, 2]
        recs = []
        res = ev.evaluate(team, np.array([life.seed], dtype=np.int64), on_epoch=lambda e, s, r: recs.append(r))
        rec = recs[0]
        if kernel > 1 and k == 0:  # the versions differ in these poses' bits: the graph really ran that version
            other = []
            make_evaluator("1", 3, {**p, "kernel": 1}, kind="pymunk").evaluate(
                team, np.array([life.seed], dtype=np.int64), on_epoch=lambda e, s, r: other.append(r))
            assert not np.array_equal(other[0].pose, rec.pose)
        steps = [s for s in states[31 * k: 31 * k + 31]]
        assert [s.step for s in steps] == list(range(31)) and all(s.seed == life.seed for s in steps)
        for s in steps:
            pose = np.array([[r.pose.x, r.pose.y, r.pose.theta] for r in s.robots])
            assert np.array_equal(pose, rec.pose[0, s.step]), f"lifetime {k} step {s.step}: poses differ"
            if s.step:
                assert np.array_equal([r.last_action for r in s.robots], rec.actions[0, s.step - 1])
                assert np.array_equal(np.array([r.outputs for r in s.robots]), rec.outputs[0, s.step - 1])
        assert life.fitness == res.fitness[0] and list(life.placed) == res.placed[0].tolist()
        assert list(steps[-1].robot_placed) == rec.final.ri[0, :, layout.N_PLACED].tolist()  # individual credit (E-16)
        per_robot = rec.final.ri[0][:, list(layout.ROBOT_COUNTS.values())]  # placed, drops, ..., refused (I-21)
        assert list(steps[-1].robot_counts) == per_robot.reshape(-1).tolist()
        assert list(life.behaviour) == res.behaviour[0].reshape(-1).tolist()
        assert list(life.switches) == res.switches[0].tolist() and list(life.faults) == [0, 0, 0]
    # the lifetimes really did something: robots moved
    assert any(np.any(np.asarray(life.behaviour).reshape(3, 8)[:, 0] > 0) for life in lifetimes)
    # one naming: the graph's bag has a `gacc evolve` bag's topics, and the same
    # verify re-simulates it (in the pymunk world its settings name)
    from gacc_ros.interface import topics
    from gacc_ros.recording.verify import verify_bag

    assert {topics.RUN, topics.SUMMARY, topics.TEAM, topics.LIFETIME, topics.STATE} <= set(msgs)
    assert [life.team_index for life in lifetimes] == list(range(len(lifetimes)))  # one generation
    ok, message = verify_bag(bag)
    assert ok and message.startswith(f"{len(lifetimes)} recorded lifetime(s)"), message
    from gacc_ros.cli.render import lifetime_states

    assert [s["step"] for s in lifetime_states(bag, topics.STATE, 1)] == list(range(31))  # lifetimes share a seed
    # the world's /tf is recorded too, each transform at a recorded pose, with the QoS the publishers offer
    poses = {(r.pose.x, r.pose.y) for st in states for r in st.robots}
    frames = msgs["/tf"]
    assert len(frames) >= 0.9 * len(states) and all(  # the tf subscription may miss a first step or two
        [t.child_frame_id for t in f.transforms] == [f"robot_{i}/{k}" for k in ("odom", "base_link") for i in range(3)]
        for f in frames)
    assert {(t.transform.translation.x, t.transform.translation.y) for t in frames[-1].transforms
            if t.child_frame_id.endswith("base_link")} <= poses
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    durability = {t["topic_metadata"]["name"]: t["topic_metadata"]["offered_qos_profiles"][0]["durability"]
                  for t in meta["topics_with_message_count"]}
    assert durability == {name: topics.offered_qos(name).durability.name.lower() for name in durability}
    assert durability[topics.SUMMARY] == "transient_local" and durability["/tf"] == "volatile"


def test_killed_controller_world_keeps_stepping(tmp_path, ros_workspace, ros_subprocess_env):
    bag = tmp_path / "bag"
    # 0.1 s: every step of a lifetime without robot 2 waits this long; with 0.05 s the live
    # robots once missed a step on the loaded 2-core machine (faults [1, 1, 60])
    params = write_params(tmp_path / "graph.yaml", iterations=60, timeout=0.1, manager={"bag": str(bag)})
    env = ros_subprocess_env
    world = Proc(node_cmd("world_node", "world_node", params), env)
    c0 = Proc(node_cmd("controller_node", "controller_0", params), env)
    c1 = Proc(node_cmd("controller_node", "controller_1", params), env)
    manager = Proc(node_cmd("evolution_manager", "evolution_manager", params), env)
    try:
        assert world.wait_for("done:", 40), world.text()[-2000:]  # the first epoch finished with all controllers
        c1.p.kill()  # robot 2's controller dies mid-run
        c1.p.wait()
        assert manager.p.wait(timeout=60) == 0, manager.text()[-3000:]
    finally:
        codes = {"world": world.stop(), "controller_0": c0.stop(), "manager": manager.stop()}
        c1.stop()
    assert codes == {"world": 0, "controller_0": 0, "manager": 0}, (codes, world.text()[-2000:])
    assert "no command from robot(s) [2]" in world.text()
    lifetimes = read_bag(bag)["/evolution/lifetime"]
    assert list(lifetimes[0].faults) == [0, 0, 0]
    last = list(lifetimes[-1].faults)
    assert last[0] == last[1] == 0 and last[2] == 60, last  # every step of a later lifetime timed out
    assert "robot 2: controller unreachable" in manager.text() and "faults per robot" in manager.text()


def test_bad_motor_commands_are_refused(tmp_path, ros_workspace, ros_subprocess_env):
    import rclpy
    from gacc_msgs.msg import MotorCommand

    from gacc_ros.interface import topics as C

    params = write_params(tmp_path / "graph.yaml", controllers=())
    world = Proc(node_cmd("world_node", "world_node", params), ros_subprocess_env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = rclpy.create_node("bad_commander", context=ctx)
        pubs = [node.create_publisher(MotorCommand, C.command_topic(i), C.commands_qos()) for i in (0, 1, 2)]
        deadline = time.monotonic() + 30
        while not all(p.get_subscription_count() for p in pubs) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert all(p.get_subscription_count() for p in pubs), world.text()[-2000:]
        pubs[1].publish(MotorCommand(step=0, robot_id=1, outputs=[0.5, float("nan"), 0.1, 0.2], action=0))
        pubs[0].publish(MotorCommand(step=0, robot_id=0, outputs=[0.5, 0.4, 0.1, 0.2], action=9))
        pubs[2].publish(MotorCommand(step=0, robot_id=2, outputs=[0.5, 0.4, 0.1, 0.2, 0.3], action=0))
        assert world.wait_for("robot 0: refused", 15), world.text()[-2000:]
        assert world.wait_for("robot 1: refused", 5), world.text()[-2000:]
        assert world.wait_for("robot 2: refused", 5), world.text()[-2000:]
        pubs[2].publish(b"\x00\x01\x00\x00" + bytes(8))  # raw bytes that are no MotorCommand
        assert world.wait_for("robot 2: refused motor command: 12 bytes that are no MotorCommand", 15), \
            world.text()[-2000:]
    finally:
        rclpy.shutdown(context=ctx)
        code = world.stop()
    text = world.text()
    assert "robot 1: refused motor command for step 0" in text and "NaN" in text
    assert "robot 0: refused motor command for step 0: action 9 is not 0..3" in text
    assert "robot 2: refused motor command for step 0: outputs has 5 values, expected 4" in text
    assert code == 0


@pytest.mark.parametrize("content,needle", [
    ("world_node:\n  ros__parameters:\n    mode: [lockstep\n", "malformed YAML"),
    ("world_node:\n  ros__parameters:\n    command_timeout: -1.0\n", "command_timeout"),
    ("world_node:\n  ros__parameters:\n    comand_timeout: 1.0\n", "unknown parameter 'comand_timeout'"),
    ("world_node:\n  ros__parameters:\n    mode: sometimes\n", "mode"),
])
def test_bad_params_file_one_line(tmp_path, ros_subprocess_env, content, needle):
    path = tmp_path / "bad.yaml"
    path.write_text(content)
    r = subprocess.run(node_cmd("world_node", "world_node", path), env=ros_subprocess_env,
                       capture_output=True, text=True, timeout=60)
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert r.returncode != 0
    assert len(lines) == 1 and lines[0].startswith("world_node: error:") and needle in lines[0], r.stderr
