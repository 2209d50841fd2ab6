"""The ROS 2 graph as a ROS user meets it: nodes that stop on a signal, bags that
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
import yaml

from tests.test_frames import probe  # noqa: F401  (a fixture: a probe node and its executor)
from tests.test_graph import Proc, spin_until

pytestmark = [pytest.mark.slow, pytest.mark.ros]

ROOT = Path(__file__).resolve().parent.parent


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

    from gacc_msgs.msg import ControllerWeights

    from gacc_ros.interface import topics

    node, ex = probe
    teams = []
    node.create_subscription(ControllerWeights, "/stop_test" + topics.TEAM, teams.append, topics.latched_qos())
    proc, bag = _embedded_manager(tmp_path, ros_subprocess_env)
    try:
        # the first team is sent just before its lifetime (3000 iterations) is evaluated
        assert spin_until(ex, lambda: len(teams) >= 3 or proc.p.poll() is not None, 180), proc.text()[-3000:]
        assert get_param(node, ex, "/stop_test/evolution_manager", "evaluator") == "embedded"
        sent = time.monotonic()
        proc.p.send_signal(signum)
        proc.p.wait(timeout=60)  # a bound, not a speed goal: it never ended before (0.5-0.8 s on an idle machine)
        took = time.monotonic() - sent
    finally:
        proc.stop()
    assert proc.p.returncode == 130, proc.text()[-3000:]
    assert "Traceback" not in proc.text(), proc.text()[-3000:]
    counts = mcap_topics(bag)
    assert counts.get("/gacc/run") == 1 and counts.get("/evolution/team", 0) >= 3, counts
    print(f"stopped {took:.2f} s after the signal")


# ---------------------------------------------------------------- item 1: bags that replay

SAMPLE = ROOT / "bags" / "sample"
OLD_STATE_HASH = "RIHS01_9d930aff39ecc3433bbab6105db17483f1f3d94e4a113cb980862157f8efe9c1"  # before robot_counts


def sample_topics() -> list[dict]:
    meta = yaml.safe_load((SAMPLE / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    return [t["topic_metadata"] for t in meta["topics_with_message_count"]]


def test_the_sample_bag_holds_the_installed_types():
    """Every topic of bags/sample was recorded with the type installed now: metadata.yaml's and
    the MCAP channel's type hash are the installed type's (re-record it when a .msg changes)."""
    from gacc_ros.io.bag_reader import bag_info
    from gacc_ros.io.msgdef import type_hash

    recorded = {t["name"]: (t["type"], t["type_description_hash"]) for t in sample_topics()}
    assert len(recorded) == 28
    assert {name: h for name, (typ, h) in recorded.items() if h != type_hash(typ)} == {}
    channels = bag_info(SAMPLE).topics
    assert {name: t.type_hash for name, t in channels.items()} == {n: h for n, (_, h) in recorded.items()}


def _replay(args, env) -> Proc:
    return Proc([sys.executable, "-m", "gacc_ros.cli", "replay", *map(str, args)], env)


def _late_subscribers(node, ex, proc, names: dict[str, str]) -> dict[str, list]:
    """Subscribe (with the installed types) to each topic once the player offers it."""
    from gacc_ros.io.bag_reader import message_class
    from gacc_ros.nodes.bag_player import qos_from_yaml

    got: dict[str, list] = {}
    assert spin_until(ex, lambda: all(node.get_publishers_info_by_topic(n) for n in names), 60), proc.text()
    for name, typ in names.items():
        got[name] = []
        qos = node.get_publishers_info_by_topic(name)[0].qos_profile
        node.create_subscription(message_class(typ), name, got[name].append,
                                 qos_from_yaml(yaml.safe_dump([{"reliability": qos.reliability.name,
                                                                "durability": qos.durability.name, "depth": 100}])))
    return got


def test_a_late_subscriber_decodes_every_replayed_topic_of_the_sample(probe, ros_subprocess_env):
    """`gacc replay bags/sample`: a subscriber of the installed types that joins once the player
    offers the topics gets messages on every one of its 28 topics (a message it could not
    deserialize never reaches the callback)."""
    node, ex = probe
    names = {t["name"]: t["type"] for t in sample_topics()}
    proc = _replay([SAMPLE, "--rate", "10", "--delay", "2.0"], ros_subprocess_env)
    try:
        got = _late_subscribers(node, ex, proc, names)
        spin_until(ex, lambda: proc.p.poll() is not None, 120)
        spin_until(ex, lambda: False, 1.0)
    finally:
        proc.stop()
    assert proc.p.returncode == 0, proc.text()
    assert sorted(n for n, msgs in got.items() if not msgs) == []
    assert len(got["/world/state"]) > 100 and got["/gacc/run"][0].data.startswith("{")


def _old_state_bag(path: Path) -> list[dict]:
    """An MCAP file of three WorldStates as recorded before WorldState had robot_counts: the
    schema of that day (today's without the field), the type hash it had, its CDR bytes (encoded
    by mcap_ros2 from that schema)."""
    from mcap.writer import Writer
    from mcap_ros2._dynamic import serialize_dynamic

    from gacc_ros.interface import topics
    from gacc_ros.io.bag_writer import qos_profiles
    from gacc_ros.io.msgdef import full_definition

    name = "gacc_msgs/msg/WorldState"
    text = "\n".join(line for line in full_definition(name).splitlines() if "robot_counts" not in line)
    encode = serialize_dynamic(name, text)[name]
    states = [{"header": {"stamp": {"sec": k, "nanosec": 0}, "frame_id": "world"}, "step": k, "env": "4",
               "seed": 7, "epoch": 0, "robots": [], "blocks": [], "structures": [], "fitness": 0.5 * k,
               "iterations": 10, "done": False, "behaviour": [1, 2], "switches": [3], "robot_placed": [k],
               "faults": [0], "stats": [0.0] * 15} for k in range(3)]
    with open(path, "wb") as f:
        w = Writer(f)
        w.start(profile="ros2", library="test")
        schema = w.register_schema(name=name, encoding="ros2msg", data=text.encode())
        channel = w.register_channel(topic="/world/state", message_encoding="cdr", schema_id=schema, metadata={
            "topic_type_hash": OLD_STATE_HASH,
            "offered_qos_profiles": yaml.safe_dump(qos_profiles(topics.offered_qos(topics.STATE)))})
        for k, s in enumerate(states):
            w.add_message(channel_id=channel, log_time=k * 10**8, publish_time=k * 10**8, data=encode(s))
        w.finish()
    return states


def test_the_player_refuses_a_bag_of_other_type_hashes_in_one_line(tmp_path, ros_subprocess_env):
    import subprocess

    bag = tmp_path / "old.mcap"
    _old_state_bag(bag)
    run = subprocess.run([sys.executable, "-m", "gacc_ros.cli", "replay", str(bag)], capture_output=True, text=True,
                         env=ros_subprocess_env, timeout=120)
    assert run.returncode == 2 and run.stdout == "", run
    (line,) = run.stderr.splitlines()
    assert line.startswith(f"gacc replay: error: {bag}: /world/state: ") and "RIHS01_9d930aff" in line, line
    assert "--by-bag-schema" in line


def test_by_bag_schema_republishes_an_old_bag_as_the_installed_type(tmp_path, probe, ros_subprocess_env):
    """--by-bag-schema: each message decoded by the bag's definition, sent as today's type: a
    subscriber of the installed WorldState gets every field the bag had, robot_counts empty."""
    from gacc_msgs.msg import WorldState

    from gacc_ros.interface import topics

    node, ex = probe
    bag = tmp_path / "old.mcap"
    states = _old_state_bag(bag)
    got = []  # subscribed before the player starts: its three volatile messages all count
    node.create_subscription(WorldState, topics.STATE, got.append, topics.state_qos())
    # two fresh participants can take a few seconds (the next discovery announcement) to meet
    proc = _replay([bag, "--by-bag-schema", "--delay", "8.0"], ros_subprocess_env)
    try:
        spin_until(ex, lambda: len(got) == 3 and proc.p.poll() is not None, 60)
    finally:
        proc.stop()
    assert proc.p.returncode == 0, proc.text()
    assert [(m.step, m.fitness, list(m.robot_placed), list(m.behaviour), list(m.robot_counts), m.header.stamp.sec)
            for m in got] == [(s["step"], s["fitness"], s["robot_placed"], [1, 2], [], s["step"]) for s in states]


# ---------------------------------------------------------------- item 3: TF that tf2 accepts

def test_no_frame_is_sent_twice_at_one_stamp_across_epoch_resets(tmp_path, probe, ros_subprocess_env):
    """A looping world of 5-step epochs: its clock carries on across each reset, and every
    (child frame, stamp) pair on /tf comes once (tf2 drops a repeat as TF_REPEATED_DATA)."""
    from collections import Counter

    from tf2_msgs.msg import TFMessage

    from gacc_ros.interface import tf

    node, ex = probe
    params = tmp_path / "world.yaml"
    params.write_text(yaml.safe_dump({"/**": {"ros__parameters": {
        "env": "1", "robots": 3, "epochs": 2, "iterations": 5, "seed": 4, "mode": "free", "rate_hz": 100.0,
        "autostart": True, "loop": True, "start_timeout": 0.0, "state_every": 1, "markers_every": 0}}}))
    world = Proc([sys.executable, "-m", "gacc_ros.nodes.world_node", "--ros-args", "--params-file", str(params),
                  "-r", "__ns:=/tf_reset"], ros_subprocess_env)
    pairs = []
    node.create_subscription(TFMessage, tf.TF, lambda m: pairs.extend(  # the default convention: the one /tf
        (t.child_frame_id, t.header.stamp.sec * 10**9 + t.header.stamp.nanosec) for t in m.transforms), tf.qos())
    try:  # 41 stamps seen: 8 resets crossed, however late the probe joined a world already looping
        assert spin_until(ex, lambda: len({s for _, s in pairs}) >= 41, 120), world.text()[-2000:]
    finally:
        assert world.stop() == 0, world.text()[-2000:]
    repeated = {p: k for p, k in Counter(pairs).items() if k > 1}
    assert repeated == {}, sorted(repeated)[:5]
    arrived = [s for c, s in pairs if c == "tf_reset/robot_0/base_link"]
    assert arrived == sorted(arrived) and len(arrived) >= 40  # the clock never went back at a reset
    assert {c for c, _ in pairs} == {"tf_reset/world"} | {f"tf_reset/robot_{i}/{f}" for i in range(3)
                                                          for f in ("odom", "base_link")}


# ---------------------------------------------------------------- item 5: discovery and domain as set

def _children(pid: int) -> list[int]:
    try:
        return [int(c) for c in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
    except OSError:
        return []


def test_an_exported_discovery_range_reaches_the_nodes(ros_subprocess_env):
    """`gacc graph` passes the user's ROS_AUTOMATIC_DISCOVERY_RANGE on instead of its own
    LOCALHOST (OFF here, so this test still never reaches the network): the world node's
    environment, read from /proc, has it, and the exported domain."""
    env = {**ros_subprocess_env, "ROS_AUTOMATIC_DISCOVERY_RANGE": "OFF", "ROS_DOMAIN_ID": "37"}
    graph = Proc([sys.executable, "-m", "gacc_ros.cli", "graph", "--params", str(ROOT / "config" / "graph.yaml"),
                  "--only", "world_node"], env)
    try:
        deadline = time.monotonic() + 60
        while not _children(graph.p.pid) and time.monotonic() < deadline and graph.p.poll() is None:
            time.sleep(0.05)
        (child,) = _children(graph.p.pid)
        assert graph.wait_for("world: env 1", 120), graph.text()[-2000:]  # the node runs under it
        # read once it runs: between fork and exec (its preexec_fn) a child still holds the parent's environment
        environ = dict(kv.split("=", 1) for kv in Path(f"/proc/{child}/environ").read_text().split("\0") if "=" in kv)
    finally:
        graph.stop()
    assert (environ["ROS_AUTOMATIC_DISCOVERY_RANGE"], environ["ROS_DOMAIN_ID"]) == ("OFF", "37")


def test_a_killed_graph_takes_its_nodes_with_it(ros_subprocess_env):
    """`gacc graph` killed with SIGKILL, which it cannot catch: its world node still stops
    (rosenv.stopped_with_parent), instead of running on with no parent."""
    import os
    import signal

    graph = Proc([sys.executable, "-m", "gacc_ros.cli", "graph", "--params", str(ROOT / "config" / "graph.yaml"),
                  "--only", "world_node"], ros_subprocess_env)
    child = None
    try:
        assert graph.wait_for("world: env 1", 120), graph.text()[-2000:]
        (child,) = _children(graph.p.pid)
        os.kill(graph.p.pid, signal.SIGKILL)
        graph.p.wait(timeout=30)
        deadline = time.monotonic() + 60
        while (state := _state(child)) not in ("gone", "Z") and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        graph.stop()
        if child is not None and _state(child) not in ("gone", "Z"):
            os.kill(child, signal.SIGKILL)  # the failure is reported below, and leaves nothing running
    assert state in ("gone", "Z"), state  # it exited (a zombie until its new parent reaps it)


def _state(pid: int) -> str:
    """A process's state letter from /proc (R, S, Z, ...), or "gone"."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return "gone"


