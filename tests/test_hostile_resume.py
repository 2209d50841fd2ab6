"""The files a resume (and `gacc test-phase`) reads, hostile, table-driven: each case is refused
with exit status 2 and one stderr line naming the file, no traceback, nothing changed. Also what
a kill can leave (a last log line cut short) still resumes, a finished run says so, and a
resumed `gacc demo` records with the demo's own settings.

The runs are tiny shaping-task runs through the real CLI entry point, in this process.
"""

from __future__ import annotations

import io
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from gacc_ros.cli import main
from gacc_ros.io.bag_reader import read_messages
from gacc_ros.interface.topics import LIFETIME

pytestmark = [pytest.mark.slow]

RUN = ["--env", "shape-1", "--team", "2", "--generations", "2", "--epochs", "1", "--iterations", "20",
       "--population", "4", "--seed", "3", "--quiet"]


def _with_run_record(ck: Path, **changes) -> None:
    with np.load(ck) as data:
        arrays = {k: data[k] for k in data.files}
    run = {**json.loads(str(arrays["run"])), **changes}
    buf = io.BytesIO()
    np.savez(buf, **{**arrays, "run": np.array(json.dumps(run))})
    ck.write_bytes(buf.getvalue())


def _edit_json(path: Path, **changes) -> None:
    path.write_text(json.dumps({**json.loads(path.read_text()), **changes}))


def _random_bytes(path: Path) -> None:
    path.write_bytes(np.random.default_rng(7).integers(0, 256, 2000, dtype=np.uint8).tobytes())


def _log_line_damaged(path: Path) -> None:
    lines = path.read_text().splitlines()
    path.write_text("{not json\n" + "\n".join(lines[1:]) + "\n")


def _log_too_long(path: Path) -> None:
    path.write_text(path.read_text() * 2)


# name -> (command, the file it damages, how), the file named in the refusal
CASES = {
    "log_of_another_method": ("resume", "generations.jsonl", lambda p, other: shutil.copy(other / p.name, p)),
    "log_random_bytes": ("resume", "generations.jsonl", lambda p, other: _random_bytes(p)),
    "log_damaged_line": ("resume", "generations.jsonl", lambda p, other: _log_line_damaged(p)),
    "log_ahead_of_checkpoint": ("resume", "generations.jsonl", lambda p, other: _log_too_long(p)),
    "run_record_version_99": ("resume", "checkpoint.npz", lambda p, other: _with_run_record(p, format_version=99)),
    "run_record_unknown_field": ("resume", "checkpoint.npz", lambda p, other: _with_run_record(p, note="x")),
    "recording_version_99": ("resume", "recording.json", lambda p, other: _edit_json(p, format_version=99)),
    "recording_unknown_field": ("resume", "recording.json", lambda p, other: _edit_json(p, every=3)),
    "best_team_version_99": ("resume", "best_team.json", lambda p, other: _edit_json(p, format_version=99)),
    "best_team_of_another_method": ("resume", "best_team.json", lambda p, other: shutil.copy(other / p.name, p)),
    "test_phase_best_team_of_another_method": ("test-phase", "best_team.json",
                                               lambda p, other: shutil.copy(other / p.name, p)),
    "test_phase_best_team_version_99": ("test-phase", "best_team.json",
                                        lambda p, other: _edit_json(p, format_version=99)),
    "test_phase_run_record_version_99": ("test-phase", "checkpoint.npz",
                                         lambda p, other: _with_run_record(p, format_version=99)),
}


@pytest.fixture(scope="module")
def runs(tmp_path_factory, ros_workspace):
    root = tmp_path_factory.mktemp("hostile_resume")
    assert main(["evolve", "--method", "cone", *RUN, "--out", str(root / "cone")]) == 0
    assert main(["evolve", "--method", "mesp", *RUN, "--no-bag", "--out", str(root / "mesp")]) == 0
    return root


def _tree(root: Path) -> dict:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_damaged_run_file_is_refused_in_one_line(runs, tmp_path, capsys, monkeypatch, name):
    command, filename, damage = CASES[name]
    run = tmp_path / "run"
    shutil.copytree(runs / "cone", run)
    damage(run / filename, runs / "mesp")
    before = _tree(run)
    monkeypatch.setenv("GACC_LOG_DIR", str(tmp_path / "crash-logs"))
    argv = (["evolve", "--resume", str(run), "--generations", "3", "--quiet"] if command == "resume"
            else ["test-phase", str(run), "--lifetimes", "2", "--out", str(tmp_path / "test")])
    rc = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2, err
    assert len(err) == 1 and "Traceback" not in err[0] and "internal error" not in err[0], err
    assert str(run / filename) in err[0], err[0]
    assert _tree(run) == before, "a refused resume changed the run"
    assert not (tmp_path / "crash-logs").exists()


def test_a_log_line_cut_short_by_a_kill_is_rebuilt(runs, tmp_path, capsys):
    run = tmp_path / "run"
    shutil.copytree(runs / "cone", run)
    log = run / "generations.jsonl"
    lines = log.read_text().splitlines()
    log.write_text(lines[0] + "\n" + lines[1][:25])  # the kill came while the last line was written
    assert main(["evolve", "--resume", str(run), "--generations", "3", "--quiet"]) == 0
    got = [json.loads(line) for line in log.read_text().splitlines()]
    assert [g["generation"] for g in got] == [1, 2, 3]
    assert got[1]["best"] == json.loads(lines[1])["best"]


def test_resuming_a_finished_run_says_it_was_complete(runs, tmp_path, capsys):
    run = tmp_path / "run"
    shutil.copytree(runs / "cone", run)
    assert main(["evolve", "--resume", str(run), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert f"the run in {run} was already complete (2 of 2 generations)" in out
    assert not (run / "bag_2").exists(), "a finished run started another bag"


def test_a_resumed_demo_records_with_the_demos_settings(tmp_path, capsys, monkeypatch, ros_workspace):
    """gacc demo records a lifetime every generations // 4 generations and in the last (its
    fittest team); its resume must too, the last being the resumed run's last."""
    from gacc_ros.cli import demo

    small = {"epochs": 1, "iterations": 20, "genotypes_per_population": 4}
    monkeypatch.setitem(demo.DEFAULT, "params", small)  # the demo's run, sized for a test
    out = tmp_path / "demo"
    main(["demo", "--out", str(out), "--generations", "8", "--workers", "1"])
    settings = json.loads((out / "recording.json").read_text())
    assert settings["record_every"] == 2 and settings["record_last"] is True
    assert main(["evolve", "--resume", str(out), "--generations", "12", "--quiet"]) == 0
    recorded = sorted({int(m.generation) for _, _, _, m in read_messages(out / "bag_2", topics=[LIFETIME])})
    assert recorded == [9, 11, 12], recorded  # with `gacc evolve`'s default (every generation) it would be 9..12
    # the resumed bag's sim time goes on from the first's, whose last lifetime (generation 8) was its last generation's
    first = max(t for _, _, t, _ in read_messages(out / "bag"))
    assert min(t for _, _, t, _ in read_messages(out / "bag_2") if t > 0) > first
