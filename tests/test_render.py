"""Rendering world states: from the plain dict form, and from WorldState messages in a bag
(`gacc render`), also where gacc_msgs is not installed (decoded from the bag's schema)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from gacc_ros.analysis.render import TYPE_COLOURS, normalise, render_gif, render_png, world_state_from_msg
from gacc_ros.io.bag_writer import BagWriter

from tests.generated_msgs import GACC_CLI, ROOT, gm  # noqa: F401

pytestmark = [pytest.mark.fast, pytest.mark.usefixtures("compiled_kernels")]


def state(step: int = 0) -> dict:
    q = 12
    block_xy = np.column_stack([np.linspace(1, 9, q), np.linspace(9, 1, q)])
    block_xy[:3] = [(5.0, 5.0), (5.01, 5.0), (5.01, 5.01)]
    block_state = np.zeros(q, int)
    block_state[:3] = 2
    block_state[3] = 1
    return {
        "step": step, "robot_xy": [(2.0 + 0.1 * step, 3.0), (5.05, 5.05)],
        "robot_heading": [0.2 * step, np.pi / 2], "carrying": [3, -1],
        "block_xy": block_xy, "block_type": np.arange(q) % 2, "block_state": block_state,
        "structures": [[(0, 0, 0), (1, 0, 1), (1, 1, 0)]], "structure_anchors": [(5.0, 5.0)],
        "env": "env1", "epoch": 0, "fitness": 3.0,
    }


def colour_pixels(path: Path, hex_colour: str) -> int:
    rgb = np.array(Image.open(path).convert("RGB"))
    target = np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)])
    return int((np.abs(rgb.astype(int) - target).sum(axis=2) < 30).sum())


def test_png_from_dict_shows_both_block_types(tmp_path):
    out = tmp_path / "w.png"
    render_png(state(7), out)
    image = Image.open(out)
    assert image.format == "PNG" and image.size == (1000, 600)
    assert colour_pixels(out, TYPE_COLOURS[0]) > 20 and colour_pixels(out, TYPE_COLOURS[1]) > 20


def test_structure_cells_are_placed_from_their_anchor():
    s = normalise(state())
    cells = s["structures"][0]
    assert np.allclose(cells, [(5.0, 5.0, 0), (5.01, 5.0, 1), (5.01, 5.01, 0)])


def test_gif_has_one_frame_per_state(tmp_path):
    out = tmp_path / "life.gif"
    seen = []
    assert render_gif([state(k) for k in range(6)], out, fps=5, on_frame=lambda k, n: seen.append((k, n))) == 6
    image = Image.open(out)
    assert image.format == "GIF" and image.n_frames == 6 and image.size[0] >= 1000
    assert seen == [(k, 6) for k in range(1, 7)]  # progress after each frame


def test_every_structure_of_the_environment_is_drawn(tmp_path):
    import matplotlib.pyplot as plt

    from gacc_ros.analysis.render import _draw

    s = state()
    s["env"] = "4"  # 4 structures of 10 blocks; one started
    fig = plt.figure()
    _draw(fig, normalise(s))
    labels = [t.get_text() for ax in fig.axes for t in ax.texts if t.get_text().startswith("S")]
    plt.close(fig)
    assert labels == ["S1  3/10", "S2  0/10", "S3  0/10", "S4  0/10"]


def world_messages(n: int):
    for i in range(n):
        ws = gm.WorldState(step=i, env="env1", seed=3, epoch=0, fitness=float(i))
        ws.robots = [gm.RobotState(robot_id=r, pose=gm.Pose2D(x=2.0 + 0.2 * i, y=1.0 + r, theta=0.3),
                                   carried_block=(0 if r == 0 and i < 3 else -1)) for r in range(2)]
        ws.blocks = [gm.BlockState(block_id=b, type=1 + b % 2,
                                   pose=gm.Pose2D(x=5.0 + 0.01 * b, y=5.0),
                                   carried_by=(0 if b == 0 and i < 3 else -1),
                                   placed=(b > 0 and i >= 3), structure_id=-1) for b in range(3)]
        if i >= 3:
            ws.structures = [gm.Structure(structure_id=0, block_ids=[1, 2], block_types=[2, 1])]
        yield ws


def _bag_of_lifetimes(path, finals):
    """One recorded epoch per entry of finals (its fitness at the end), seeds 1, 2, ..."""
    with BagWriter(path) as w:
        w.add_topic("/world/state", "gacc_msgs/msg/WorldState")
        t = 0
        for k, final in enumerate(finals):
            for ws in world_messages(6):
                ws.seed, ws.fitness = k + 1, final * ws.step / 5
                w.write("/world/state", ws, t)
                t += 1_000_000


@pytest.mark.slow
def test_render_draws_the_fittest_recorded_lifetime_unless_asked(tmp_path):
    bag = tmp_path / "three"
    _bag_of_lifetimes(bag, [1.0, 5.0, 2.0])
    run = lambda *a: subprocess.run([sys.executable, "-c", GACC_CLI, "render", str(bag), *map(str, a)],  # noqa: E731
                                    env=child_env(), capture_output=True, text=True, timeout=120)
    r = run("--out", tmp_path / "best.png")
    assert r.returncode == 0, r.stderr
    assert "the fittest of the 3 recorded lifetime(s), 5 placed" in r.stdout, r.stdout
    r = run("--out", tmp_path / "first.png", "--lifetime", "0")
    assert r.returncode == 0 and "recorded lifetime 0, as asked" in r.stdout, r.stdout
    r = run("--out", tmp_path / "best.gif", "--gif", "--every", "4")
    assert r.returncode == 0, r.stderr
    assert "steps 0..5" in r.stdout and "frame 3/3" in r.stderr, (r.stdout, r.stderr)  # steps 0, 4 and the last, 5
    gif = Image.open(tmp_path / "best.gif")
    assert gif.n_frames == 3 and gif.size[0] >= 1000


def child_env(without_gacc_msgs: bool = False) -> dict:
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    env.setdefault("ROS_DOMAIN_ID", str(10 + os.getpid() % 80))
    paths = [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]
    if without_gacc_msgs:
        paths = [p for p in paths if not (Path(p) / "gacc_msgs").exists()]
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), *paths])
    return env


def test_render_command_draws_a_recorded_lifetime(tmp_path, capsys):
    bag = tmp_path / "life"
    if gm is None:  # without the interface package, no WorldState can be recorded here
        from std_msgs.msg import String

        with BagWriter(bag) as w:
            w.add_topic("/chatter", "std_msgs/msg/String")
            w.write("/chatter", String(data="x"), 1)
        r = subprocess.run([sys.executable, "-c", GACC_CLI, "render", str(bag), "--out", str(tmp_path / "x.png")],
                           env=child_env(), capture_output=True, text=True, timeout=60)
        assert r.returncode == 2 and "no WorldState topic" in r.stderr
        return
    msgs = list(world_messages(6))
    with BagWriter(bag) as w:
        w.add_topic("/world/state", "gacc_msgs/msg/WorldState")
        for k, msg in enumerate(msgs):
            w.write("/world/state", msg, 1_000_000 * k)
    d = world_state_from_msg(msgs[4])
    assert d["block_type"].tolist() == [0, 1, 0] and d["block_state"].tolist() == [0, 2, 2]
    assert np.allclose(d["structures"][0]["xy"], [(5.01, 5.0, 1), (5.02, 5.0, 0)])
    assert d["carrying"].tolist() == [-1, -1] and world_state_from_msg(msgs[0])["carrying"].tolist() == [0, -1]

    from gacc_ros.cli import main

    runs = {without: ([str(bag), "--out", str(tmp_path / f"s{without}.png"), "--step", "4"],
                      [str(bag), "--out", str(tmp_path / f"l{without}.gif"), "--gif"]) for without in (False, True)}
    for argv in runs[False]:  # with gacc_msgs: the command in this process
        assert main(["render", *argv]) == 0
    # without gacc_msgs: decoded from the bag's own schema, in a process that cannot import it
    both = f"import sys; from gacc_ros.cli import main; sys.exit(main({['render', *runs[True][0]]!r}) or main({['render', *runs[True][1]]!r}))"
    r = subprocess.run([sys.executable, "-c", both], env=child_env(True), capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    for without in (False, True):
        assert Image.open(tmp_path / f"s{without}.png").size == (1000, 600)
        assert Image.open(tmp_path / f"l{without}.gif").n_frames == 6
    assert main(["render", str(bag), "--out", str(tmp_path / "x.png"), "--step", "99"]) == 2
    assert "no step 99" in capsys.readouterr().err


def test_world_snapshot_without_anchors_spreads_structures(tmp_path):
    """The world's plain snapshot (gacc_ros.world.state.WorldState.world) has grid cells on an
    abstract grid and no anchors: each structure gets its own place in the zone."""
    s = state()
    del s["structure_anchors"]
    s["structures"] = [[(0, 0, 0), (1, 0, 1)], [(0, 0, 1)]]
    n = normalise(s)
    first, second = n["structures"]
    assert first[0, 0] < second[0, 0] and 4.5 < first[0, 0] < second[0, 0] < 5.5
    assert np.isclose(first[1, 0] - first[0, 0], 1.0 / 25)
    render_png(s, tmp_path / "w.png")