@pytest.mark.parametrize("how", ["--domain", "ROS_DOMAIN_ID"])
def test_a_domain_id_out_of_range_is_one_line_and_exit_2(how, ros_subprocess_env):
    import subprocess

    args, env = ["--domain", "150"] if how == "--domain" else [], {**ros_subprocess_env}
    if how == "ROS_DOMAIN_ID":
        env["ROS_DOMAIN_ID"] = "150"
    run = subprocess.run([sys.executable, "-m", "gacc_ros.cli", "graph", "--params", str(ROOT / "config" / "graph.yaml"),
                          *args], capture_output=True, text=True, env=env, timeout=60)
    assert run.returncode == 2 and run.stdout == "", run
    (line,) = run.stderr.splitlines()
    assert line.startswith("gacc graph: error: ") and "150" in line and "0..101" in line.replace("[0, 101]", "0..101")


# ---------------------------------------------------------------- item 6: parameters

def _call(node, ex, srv_type, name, request):
    client = node.create_client(srv_type, name)
    assert client.wait_for_service(timeout_sec=60), name
    future = client.call_async(request)
    assert spin_until(ex, future.done, 30), name
    node.destroy_client(client)
    return future.result()


def describe(node, ex, target: str) -> dict:
    """name -> ParameterDescriptor of every parameter the node declares (ListParameters, then
    DescribeParameters: what `ros2 param describe` shows)."""
    from rcl_interfaces.srv import DescribeParameters, ListParameters

    names = list(_call(node, ex, ListParameters, f"{target}/list_parameters", ListParameters.Request()).result.names)
    res = _call(node, ex, DescribeParameters, f"{target}/describe_parameters", DescribeParameters.Request(names=names))
    return {d.name: d for d in res.descriptors}


