"""No silent waits: a command that works for more than a few seconds says what it is doing
first (evolve's and shape's header, replay --verify's lifetimes, the demo's verifying and
drawing; the grid's Ray start is checked in tests/test_grid.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

from gacc_ros.cli import main

pytestmark = [pytest.mark.fast]

SAMPLE = Path(__file__).resolve().parents[1] / "bags" / "sample"
TINY = ["--epochs", "1", "--iterations", "20"]


def test_evolve_and_shape_begin_with_a_header(tmp_path, capsys):
    assert main(["evolve", "--method", "cone", "--env", "1", "--team", "2", "--generations", "2", "--population", "4",
                 *TINY, "--no-bag", "--out", str(tmp_path / "run")]) == 0
    err = capsys.readouterr().err.splitlines()
    assert err[0] == f"cone on env 1, 2 robots: generation 1 to 2, into {tmp_path / 'run'}", err
    assert main(["shape", "--shaping-generations", "1", "--shaping-population", "4", "--shaping-epochs", "1", *TINY,
                 "--out", str(tmp_path / "shape")]) == 0
    err = capsys.readouterr().err.splitlines()
    assert err[0].startswith("gacc shape: CONE on 7 shaping tasks (shape-1 .. shape-7), 1 generations each"), err
    assert err[1].startswith("cone on env shape-1, 2 robots: generation 1 to 1, into "), err


def test_replay_verify_says_which_lifetime_it_re_simulates(capsys):
    assert main(["replay", "--verify", str(SAMPLE)]) == 0
    out, err = capsys.readouterr()
    lines = err.splitlines()
    assert lines[0].startswith("gacc replay --verify: re-simulating recorded lifetime 1/2 (generation "), lines
    assert lines[1].startswith("gacc replay --verify: re-simulating recorded lifetime 2/2"), lines
    assert out.startswith("gacc replay --verify: OK")


def test_the_demo_says_it_verifies_and_draws(tmp_path, capsys, monkeypatch):
    from gacc_ros.cli import demo

    monkeypatch.setitem(demo.DEFAULT, "params", {"epochs": 1, "iterations": 20, "genotypes_per_population": 4})
    assert main(["demo", "--out", str(tmp_path / "demo"), "--generations", "2", "--workers", "1"]) == 0
    out = capsys.readouterr().out
    assert out.index("verifying the bag") < out.index("drawing fitness.png and arena.png") < out.index("fittest team:")
