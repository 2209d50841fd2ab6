"""kill -9 at 20 moments of one run, each session resuming the last: the finished run equals an
uninterrupted one bit for bit: checkpoint, best team, log and bags (every generation once).

Each session is a forked process running the user's command (`gacc evolve`, cli.main) that is
killed with SIGKILL: by the test at a random moment after it has made progress, or by itself at
an exact point we inject, so that the kills surely land inside a checkpoint write (before the
rename, half-written), between a bag flush and the checkpoint, halfway through a bag flush,
inside the log append and inside the log repair on resume. Forking keeps 20 sessions cheap
(no interpreter start-up, numba already loaded).
"""

from __future__ import annotations

import builtins
import json
import multiprocessing
import os
import signal
import time
from pathlib import Path

import numpy as np
import pytest

from gacc_ros.cli import main
from gacc_ros.errors import BagError
from gacc_ros.evolution.run import load_checkpoint
from gacc_ros.evolution.rundir import CHECKPOINT, LOG
from gacc_ros.io.bag_reader import read_messages
from gacc_ros.recording.bag_resume import bag_dirs
from gacc_ros.interface.topics import RUN, SUMMARY

pytestmark = [pytest.mark.slow, pytest.mark.usefixtures("compiled_kernels")]

GENS = 48
FRESH = ["evolve", "--method", "cone", "--env", "shape-1", "--team", "2", "--generations", str(GENS),
         "--epochs", "1", "--iterations", "40", "--population", "8", "--seed", "5", "--record-every", "2", "--quiet"]
KILLS = ["random", "checkpoint_rename", "checkpoint_half", "before_checkpoint", "bag_half", "log_append",
         "log_repair", "random", "checkpoint_half", "bag_half", "before_checkpoint", "checkpoint_rename",
         "log_append", "random", "bag_half", "checkpoint_half", "before_checkpoint", "log_repair", "random",
         "checkpoint_rename"]


def _die():
    os.kill(os.getpid(), signal.SIGKILL)