def test_every_node_declares_what_it_uses_with_ranges_and_allowed_values(tmp_path, probe, ros_subprocess_env):
    """The five nodes, each started as a user would (the graph's from the shipped params file,
    whose shared section also holds the evolution's genotypes_per_population): every integer and
    double parameter has a range, every parameter with a fixed set of values names them, and
    the world declares no evolution parameter."""
    from rcl_interfaces.msg import ParameterType

    from gacc_ros.io import weights as weights_io

    node, ex = probe
    weights = tmp_path / "w.json"
    import numpy as np

    weights_io.save_team(weights, np.zeros((3, 4, 24)), {"method": "cone", "env": "1", "generation": 0, "seed": 0,
                                                          "fitness": 0.0})
    graph = ["--params-file", str(ROOT / "config" / "graph.yaml"), "-r", "__ns:=/params_test"]
    runs = {
        "world_node": ["gacc_ros.nodes.world_node", *graph],
        "controller_0": ["gacc_ros.nodes.controller_node", *graph, "-r", "__node:=controller_0"],
        "evolution_manager": ["gacc_ros.nodes.evolution_manager", *graph, "-p", "evaluator:=embedded",
                              "-p", "generations:=1000", "-p", "iterations:=100000"],
        "robot_controller": ["gacc_ros.nodes.robot_controller", "--params-file", str(ROOT / "config" / "epuck2.yaml"),
                             "-r", "__ns:=/params_test", "-p", f"weights_file:={weights}"],
        "standin_robot": ["gacc_ros.nodes.standin_robot", "-r", "__ns:=/params_test"],
    }
    procs = {name: Proc([sys.executable, "-m", args[0], "--ros-args", *args[1:]], ros_subprocess_env)
             for name, args in runs.items()}
    try:
        described = {name: describe(node, ex, f"/params_test/{name}") for name in runs}
    finally:
        for p in procs.values():
            p.stop()
    numeric = (ParameterType.PARAMETER_INTEGER, ParameterType.PARAMETER_DOUBLE)
    unranged = sorted(f"{n}.{k}" for n, ds in described.items() for k, d in ds.items()
                      if d.type in numeric and not (d.integer_range or d.floating_point_range))
    assert unranged == []
    constraints = {f"{n}.{k}": described[n][k].additional_constraints for n, k in
                   [("world_node", "mode"), ("evolution_manager", "evaluator"), ("evolution_manager", "method"),
                    ("robot_controller", "carrying_type")]}
    assert constraints["world_node.mode"] == "one of 'lockstep', 'free'"
    assert constraints["evolution_manager.evaluator"] == "one of 'graph', 'embedded'"
    assert "'cone'" in constraints["evolution_manager.method"] and "'ccga'" in constraints["evolution_manager.method"]
    assert constraints["robot_controller.carrying_type"] == "one of 'bool', 'uint8'"
    evolution = {"mutation_prob", "generations", "cauchy_scale", "genotypes_per_population", "elite_fraction"}
    assert evolution & set(described["world_node"]) == set()
    assert evolution <= set(described["evolution_manager"])
    assert {"iterations", "iteration_dt", "arena_size", "mode"} <= set(described["world_node"])
    assert set(described["controller_0"]) - {"use_sim_time", "start_type_description_service"} == \
        {"robot_ids", "weights_file", "kernel"}  # kernel: whose logistic the network computes


