"""Commands that forgive: a bag after --topics, a mistyped flag answered by its subcommand with
the close match, output paths refused before any work, a report pointed at what it needs, and
a parser that starts without compiling anything."""

from __future__ import annotations

import subprocess
import sys

import pytest

from gacc_ros.cli import main
from tests.generated_msgs import ROOT

pytestmark = [pytest.mark.fast]

SAMPLE = ROOT / "bags" / "sample"


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_building_the_parser_imports_no_numba():
    code = ("import sys; from gacc_ros.cli import build_parser; build_parser(); "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('numba', 'llvmlite', 'matplotlib')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.strip().splitlines()[-1] == "[]", out.stdout


def test_the_parsers_method_names_are_the_registrys():
    from gacc_ros.cli._args import METHODS
    from gacc_ros.evolution import registry

    assert list(METHODS) == registry.names()


def test_the_bag_may_follow_topics(capsys):
    assert main(["replay", "--rate", "50", "--topics", "/nope", "/also-nope", str(SAMPLE)]) == 2
    line = _one_line(capsys)  # the bag was read: its topics are what is refused
    assert "no topic(s) /also-nope, /nope in the bag" in line, line
    assert main(["replay", "--topics", "/world/state"]) == 2
    assert "required: bag" in _one_line(capsys)


def test_a_mistyped_flag_points_to_its_subcommand_and_the_close_match(capsys):
    assert main(["evolve", "--generatons", "5"]) == 2
    line = _one_line(capsys)
    assert line.startswith("gacc evolve: error: unrecognized arguments: --generatons 5"), line
    assert "did you mean --generations?" in line and "(see gacc evolve --help)" in line, line
    assert main(["render", str(SAMPLE), "--out", "x.png", "--lifetme", "1"]) == 2
    assert "did you mean --lifetime?" in _one_line(capsys)


def test_a_report_without_results_says_to_run_an_experiment(capsys, tmp_path):
    (tmp_path / "run").mkdir()
    assert main(["report", str(tmp_path / "run"), "--out", str(tmp_path / "report")]) == 2
    line = _one_line(capsys)
    assert "gacc experiment" in line and "config/experiment_tiny.yaml" in line, line
    assert not (tmp_path / "report").exists()


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "r"
    assert main(["evolve", "--method", "cone", "--env", "1", "--team", "2", "--generations", "1", "--population", "4",
                 "--epochs", "1", "--iterations", "10", "--no-bag", "--quiet", "--out", str(out)]) == 0
    return out


# Every output flag of every command that writes: (argv, flag); @ is the test's folder, @/file a
# regular file, so @/file/x is a directory that cannot exist.
OUTPUTS = [
    (["simulate", "--env", "1", "--team", "2", "--controller", "heuristic", "--png", "@/file/x/a.png"], "--png"),
    (["render", str(SAMPLE), "--out", "@/file/x/a.png"], "--out"),
    (["render", str(SAMPLE), "--gif", "--out", "@/file/x/a.gif"], "--out"),
    (["export", "{run}", "--out", "@/file/x/team.json"], "--out"),
    (["evolve", "--method", "cone", "--env", "1", "--team", "2", "--out", "@/file/x"], "--out"),
    (["demo", "--generations", "1", "--out", "@/file/x"], "--out"),
    (["shape", "--out", "@/file/x"], "--out"),
    (["study", "--out", "@/file/x"], "--out"),
    (["test-phase", "{run}", "--lifetimes", "1", "--out", "@/file/x"], "--out"),
    (["experiment", "--config", str(ROOT / "config" / "experiment_tiny.yaml"), "--out", "@/file/x"], "--out"),
    (["report", "@/results.csv", "--out", "@/file/x"], "--out"),
]


@pytest.mark.parametrize("argv, flag", OUTPUTS, ids=[" ".join(a[:2]) for a, _ in OUTPUTS])
def test_output_paths_are_checked_before_the_work(argv, flag, capsys, tmp_path, run_dir):
    (tmp_path / "file").write_text("a file, not a folder\n")
    (tmp_path / "results.csv").write_text("")
    args = [a.replace("@", str(tmp_path)).replace("{run}", str(run_dir)) for a in argv]
    assert main(args) == 2
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1 and f"{flag} {tmp_path}" in lines[0], lines
    assert "no such directory" in lines[0] or "is a file" in lines[0], lines
    assert out == ""  # nothing ran
    assert not (tmp_path / "missing").exists()


def test_a_missing_folder_is_created_for_a_file_as_for_a_folder(tmp_path, capsys):
    """One rule: --png FILE and --out FILE create a missing folder, as --out DIR does."""
    png = tmp_path / "new" / "deeper" / "arena.png"
    assert main(["simulate", "--env", "1", "--team", "1", "--iterations", "20", "--epochs", "1", "--png", str(png)]) == 0
    assert png.stat().st_size > 0
    gif = tmp_path / "other" / "a.gif"
    assert main(["render", str(SAMPLE), "--gif", "--every", "100", "--out", str(gif)]) == 0
    assert gif.stat().st_size > 0


def test_output_piped_into_a_reader_that_stops_early_is_no_error(ros_subprocess_env):
    """`gacc info BAG | head -1`: the closed pipe ends the command quietly, exit 0."""
    proc = subprocess.Popen([sys.executable, "-m", "gacc_ros.cli", "info", str(ROOT / "bags" / "sample")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=ros_subprocess_env)
    proc.stdout.close()  # the reader is gone before the first line, as `head` may be
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 0 and err == "", err