def _inject(kind: str, at: int) -> None:
    """In the child: SIGKILL itself at the at-th occurrence of the point `kind` names."""
    import gacc_ros.evolution.rundir as rundir
    import gacc_ros.io.atomic as atomic
    from gacc_ros.evolution.rundir import RunDir
    from gacc_ros.io.bag_writer import BagWriter

    count = {"n": 0}

    def hit() -> bool:
        count["n"] += 1
        return count["n"] == at

    if kind == "checkpoint_rename":
        real = atomic.os.replace

        def replace(src, dst):
            if Path(dst).name == CHECKPOINT and hit():
                _die()  # temp file whole, never renamed: a stale .checkpoint.npz.*.tmp stays
            real(src, dst)
        atomic.os.replace = replace
    elif kind in ("checkpoint_half", "log_repair"):
        real_write = atomic.write_atomic
        target = CHECKPOINT if kind == "checkpoint_half" else LOG

        def write_atomic(path, content):
            if Path(path).name == target and hit():
                def half(fh):
                    import io
                    buf = io.BytesIO()
                    content(buf) if callable(content) else buf.write(content.encode())
                    fh.write(buf.getvalue()[: len(buf.getvalue()) // 2])
                    fh.flush()
                    _die()
                return real_write(path, half)
            return real_write(path, content)
        atomic.write_atomic = write_atomic
    elif kind == "before_checkpoint":
        real_save = RunDir.write_checkpoint

        def write_checkpoint(self, run, state):
            if hit():
                _die()  # the generation is in the bag, not in the checkpoint
            real_save(self, run, state)
        RunDir.write_checkpoint = write_checkpoint
    elif kind == "bag_half":
        real_flush = BagWriter.flush

        def flush(self):
            if hit():
                real = self._file.write

                def write(data):
                    real(bytes(data)[: max(1, len(data) // 2)])
                    _die()
                self._file.write = write
            real_flush(self)
        BagWriter.flush = flush
    elif kind == "log_append":
        def open_(path, mode="r", *a, **k):
            fh = builtins.open(path, mode, *a, **k)
            if Path(path).name == LOG and "a" in mode and hit():
                real = fh.write

                def write(text):
                    real(text[: len(text) // 2])
                    fh.flush()
                    _die()
                fh.write = write
            return fh
        rundir.open = open_  # the module that appends the log line


def _session(argv, kind, at):
    os.environ["GACC_LOG_DIR"] = "/nonexistent-on-purpose"  # a crash would not hide as a log
    if kind != "random":
        _inject(kind, at)
    os._exit(main(argv))


def _lines(out: Path) -> int:
    try:
        return len((out / LOG).read_text().splitlines())
    except OSError:
        return 0


def _bag_contents(run_dir: Path) -> dict:
    """topic -> (log time, message) over all the run's bags, in time order; /gacc/run (one per
    session) aside. Messages are compared decoded, field by field: the CDR serializer leaves
    alignment padding bytes uninitialised, so two equal messages may differ there."""
    topics: dict = {}
    for bag in bag_dirs(run_dir):
        try:
            msgs = list(read_messages(bag, allow_truncated=True))
        except BagError:
            continue  # a session killed before its first header: no generation in it
        for topic, _, t_ns, msg in msgs:
            if topic != RUN:
                topics.setdefault(topic, []).append((t_ns, msg))
    return {t: sorted(v, key=lambda m: (m[0], repr(m[1]))) for t, v in topics.items()}


def _summaries(run_dir: Path) -> list[int]:
    gens = []
    for bag in bag_dirs(run_dir):
        try:
            gens += [int(m.generation) for _, _, _, m in read_messages(bag, [SUMMARY], allow_truncated=True)]
        except BagError:
            pass
    return gens


def _log(out: Path) -> list[dict]:
    rows = [json.loads(x) for x in (out / LOG).read_text().splitlines()]
    for r in rows:
        r.pop("seconds", None)  # wall time: the one value allowed to differ
    return rows


@pytest.fixture(scope="module")
def reference(tmp_path_factory, ros_workspace):
    out = tmp_path_factory.mktemp("uninterrupted") / "run"
    assert main(FRESH + ["--out", str(out)]) == 0
    return out


def test_twenty_kills_resume_bit_identical_bags_included(reference, tmp_path):
    out = tmp_path / "killed"
    ctx = multiprocessing.get_context("fork")
    rng = np.random.default_rng()
    # a random kill lands within one generation of a new log line: a longer wait may let a
    # session run to the end when generations are fast, and then nothing is killed
    per_generation = float(np.median([json.loads(x)["seconds"] for x in (reference / LOG).read_text().splitlines()]))
    sessions = []
    for i, kind in enumerate(KILLS):
        argv = FRESH + ["--out", str(out)] if i == 0 else ["evolve", "--resume", str(out), "--quiet"]
        at = 1 if kind == "log_repair" else int(rng.integers(1, 3))
        before = _lines(out)
        child = ctx.Process(target=_session, args=(argv, kind, at))
        child.start()
        if kind == "random":
            deadline = time.monotonic() + 60
            while _lines(out) <= before and child.is_alive() and time.monotonic() < deadline:
                time.sleep(0.005)
            time.sleep(float(rng.uniform(0.0, per_generation)))
            os.kill(child.pid, signal.SIGKILL)
        child.join(60)
        assert child.exitcode == -signal.SIGKILL, f"session {i} ({kind}): ended with {child.exitcode}, not killed"
        sessions.append((kind, at, int(load_checkpoint(out)["a_generation"]) if (out / CHECKPOINT).exists() else 0))
    done = sessions[-1][2]
    assert 0 < done < GENS, sessions
    assert main(["evolve", "--resume", str(out), "--quiet"]) == 0

    ref, got = load_checkpoint(reference), load_checkpoint(out)
    assert ref.keys() == got.keys()
    for key in ref:
        assert np.array_equal(ref[key], got[key]), key
    assert (reference / "best_team.json").read_bytes() == (out / "best_team.json").read_bytes()
    assert _log(reference) == _log(out)
    assert _summaries(out) == list(range(1, GENS + 1)), "each generation in the bags exactly once"
    want, have = _bag_contents(reference), _bag_contents(out)
    assert want.keys() == have.keys()
    for topic in want:
        assert want[topic] == have[topic], topic
    assert not list(out.glob(".*.tmp")), "stale temp files were not removed on resume"
    assert len(bag_dirs(out)) > 1
    # a killed session's bag has no footer: refused as it is, verified up to its last complete chunk
    first = bag_dirs(out)[0]
    assert main(["replay", "--verify", str(first)]) == 2
    assert main(["replay", "--verify", "--partial", str(first)]) == 0


def test_files_get_the_umask_mode(reference):
    mask = os.umask(0)
    os.umask(mask)
    for name in (CHECKPOINT, "best_team.json", LOG, "recording.json"):
        assert (reference / name).stat().st_mode & 0o777 == 0o666 & ~mask, name


def test_older_checkpoint_resumes_under_the_readings_of_its_day(reference, tmp_path):
    """A checkpoint written before a parameter existed takes params.RECORDED_BEFORE, not
    today's default; every stored value is still validated."""
    from gacc_ros import params as P
    from gacc_ros.errors import ConfigError
    from gacc_ros.evolution import checkpoint

    arrays = load_checkpoint(reference / CHECKPOINT)
    run = json.loads(str(arrays["run"]))

    def write(params: dict) -> Path:
        path = tmp_path / f"checkpoint_{len(params)}.npz"
        np.savez(path, **{**arrays, "run": np.array(json.dumps({**run, "params": params}))})
        return path

    # stagnation_signal stays: it sets the shape of CONE's adaptation state, which the check compares
    missing = [k for k in P.RECORDED_BEFORE if k != "stagnation_signal"]
    old = {k: v for k, v in run["params"].items() if k not in missing}
    got, _ = checkpoint.read(write(old))
    assert {k: got["params"][k] for k in missing} == {k: P.RECORDED_BEFORE[k] for k in missing}
    assert got["params"] == P.recorded(old)
    with pytest.raises(ConfigError, match="mutation_prob"):
        checkpoint.read(write({**old, "mutation_prob": 7.0}))