def test_a_zero_physics_rate_is_one_line_and_exit_2(ros_subprocess_env):
    import subprocess

    run = subprocess.run([sys.executable, "-m", "gacc_ros.nodes.standin_robot", "--ros-args", "-p",
                          "physics_rate_hz:=0.0"], capture_output=True, text=True, env=ros_subprocess_env, timeout=60)
    assert run.returncode == 2, run
    (line,) = run.stderr.splitlines()
    assert line.startswith("standin_robot: error: parameter 'physics_rate_hz'"), line


# ---------------------------------------------------------------- item 9: one time base per bag

def _stamp_ns(stamp) -> int:
    return stamp.sec * 10**9 + stamp.nanosec


def test_a_gacc_evolve_bag_stamps_every_message_with_its_clock(tmp_path, ros_subprocess_env):
    """`gacc evolve` records on sim time: in each recorded lifetime (the second starts where the
    first ended) every header on /world/state, sensors, commands and /tf is the log time, which
    is the /clock of that step."""
    import subprocess

    from gacc_ros.io.bag_reader import read_messages

    out = tmp_path / "run"
    run = subprocess.run([sys.executable, "-m", "gacc_ros.cli", "evolve", "--method", "cone", "--env", "1", "--team", "3",
                          "--generations", "2", "--epochs", "1", "--iterations", "20", "--genotypes-per-population",
                          "2", "--record-every", "1", "--seed", "1", "--out", str(out), "--quiet"],
                         capture_output=True, text=True, env=ros_subprocess_env, timeout=600)
    assert run.returncode == 0, run.stderr[-3000:]
    clock, off, lifetimes = None, [], 0
    for topic, _, t, m in read_messages(out / "bag"):
        if topic == "/clock":
            clock = _stamp_ns(m.clock)
            off += [] if clock == t else [(topic, t, clock)]
            continue
        if topic == "/world/state" and m.step == 0:
            lifetimes += 1
        stamps = [_stamp_ns(x.header.stamp) for x in m.transforms] if topic == "/tf" else \
            [_stamp_ns(m.header.stamp)] if hasattr(m, "header") and topic != "/world/markers" else []
        off += [(topic, t, s) for s in stamps if (s, s) != (t, clock)]
    assert lifetimes == 2
    assert off == [], off[:5]


