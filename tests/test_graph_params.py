"""The shipped params files as a ROS 2 user runs them: under namespaces, with `-p` overrides.

- nodes/param_sources.py's model of rcl's precedence gives the values rclpy itself gives, for
  the shipped files and the documented command lines (and says where each came from);
- config/graph.yaml's graph started twice, in /teamA and /teamB of one domain (`gacc graph
  --namespace`, teamB's with --use-sim-time): each runs apart with the file's mode, robots,
  robot_ids and generations;
- the documented `-p` overrides beat the shipped file: a free-running autostarted world and a
  controller with a weights file in /teamC (frames prefixed 'teamC/'), a manager's out_dir.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import rclpy

from gacc_ros.io import weights as weights_io
from gacc_ros.nodes import param_sources
from tests.test_frames import probe  # noqa: F401 - the probe node fixture
from tests.test_graph import Proc

pytestmark = [pytest.mark.slow, pytest.mark.ros, pytest.mark.usefixtures("compiled_kernels")]

ROOT = Path(__file__).resolve().parent.parent
GRAPH = str(ROOT / "config" / "graph.yaml")
EPUCK = str(ROOT / "config" / "epuck2.yaml")

# (node name, ros args, key -> the value it must get)
CASES = [
    ("world_node", ["--params-file", GRAPH, "-r", "__ns:=/teamA"], {"mode": "lockstep", "robots": 3}),
    ("world_node", ["--params-file", GRAPH, "-r", "__ns:=/teamA", "-p", "mode:=free"], {"mode": "free", "env": "1"}),
    ("world_node", ["-p", "mode:=free", "--params-file", GRAPH], {"mode": "lockstep"}),  # -p first: the file wins
    ("controller_node", ["--params-file", GRAPH, "-r", "__node:=controller_0", "-r", "__ns:=/teamB",
                         "-p", "robot_ids:=[1,2]", "-p", "weights_file:=team.json"],
     {"robot_ids": [1, 2], "weights_file": "team.json"}),
    ("evolution_manager", ["--params-file", GRAPH, "-p", "out_dir:=runs/x"], {"out_dir": "runs/x", "generations": 2}),
    ("robot_controller", ["--params-file", EPUCK, "-r", "__ns:=/epuck1", "-p", "weights_file:=robot3.json"],
     {"weights_file": "robot3.json", "control_rate_hz": 10.0}),
]


@pytest.mark.parametrize("name,args,want", CASES)
def test_param_sources_give_what_rclpy_gives(name, args, want, ros_workspace):
    argv = ["prog", "--ros-args", *args]
    ctx = rclpy.Context()
    rclpy.init(args=argv, context=ctx)
    try:
        node = rclpy.create_node(name, context=ctx)
        got = {k: p.value for k, p in node._parameter_overrides.items()}
        fqn = node.get_fully_qualified_name()
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
    for key, value in want.items():
        assert (list(got[key]) if key == "robot_ids" else got[key]) == value, (key, got)
    model = {k: v for pattern, values in param_sources.entries(argv) if param_sources.pattern_matches(pattern, fqn)
             for k, (v, _) in values.items()}
    assert model == {k: (list(v) if k == "robot_ids" else v) for k, v in got.items()}
    line, warnings = param_sources.report(argv, fqn, {k: got[k] for k in want})
    for key in want:
        assert f"{key}=" in line
    assert bool(warnings) == (args[0] == "-p")  # a -p that lost is said so


def test_wildcards_match_as_rcl():
    match = param_sources.pattern_matches
    assert match("/**", "/world_node") and match("/**", "/a/b/world_node")
    assert match("/**/world_node", "/world_node") and match("/**/world_node", "/teamA/world_node")
    assert match("world_node", "/world_node") and not match("world_node", "/teamA/world_node")
    assert match("/*/world_node", "/teamA/world_node") and not match("/*/world_node", "/world_node")
    assert not match("/**/world_node", "/teamA/world_node_2")


def _subscribe(node, kind, names, qos):
    got = {name: [] for name in names}
    for name in names:
        node.create_subscription(kind, name, lambda m, name=name: got[name].append(m), qos)
    return got


def test_shipped_graph_runs_apart_in_two_namespaces(probe, ros_subprocess_env):
    from gacc_msgs.msg import GenerationSummary, LifetimeResult

    from gacc_ros.interface import topics

    node, ex = probe
    teams = ("teamA", "teamB")
    summaries = _subscribe(node, GenerationSummary, [f"/{t}/evolution/generation_summary" for t in teams]
                           + ["/evolution/generation_summary"], topics.latched_qos())
    lifetimes = _subscribe(node, LifetimeResult, [f"/{t}/evolution/lifetime" for t in teams]
                           + ["/evolution/lifetime"], topics.latched_qos())
    sim = {"teamA": [], "teamB": ["--use-sim-time"]}  # teamB's nodes on the clock of teamB's world
    graphs = {t: Proc([sys.executable, "-m", "gacc_ros.cli", "graph", "--params", GRAPH, "--namespace", f"/{t}",
                       *sim[t]], ros_subprocess_env) for t in teams}
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline and any(g.p.poll() is None for g in graphs.values()):
            ex.spin_once(timeout_sec=0.05)
        for _ in range(40):  # what is still in flight
            ex.spin_once(timeout_sec=0.05)
    finally:
        codes = {t: g.stop() for t, g in graphs.items()}
    logs = {t: g.text() for t, g in graphs.items()}
    for t in teams:
        assert codes[t] == 0, logs[t][-3000:]
        # the file's node sections, matched in the namespace
        assert f"[{t}.world_node]: parameters: mode='lockstep' ({GRAPH} [/**/world_node])" in logs[t], logs[t][-3000:]
        assert f"robots=3 ({GRAPH} [/**])" in logs[t]
        assert f"[{t}.controller_0]: parameters: robot_ids=[0, 1, 2] ({GRAPH} [/**/controller_0])" in logs[t]
        assert f"frame_prefix='{t}/' (default)" in logs[t]
        assert logs[t].count("use_sim_time=True (-p use_sim_time:=true)") == (3 if sim[t] else 0)
        other = "teamB" if t == "teamA" else "teamA"
        assert f"[{other}." not in logs[t]  # each graph's processes are its own
        gens = [m.generation for m in summaries[f"/{t}/evolution/generation_summary"]]
        assert gens == [1, 2], gens  # generations: 2, numbered from 1
        runs = lifetimes[f"/{t}/evolution/lifetime"]
        assert runs and all(m.robots == 3 for m in runs)
        # every robot commanded: its namespace's controller_0 got the weights of robots 0, 1, 2
        assert all(max(m.faults) < 50 for m in runs), [list(m.faults) for m in runs]
    assert summaries["/evolution/generation_summary"] == [] and lifetimes["/evolution/lifetime"] == []


def test_documented_overrides_beat_the_shipped_file(probe, ros_subprocess_env, tmp_path):
    from gacc_msgs.msg import MotorCommand, WorldState
    from tf2_msgs.msg import TFMessage

    from gacc_ros.interface import topics

    node, ex = probe
    team = tmp_path / "best_team.json"
    weights_io.save_team(team, np.random.default_rng(3).uniform(-1, 1, (3, 4, 24)), {"method": "cone", "env": "1", "generation": 0, "seed": 0, "fitness": 0.0})
    out = tmp_path / "run"
    states = _subscribe(node, WorldState, ["/teamC/world/state"], 100)
    commands = _subscribe(node, MotorCommand, [f"/teamC/robot_{i}/motor_cmd" for i in range(3)], 100)
    frames = _subscribe(node, TFMessage, ["/tf"], 100)  # the default convention: one /tf, prefixed frames
    ros = [sys.executable, "-m"]
    procs = {
        "world": Proc(ros + ["gacc_ros.nodes.world_node", "--ros-args", "--params-file", GRAPH, "-r", "__ns:=/teamC",
                             "-p", "mode:=free", "-p", "autostart:=true", "-p", "loop:=true", "-p", "rate_hz:=50.0"],
                      ros_subprocess_env),
        "controller": Proc(ros + ["gacc_ros.nodes.controller_node", "--ros-args", "--params-file", GRAPH,
                                  "-r", "__node:=controller_0", "-r", "__ns:=/teamC", "-p", f"weights_file:={team}"],
                           ros_subprocess_env),
        "manager": Proc(ros + ["gacc_ros.nodes.evolution_manager", "--ros-args", "--params-file", GRAPH,
                               "-p", f"out_dir:={out}", "-p", "evaluator:=embedded",
                               "-p", "generations:=100000"], ros_subprocess_env),  # alive until discovered, then stopped
    }
    offered = {}  # topic -> the QoS its live publisher offers, as discovery reports it
    live = [f"/teamC{t}" for t in ("/world/markers", "/world/state", "/clock", "/robot_0/sensors",
                                   "/robot_0/motor_cmd")] + ["/tf", "/evolution/generation_summary", "/evolution/lifetime"]
    try:
        deadline = time.monotonic() + 180
        while time.monotonic() < deadline and not (all(len(c) > 20 for c in commands.values())
                                                   and len(offered) == len(live)):
            assert procs["manager"].p.poll() is None, procs["manager"].text()[-3000:]
            ex.spin_once(timeout_sec=0.05)
            for name in live:
                infos = node.get_publishers_info_by_topic(name)
                if infos and name not in offered:
                    offered[name] = infos[0].qos_profile
    finally:
        codes = {k: p.stop() for k, p in procs.items()}
    assert codes["manager"] == 130, procs["manager"].text()[-3000:]  # stopped by SIGINT, as a user would
    text = {k: p.text() for k, p in procs.items()}
    assert "world: env 1, 3 robots, 100 iterations, free mode" in text["world"], text["world"][-3000:]
    assert "mode='free' (-p mode:=free)" in text["world"]
    assert f"weights for [0, 1, 2] from {team}" in text["controller"], text["controller"][-3000:]
    assert f"weights_file='{team}' (-p weights_file:={team})" in text["controller"]
    assert all(len(c) > 20 for c in commands.values()), {k: len(v) for k, v in commands.items()}
    assert states["/teamC/world/state"][-1].header.frame_id == "teamC/world"
    tf = [f for f in frames["/tf"] if f.transforms[0].child_frame_id == "teamC/world"][-1].transforms
    assert [(t.header.frame_id, t.child_frame_id) for t in tf] == [("world", "teamC/world")] + \
        [("teamC/world", f"teamC/robot_{i}/odom") for i in range(3)] + \
        [(f"teamC/robot_{i}/odom", f"teamC/robot_{i}/base_link") for i in range(3)]
    # what a bag records for each topic (topics.offered_qos) is what its publisher offers
    assert set(offered) == set(live), sorted(offered)
    for name, qos in offered.items():
        want = topics.offered_qos(name.removeprefix("/teamC"))
        assert (qos.durability, qos.reliability) == (want.durability, want.reliability), name
    assert offered["/teamC/world/markers"].durability.name == "TRANSIENT_LOCAL"
    lines = (out / "generations.jsonl").read_text().splitlines()
    assert lines and all(json.loads(line) for line in lines)  # the -p out_dir, readable after the stop


def test_the_launch_file_and_gacc_graph_read_the_shipped_file_alike(capsys):
    """What both start (gacc_ros.nodes.graph_plan; the launch file itself needs launch_ros,
    which has no wheel here: docs/graph.md)."""
    import yaml

    from gacc_ros.cli import main
    from gacc_ros.nodes import graph_plan

    data = yaml.safe_load(Path(GRAPH).read_text())
    assert graph_plan.processes(data) == [("world_node", "world_node"), ("controller_0", "controller_node"),
                                          ("evolution_manager", "evolution_manager")]
    assert list(data)[-1] == "/**"  # last: so a -p after the file wins
    assert graph_plan.ros_args("controller_0", GRAPH, "teamA/", use_sim_time=True) == [
        "--ros-args", "--params-file", GRAPH, "-r", "__node:=controller_0", "-r", "__ns:=/teamA",
        "-p", "use_sim_time:=true", "-r", "/clock:=/teamA/clock"]
    assert graph_plan.ros_args("world_node", GRAPH) == ["--ros-args", "--params-file", GRAPH, "-r", "__node:=world_node"]
    assert main(["graph", "--params", GRAPH, "--namespace", "/team A"]) == 2
    assert capsys.readouterr().err.splitlines() == [
        "gacc graph: error: namespace 'team A': 'team A' is not a ROS name (letters, digits, _; no leading digit)"]
