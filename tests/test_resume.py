"""Checkpoints and resume: a run killed with SIGKILL at a random point and resumed with
`gacc evolve --resume` ends bit-identical to an uninterrupted run (docs/evolution.md)."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.evolution.run import load_checkpoint
from gacc_ros.evolution.rundir import CHECKPOINT, LOG
from gacc_ros.evolution.start import RunSpec, open_run, resume, start

pytestmark = [pytest.mark.fast, pytest.mark.usefixtures("compiled_kernels")]

GENS = 30
OVERRIDES = dict(epochs=1, iterations=1500, genotypes_per_population=24, generations=GENS)
TEAM = 6
# the user's own command, on a real environment, with the bag recording summaries only
CLI = ["evolve", "--env", "1", "--team", str(TEAM), "--generations", str(GENS), "--epochs", "1",
       "--iterations", "1500", "--population", "24", "--seed", "9", "--quiet", "--record-every", "0"]


def gacc(*args):
    return [sys.executable, "-c", "import sys; from gacc_ros.cli import main; sys.exit(main(sys.argv[1:]))", *args]


def log_lines(out):
    lines = [json.loads(x) for x in (Path(out) / LOG).read_text().splitlines()]
    for line in lines:
        line.pop("seconds", None)  # wall time (absent in lines restored from the checkpoint) is the one thing allowed to differ
    return lines


def assert_same_checkpoint(a, b):
    ca, cb = load_checkpoint(a), load_checkpoint(b)
    assert ca.keys() == cb.keys()
    for k in ca:
        assert np.array_equal(ca[k], cb[k]), k


@pytest.mark.slow
@pytest.mark.parametrize("method", ["cone", "ccga"])
def test_kill9_then_resume_is_bit_identical(tmp_path, method):
    ref = tmp_path / "ref"
    start(RunSpec(method, "1", TEAM, P.load(**OVERRIDES), 9, GENS), ref, progress=False)
    out = tmp_path / "killed"
    child = subprocess.Popen(gacc(*CLI, "--method", method, "--out", str(out)))
    # a random point in the run: after a random generation in the first half, a random
    # fraction of a millisecond-scale wait later (a fast machine runs a generation in ~15 ms)
    rng = np.random.default_rng()
    target, delay = int(rng.integers(1, GENS // 2 + 1)), float(rng.uniform(0.0, 0.005))
    deadline = time.monotonic() + 120
    while not (out / LOG).exists() or (out / LOG).read_text().count("\n") < target:
        assert child.poll() is None and time.monotonic() < deadline, f"child ended before generation {target}"
        time.sleep(0.001)
    time.sleep(delay)
    os.kill(child.pid, signal.SIGKILL)
    child.wait()
    done = int(load_checkpoint(out)["a_generation"])
    assert 0 < done < GENS, f"kill after generation {target} + {delay:.4f} s did not land mid-run ({done} generations)"
    rc = subprocess.run(gacc("evolve", "--resume", str(out), "--quiet", "--record-every", "0"),
                        capture_output=True, text=True)
    assert rc.returncode == 0, rc.stderr
    assert_same_checkpoint(ref / CHECKPOINT, out / CHECKPOINT)
    assert log_lines(out) == log_lines(ref)
    assert (out / "best_team.json").read_text() == (ref / "best_team.json").read_text()


def test_checkpoint_is_plain_data_and_log_is_repaired(tmp_path):
    params = P.load(**OVERRIDES)
    ref = tmp_path / "ref"
    start(RunSpec("cone-2", "synthetic", 3, params, 1, 5), ref, progress=False)
    part = tmp_path / "part"
    start(RunSpec("cone-2", "synthetic", 3, params, 1, 3), part, progress=False)
    with np.load(part / CHECKPOINT, allow_pickle=False) as data:  # would raise on object arrays
        assert int(data["a_generation"]) == 3 and all(data[k].dtype != object for k in data.files)
    # a kill between the checkpoint and the log line: the log lost its last line
    lines = (part / LOG).read_text().splitlines()
    (part / LOG).write_text("\n".join(lines[:2]) + "\n")
    resume(open_run(part), 5, progress=False)
    assert_same_checkpoint(ref / CHECKPOINT, part / CHECKPOINT)
    got, want = log_lines(part), log_lines(ref)
    assert got == want


def test_resume_without_checkpoint_is_a_clear_error(tmp_path):
    from gacc_ros.cli import main

    assert main(["evolve", "--resume", str(tmp_path)]) == 2


def test_start_or_resume_continues_its_own_run_and_refuses_another(tmp_path):
    from gacc_ros.errors import ConfigError
    from gacc_ros.evolution.start import start_or_resume

    params = P.load(**OVERRIDES)
    whole, part = tmp_path / "whole", tmp_path / "part"
    start(RunSpec("cone", "1", TEAM, params, 9, 3), whole, progress=False)
    start_or_resume(RunSpec("cone", "1", TEAM, params, 9, 2), part, progress=False)  # nothing there: starts
    start_or_resume(RunSpec("cone", "1", TEAM, params, 9, 3), part, progress=False)  # its checkpoint: resumes
    assert (part / LOG).read_text().count("\n") == 3
    ref, got = load_checkpoint(whole / CHECKPOINT), load_checkpoint(part / CHECKPOINT)
    assert all(np.array_equal(ref[k], got[k]) for k in ref if k != "run")
    with pytest.raises(ConfigError, match="seed 10 contradicts .*: it holds a run with seed 9"):
        start_or_resume(RunSpec("cone", "1", TEAM, params, 10, 4), part, progress=False)
