"""Recording an embedded evolution to MCAP and `gacc replay --verify`."""

import subprocess
import sys

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.evolution.start import RunSpec, start
from gacc_ros.io.bag_reader import read_messages
from gacc_ros.io.bag_writer import BagWriter
from gacc_ros.recording.recorder import CLOCK, LIFETIME, MARKERS, STATE, SUMMARY, EvolutionRecorder
from gacc_ros.recording.verify import verify_bag

pytestmark = [pytest.mark.fast]

PARAMS = P.merge(P.defaults(), {"epochs": 1, "iterations": 30, "genotypes_per_population": 8})


@pytest.fixture(scope="module")
def bag(tmp_path_factory, ros_workspace):
    out = tmp_path_factory.mktemp("run")
    rec = EvolutionRecorder(out / "bag", "cone", "1", 3, PARAMS, 5, record_every=1)
    try:
        start(RunSpec("cone", "1", 3, PARAMS, 5, 2), out, on_generation=rec.on_generation, progress=False)
    finally:
        rec.close()
    return out / "bag"


def test_bag_holds_summaries_lifetimes_and_trajectories(bag):
    topics = {}
    for topic, _, _, msg in read_messages(bag):
        topics.setdefault(topic, []).append(msg)
    assert [m.generation for m in topics[SUMMARY]] == [1, 2]
    assert len(topics[LIFETIME]) == 2
    assert len(topics[STATE]) == len(topics[MARKERS]) == 2 * 31  # I + 1 per recorded one-epoch lifetime
    assert {m.ns for m in topics[MARKERS][0].markers} >= {"arena", "zone", "blocks_a", "blocks_b", "robots"}
    assert len(topics["/robot_2/motor_cmd"]) == 2 * 30
    cmd = topics["/robot_0/motor_cmd"][0]
    assert cmd.action == int(np.argmax(cmd.outputs))


def test_clock_is_simulated_time(bag):
    stamps = [(m.clock.sec + m.clock.nanosec * 1e-9, t) for topic, _, t, m in read_messages(bag, [CLOCK])]
    assert stamps[1][0] - stamps[0][0] == pytest.approx(PARAMS["iteration_dt"])
    assert all(abs(s - t * 1e-9) < 1e-6 for s, t in stamps)  # bag time is sim time


def test_verify_passes_on_the_recorded_bag(bag):
    ok, message = verify_bag(bag)
    assert ok, message


def _altered_copy(src, dst):
    """Rewrite the bag with one robot of one world state moved by a millimetre."""
    from rclpy.serialization import serialize_message

    from gacc_ros.io.bag_reader import bag_info

    info = bag_info(src)
    with BagWriter(dst) as out:
        for topic in info.topics.values():
            out.add_topic(topic.name, topic.type_name)
        done = False
        for topic, _, t, msg in read_messages(src):
            if topic == STATE and not done and msg.step == 10:
                msg.robots[1].pose.x += 0.001
                done = True
            out.write(topic, serialize_message(msg), t)


def test_verify_fails_clearly_on_an_altered_trajectory(bag, tmp_path, ros_subprocess_env):
    _altered_copy(bag, tmp_path / "altered")
    ok, message = verify_bag(tmp_path / "altered")
    assert not ok and "step 10" in message and "robot 1" in message
    run = subprocess.run([sys.executable, "-m", "gacc_ros.cli", "replay", "--verify", str(tmp_path / "altered")],
                         capture_output=True, text=True, env=ros_subprocess_env)
    assert run.returncode == 1 and "MISMATCH" in (run.stdout + run.stderr)


def test_the_committed_sample_bag_re_simulates_exactly(ros_workspace):
    from pathlib import Path

    sample = Path(__file__).resolve().parents[1] / "bags" / "sample"
    ok, message = verify_bag(sample)
    assert ok, f"{message} (re-record bags/sample as bags/README.md says)"


def test_parameters_a_recorded_run_lacks_take_the_readings_it_ran_under():
    """A bag of an older version has no type_choice, assembly_rule, ...: it re-simulates
    with the readings of its day (params.RECORDED_BEFORE), not with today's defaults."""
    from gacc_ros import params as P

    old = {k: v for k, v in P.defaults().items() if k not in P.RECORDED_BEFORE}
    full = P.recorded(old)
    assert {k: full[k] for k in P.RECORDED_BEFORE} == P.RECORDED_BEFORE
    assert P.recorded({**old, "assembly_rule": 1})["assembly_rule"] == 1  # a recorded value wins


_FAULTS = """
import resource, sys, tempfile
from pathlib import Path
import numpy as np
from gacc_ros import params as P
from gacc_ros.io.bag_writer import BagWriter
from gacc_ros.recording.heap import keep_freed_memory
from gacc_ros.recording.recorder import record_lifetime
params = P.merge(P.defaults(), {"epochs": 1, "iterations": 400})
team = np.random.default_rng(0).uniform(-1, 1, (20, 4, 24))
faults = []
with BagWriter(Path(tempfile.mkdtemp()) / "bag", chunk_size=1 << 62, flush_interval_s=None) as bag:
    for _ in range(3):
        before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        record_lifetime(bag, "4", team, 1, params, 0, 0.0)
        bag.flush()
        faults.append(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
print(keep_freed_memory(), *faults)
"""


def test_a_recorded_lifetime_reuses_the_memory_of_the_one_before(ros_subprocess_env):
    """recording/heap.py: without it, each lifetime of this size page-faults in about 4000 fresh
    pages (16 MB: its batches and its chunk); with it, the third faults in almost none."""
    out = subprocess.run([sys.executable, "-c", _FAULTS], env=ros_subprocess_env, capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    kept, *faults = out.stdout.split()
    assert kept == "True"  # this machine's C library is glibc
    assert int(faults[-1]) < 400, faults
