"""Ctrl-C leads somewhere: an evolution interrupted as a terminal interrupts it (SIGINT to a
child whose SIGINT is at its default, as in a foreground job) says how to continue, keeps its
fittest team so far, and resumes bit-identical to an uninterrupted run, even when the
interrupt came before the first generation ended; `gacc shape --resume` continues an
interrupted shaping run with the settings it stored, and says when one is complete."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from gacc_ros.cli import main
from gacc_ros.evolution.run import load_checkpoint
from gacc_ros.evolution.rundir import CHECKPOINT, LOG

pytestmark = [pytest.mark.fast]

# first generation long enough (a second or more) for an interrupt to land inside it
RUN = ["evolve", "--method", "cone", "--env", "1", "--team", "3", "--generations", "4", "--epochs", "1",
       "--iterations", "400", "--population", "30", "--seed", "2", "--no-bag"]


def _foreground():
    """In the child: a process group of its own (a terminal's foreground job), SIGINT at its default."""
    os.setpgid(0, 0)
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _as_a_terminal(*args) -> subprocess.Popen:
    code = "import sys; from gacc_ros.cli import main; sys.exit(main(sys.argv[1:]))"
    return subprocess.Popen([sys.executable, "-c", code, *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=_foreground)


def _interrupt_at(proc: subprocess.Popen, ready) -> tuple[str, str]:
    """Read stderr until ready(line), then SIGINT; the rest of the output."""
    seen = []
    deadline = time.monotonic() + 300
    for line in proc.stderr:
        seen.append(line)
        if ready(line):
            break
        assert time.monotonic() < deadline and proc.poll() is None, "".join(seen)
    os.killpg(proc.pid, signal.SIGINT)  # as Ctrl-C: to every process of the job, workers included
    out, err = proc.communicate(timeout=120)
    return out, "".join(seen) + err


def _same_run(a, b) -> None:
    ca, cb = load_checkpoint(a / CHECKPOINT), load_checkpoint(b / CHECKPOINT)
    assert ca.keys() == cb.keys()
    for k in ca:
        assert np.array_equal(ca[k], cb[k]), k
    assert (a / "best_team.json").read_bytes() == (b / "best_team.json").read_bytes()


def test_ctrl_c_in_the_first_generation_resumes(tmp_path):
    ref, out = tmp_path / "ref", tmp_path / "run"
    assert main(RUN + ["--out", str(ref), "--quiet"]) == 0
    proc = _as_a_terminal(*RUN, "--out", out)
    _, err = _interrupt_at(proc, lambda line: "generation 1 to 4" in line)  # the header
    assert proc.returncode == 130, err
    assert f"interrupted; continue with: gacc evolve --resume {out}" in err, err
    assert int(load_checkpoint(out)["a_generation"]) == 0, "the interrupt did not land in the first generation"
    assert main(["evolve", "--resume", str(out), "--quiet"]) == 0
    _same_run(ref, out)


def test_ctrl_c_keeps_the_fittest_team_so_far(tmp_path):
    out = tmp_path / "run"
    proc = _as_a_terminal(*RUN, "--out", out)
    _, err = _interrupt_at(proc, lambda line: line.startswith("gen 2/4"))
    assert proc.returncode == 130, err
    best = out / "best_team.json"
    assert f"the fittest team so far: {best}" in err, err
    done = len((out / LOG).read_text().splitlines())
    meta = json.loads(best.read_text())["meta"]
    assert 2 <= done < 4 and meta["generation"] == done
    assert 1 <= meta["found_in_generation"] <= done
    assert main(["export", str(out), "--robot", "0", "--out", str(tmp_path / "r0.json")]) == 0


def test_ctrl_c_with_worker_processes_is_one_line(tmp_path):
    proc = _as_a_terminal(*RUN, "--workers", "2", "--out", tmp_path / "run")
    _, err = _interrupt_at(proc, lambda line: line.startswith("gen 2/4"))
    assert proc.returncode == 130, err
    assert "Traceback" not in err and err.strip().splitlines()[-1].startswith("gacc evolve: interrupted; "), err


def test_a_start_stopped_before_its_checkpoint_is_no_dead_end(tmp_path, capsys):
    out = tmp_path / "run"
    out.mkdir()
    (out / "recording.json").write_text("{}\n")  # what a start interrupted before its loop leaves
    assert main(["evolve", "--resume", str(out)]) == 2
    assert "stopped before its first checkpoint" in capsys.readouterr().err
    assert main(RUN[:7] + ["--iterations", "20", "--population", "4", "--generations", "1", "--out", str(out),
                           "--quiet"]) == 0
    assert "starting afresh" in capsys.readouterr().err


SHAPE = ["shape", "--shaping-generations", "2", "--shaping-population", "4", "--shaping-epochs", "1", "--iterations", "20",
         "--quiet"]


def test_shape_resume_after_an_interrupt_and_when_complete(tmp_path, capsys):
    out = tmp_path / "shape"
    assert main(SHAPE + ["--out", str(out)]) == 0
    shaped = (out / "shaped_controller.json").read_bytes()
    capsys.readouterr()
    assert main(SHAPE[:1] + ["--out", str(out), "--resume"]) == 0
    assert "is already complete" in capsys.readouterr().out
    # as an interrupt in task 7 leaves it: no shaped controller, task 7 unfinished
    (out / "shaped_controller.json").unlink()
    for f in (out / "task7-shape-7").iterdir():
        f.unlink()
    assert main(SHAPE[:1] + ["--out", str(out), "--resume", "--quiet"]) == 0, capsys.readouterr().err
    assert (out / "shaped_controller.json").read_bytes() == shaped