def test_the_managers_bag_logs_the_worlds_sim_time_under_use_sim_time(tmp_path, ros_workspace, ros_subprocess_env):
    """The manager logs each message at receipt on its node's clock, as rosbag2 does: with
    use_sim_time that is the world's /clock, so each recorded /world/state's log time is its
    stamp, give or take the few steps by which the clock's and the state's callbacks may
    overtake each other under load (wall time would be 56 years off)."""
    import subprocess

    from gacc_ros.io.bag_reader import read_messages
    from tests.test_graph import write_params

    bag = tmp_path / "bag"
    params = write_params(tmp_path / "graph.yaml", iterations=20, manager={"bag": str(bag)})
    run = subprocess.run([sys.executable, "-m", "gacc_ros.cli", "graph", "--params", str(params), "--use-sim-time"],
                         env=ros_subprocess_env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-3000:]
    logged = [(t, _stamp_ns(m.header.stamp)) for _, _, t, m in read_messages(bag, topics=["/world/state"])]
    assert len(logged) >= 40
    assert max(abs(t - s) for t, s in logged) <= 10**9, logged[:5]  # 10 steps of iteration_dt 0.1 s
    assert [t for t, _ in logged] == sorted(t for t, _ in logged)  # receipt on one clock


# ---------------------------------------------------------------- item 4: the TF conventions

