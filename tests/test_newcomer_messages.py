"""What a newcomer meets: one rule for outputs (an earlier output is replaced only with --force,
a missing folder is created), folder messages that say what folder is wanted, and messages
that name the close match, the missing flag, the world used."""

from __future__ import annotations

from pathlib import Path

import pytest

from gacc_ros.cli import main

pytestmark = [pytest.mark.fast]

ROOT = Path(__file__).resolve().parents[1]
SAMPLE = ROOT / "bags" / "sample"
COMMITTED_RUN = ROOT / "docs" / "results" / "ten_epochs" / "runs" / "cone" / "env9" / "team20" / "run00"


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "r"
    assert main(["evolve", "--method", "cone", "--env", "1", "--team", "2", "--generations", "1", "--population", "4",
                 "--epochs", "1", "--iterations", "10", "--quiet", "--out", str(out)]) == 0
    return out


def _error(capsys, argv) -> str:
    assert main(argv) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    return lines[0]


@pytest.mark.parametrize("argv, outputs", [
    (["test-phase", "{run}", "--lifetimes", "2", "--out", "{tmp}"], ["test_rows.csv", "test_robots.csv"]),
    (["export", "{run}", "--robot", "1", "--out", "{tmp}/robot1.json"], ["robot1.json"]),
    (["render", str(SAMPLE), "--out", "{tmp}/a.png"], ["a.png"]),
    (["simulate", "--env", "1", "--team", "1", "--iterations", "20", "--epochs", "1", "--png", "{tmp}/b.png"], ["b.png"]),
])
def test_an_earlier_output_is_replaced_only_with_force(argv, outputs, run_dir, tmp_path, capsys):
    args = [a.replace("{run}", str(run_dir)).replace("{tmp}", str(tmp_path)) for a in argv]
    assert main(args) == 0
    before = {name: (tmp_path / name).read_bytes() for name in outputs}
    capsys.readouterr()
    line = _error(capsys, args)
    assert "holds earlier outputs" in line and "--force" in line and outputs[0] in line, line
    assert {name: (tmp_path / name).read_bytes() for name in outputs} == before
    assert main(args + ["--force"]) == 0


def test_test_phase_names_the_folder_it_wants(tmp_path, capsys):
    shaping = tmp_path / "shape"
    shaping.mkdir()
    (shaping / "shaping.json").write_text("{}\n")
    assert "a shaping run" in _error(capsys, ["test-phase", str(shaping)])
    line = _error(capsys, ["test-phase", str(SAMPLE)])
    assert "a bag, not a run directory" in line, line
    grid = ROOT / "docs" / "results" / "paper_length"
    line = _error(capsys, ["test-phase", str(grid)])
    assert "an experiment folder; give one of its runs, e.g. " + str(grid / "runs") in line, line
    assert "no checkpoint to resume from" not in line


def test_a_committed_result_run_can_be_test_phased(tmp_path, capsys):
    assert not (COMMITTED_RUN / "checkpoint.npz").exists()
    assert main(["test-phase", str(COMMITTED_RUN), "--lifetimes", "2", "--out", str(tmp_path)]) == 0
    assert "cone on env 9, 20 robots, 2 test lifetimes" in capsys.readouterr().out
    assert len((tmp_path / "test_rows.csv").read_text().splitlines()) == 1 + 2


def test_info_on_a_run_directory_points_at_its_bag(run_dir, capsys):
    line = _error(capsys, ["info", str(run_dir)])
    assert f"a run directory, not a bag; its bag: {run_dir / 'bag'}" in line, line


def test_a_mistyped_controller_gets_the_close_match_and_the_list(capsys):
    line = _error(capsys, ["simulate", "--env", "1", "--team", "2", "--controller", "heuristc"])
    assert "did you mean 'heuristic'?" in line and "dropper" in line, line


def test_render_to_a_gif_without_gif_says_so(tmp_path, capsys):
    line = _error(capsys, ["render", str(SAMPLE), "--out", str(tmp_path / "x.gif")])
    assert "needs --gif" in line, line


def test_simulate_says_its_world_and_ends_with_a_summary(capsys):
    assert main(["simulate", "--env", "1", "--team", "1", "--iterations", "20", "--epochs", "1"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith("env 1, 1 robot, heuristic controller, pymunk world, seed 0: fitness"), lines
    assert lines[-1].startswith("summary: ") and "by 1 robot (" in lines[-1] and "pymunk world" in lines[-1], lines