def test_both_tf_conventions_give_one_tree_with_odom_frames(tmp_path, probe, ros_subprocess_env):
    """Default (global): a world in /teamT sends on the one /tf, frames prefixed, under the common
    root `world`, and nothing on /teamT/tf. namespaced: a world in /teamN sends on /teamN/tf with
    plain frames. Both: world -> robot_i/odom (identity) -> robot_i/base_link, and the world
    state names the same fixed frame."""
    from gacc_msgs.msg import WorldState
    from tf2_msgs.msg import TFMessage

    from gacc_ros.interface import tf, topics

    node, ex = probe
    params = tmp_path / "world.yaml"
    params.write_text(yaml.safe_dump({"/**": {"ros__parameters": {
        "env": "1", "robots": 2, "iterations": 100000, "mode": "free", "rate_hz": 50.0, "autostart": True,
        "start_timeout": 0.0, "state_every": 1, "markers_every": 0}}}))
    got = {name: [] for name in ("/tf", "/teamT/tf", "/teamN/tf")}
    for name, msgs in got.items():
        node.create_subscription(TFMessage, name, lambda m, msgs=msgs: msgs.append(
            [(t.header.frame_id, t.child_frame_id, t.transform.translation.x) for t in m.transforms]), tf.qos())
    states = {}
    for ns in ("teamT", "teamN"):
        node.create_subscription(WorldState, f"/{ns}/world/state", lambda m, ns=ns: states.setdefault(ns, m),
                                 topics.state_qos())
    worlds = [Proc([sys.executable, "-m", "gacc_ros.nodes.world_node", "--ros-args", "--params-file", str(params),
                    "-r", f"__ns:=/{ns}", *extra], ros_subprocess_env)
              for ns, extra in (("teamT", []), ("teamN", ["-p", "tf_convention:=namespaced"]))]
    try:
        assert spin_until(ex, lambda: len(got["/tf"]) > 5 and len(got["/teamN/tf"]) > 5 and len(states) == 2, 120), \
            "".join(w.text()[-1500:] for w in worlds)
    finally:
        for w in worlds:
            assert w.stop() == 0, w.text()[-2000:]
    links = lambda msgs: [(p, c) for p, c, _ in msgs[-1]]  # noqa: E731
    assert links(got["/tf"]) == [("world", "teamT/world")] + [("teamT/world", f"teamT/robot_{i}/odom") for i in (0, 1)] \
        + [(f"teamT/robot_{i}/odom", f"teamT/robot_{i}/base_link") for i in (0, 1)]
    assert got["/teamT/tf"] == []
    assert links(got["/teamN/tf"]) == [("world", f"robot_{i}/odom") for i in (0, 1)] + \
        [(f"robot_{i}/odom", f"robot_{i}/base_link") for i in (0, 1)]
    assert [x for _, _, x in got["/teamN/tf"][-1][:2]] == [0.0, 0.0]  # odom is world: no drift in simulation
    assert (states["teamT"].header.frame_id, states["teamN"].header.frame_id) == ("teamT/world", "world")
