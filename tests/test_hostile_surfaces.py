"""Hostile inputs on the newer surfaces, table-driven like tests/test_hostile_inputs.py (whose
sandbox, a finished run with its bag, this file shares): the live view's flags and bags,
`gacc shape`'s resume, `gacc study`, and OS faults on writes (a full disk, a file-size limit, a
read-only folder). Every case exits 2 with one stderr line naming the input, no traceback, no
"internal error", and leaves the inputs unchanged; a write fault also leaves no partial output
that a later resume or reader would trust.

Disk faults: a tmpfs of one page (ENOSPC) and a remounted read-only one (EROFS) where this
runs as root and may mount; RLIMIT_FSIZE (EFBIG) everywhere.
"""

from __future__ import annotations

import contextlib
import json
import os
import resource
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

from gacc_ros.cli import main
from test_hostile_inputs import sandbox, snapshot  # noqa: F401 - sandbox is a fixture

pytestmark = [pytest.mark.slow]

SHAPE = ["--shaping-generations", "1", "--shaping-population", "2", "--epochs", "1", "--iterations", "5", "--quiet"]
VIEW = ["--no-wait", "--port", "0", "--rate", "1e6"]


# ---------------------------------------------------------------- crafted inputs

def _bag(path: Path, write) -> None:
    from gacc_ros.io.bag_writer import BagWriter

    with BagWriter(path) as bag:
        write(bag)


def _run_bag(path: Path, **params) -> None:
    from gacc_ros.interface import messages

    def write(bag):
        bag.add_topic("/gacc/run", "std_msgs/msg/String")
        bag.write("/gacc/run", messages.json_string({"method": "cone", "params": params}), 0)
    _bag(path, write)


def _state_bag(path: Path, payload) -> None:
    def write(bag):
        bag.add_topic("/world/state", "gacc_msgs/msg/WorldState")
        bag.write("/world/state", payload, 0)
    _bag(path, write)


def _schema_bag(path: Path, name: str, text: bytes) -> None:
    """A bag whose only channel has this schema (written with mcap itself: ours checks names)."""
    from mcap.writer import Writer

    path.mkdir()
    with open(path / "x_0.mcap", "wb") as fh:
        w = Writer(fh)
        w.start(profile="ros2")
        sid = w.register_schema(name=name, encoding="ros2msg", data=text)
        cid = w.register_channel(topic="/chatter", message_encoding="cdr", schema_id=sid)
        w.add_message(cid, log_time=1, data=b"\x00\x01\x00\x00\x01\x00\x00\x00\x00", publish_time=1)
        w.finish()


def _crafted(root: Path) -> None:
    from rclpy.serialization import serialize_message
    from std_msgs.msg import String

    from gacc_ros.interface import messages

    _run_bag(root / "run_arena_1e308", arena_size=1e308)
    _run_bag(root / "run_zone_negative", zone_size=-5)
    _run_bag(root / "run_radius_nan", robot_radius=float("nan"))
    _run_bag(root / "run_zone_too_big", arena_size=2.0, zone_size=5.0)

    def backwards(bag):
        bag.add_topic("/chatter", "std_msgs/msg/String")
        for t in (5_000_000_000, 3_000_000_000):
            bag.write("/chatter", String(data="x"), t)
    _bag(root / "backwards", backwards)
    state = serialize_message(messages.world_state(0.0, "1", 0, 0, 0, 10, False, np.zeros((2, 3)), [0, 0], [-1, -1],
                                                   np.zeros((0, 4)), np.zeros(0, int), [], 0.0))
    _state_bag(root / "state_garbage", state[:4] + bytes(np.random.default_rng(3).integers(0, 256, 200, np.uint8)))
    _state_bag(root / "state_truncated", state[: len(state) // 2])
    nan = serialize_message(messages.world_state(0.0, "1", 0, 0, 0, 10, False, np.full((2, 3), np.nan), [0, 0],
                                                 [-1, -1], np.zeros((0, 4)), np.zeros(0, int), [], 0.0))
    _state_bag(root / "state_nan_poses", nan)

    def far(bag):  # one message 2^63 - 1 ns after the rest: the view would wait for ever
        bag.add_topic("/chatter", "std_msgs/msg/String")
        for t in (0, 1_000_000_000, 2**63 - 1):
            bag.write("/chatter", String(data="x"), t)
    _bag(root / "far_message", far)
    _schema_bag(root / "schema_bad_name", "not a type!", b"string data\n")
    _schema_bag(root / "schema_non_utf8", "std_msgs/msg/String", b"string \xff\xfe\n")
    _schema_bag(root / "schema_garbage", "std_msgs/msg/String", b"%%% nonsense [[[\n")
    (root / "empty").mkdir()
    (root / "afile").write_text("a plain file\n")
    logs = {"log_random": bytes(np.random.default_rng(4).integers(1, 256, 2000, np.uint8)),
            "log_not_json": b"{not json\n", "log_list": b"[1, 2]\n",
            "log_best_text": b'{"generation": 0, "best": "high"}\n',
            "log_generation_negative": b'{"generation": -1, "best": 1.0}\n',
            "log_best_nan": b'{"generation": 0, "best": NaN}\n'}
    for name, content in logs.items():
        (root / name).mkdir()
        (root / name / "generations.jsonl").write_bytes(content)


@pytest.fixture(scope="module")
def hostile(sandbox, tmp_path_factory):  # noqa: F811 - the shared fixture
    root = tmp_path_factory.mktemp("surfaces")
    _crafted(root)
    assert main(["shape", "--out", str(root / "shaped"), "--seed", "3", *SHAPE]) == 0
    return root


# ---------------------------------------------------------------- the table

VIEW_CASES = [
    ("view", "host_multicast", ["view", "@/run/bag", "--host", "224.0.0.1", *VIEW], "224.0.0.1"),
    ("view", "host_multicast_v6", ["view", "@/run/bag", "--host", "ff02::1", *VIEW], "ff02::1"),
    ("view", "host_mapped_multicast", ["view", "@/run/bag", "--host", "::ffff:224.0.0.1", *VIEW],
     "::ffff:224.0.0.1 (IPv4 224.0.0.1) is a multicast group"),
    ("view", "host_broadcast", ["view", "@/run/bag", "--host", "255.255.255.255", *VIEW], "255.255.255.255"),
    ("view", "host_not_an_address", ["view", "@/run/bag", "--host", "example.invalid", *VIEW], "--host"),
    ("view", "replay_host_multicast", ["replay", "--live", "@/run/bag", "--host", "239.1.2.3", *VIEW], "239.1.2.3"),
    ("view", "start_beyond_end", ["view", "@/run/bag", "--start", "100000", *VIEW], "--start 100000"),
    ("view", "replay_start_beyond_end", ["replay", "--live", "@/run/bag", "--start", "100000", *VIEW], "--start"),
]
for _name, _needle in (("run_arena_1e308", "arena_size"), ("run_zone_negative", "zone_size"),
                       ("run_radius_nan", "robot_radius"), ("run_zone_too_big", "zone_size"),
                       ("backwards", "backwards"), ("state_garbage", "/world/state"),
                       ("state_truncated", "/world/state"), ("schema_bad_name", "not a type!"),
                       ("schema_non_utf8", "UTF-8"), ("schema_garbage", "does not parse"),
                       ("state_nan_poses", "robot 0's pose (nan, nan) is not finite"),
                       ("far_message", "more than the limit of 1e+07 s")):
    VIEW_CASES.append(("bag", f"view_{_name}", ["view", f"%/{_name}", *VIEW], _needle))
    VIEW_CASES.append(("bag", f"replay_live_{_name}", ["replay", "--live", f"%/{_name}", *VIEW], _needle))

SHAPE_CASES = [
    ("shape", "resume_empty_folder", ["shape", "--out", "%/empty", "--resume"], "holds no shaping run"),
    ("shape", "resume_other_seed", ["shape", "--out", "%/shaped", "--resume", "--seed", "4"], "--seed 4"),
    ("shape", "resume_other_iterations", ["shape", "--out", "%/shaped", "--resume", "--iterations", "6"],
     "iterations"),
    ("shape", "resume_and_force", ["shape", "--out", "%/shaped", "--resume", "--force"], "--force"),
    ("shape", "same_command_twice", ["shape", "--out", "%/shaped", "--seed", "3", *SHAPE], "--resume"),
]

STUDY_CASES = [
    ("study", "robots_100000", ["study", "--out", "%/st", "--team-size", "100000"], "--team-size"),
    ("study", "robots_zero", ["study", "--out", "%/st", "--team-size", "0"], "--team-size"),
    ("study", "lifetimes_1e9", ["study", "--out", "%/st", "--lifetimes", "1000000000"], "--lifetimes"),
    ("study", "lifetimes_float", ["study", "--out", "%/st", "--lifetimes", "1e9"], "--lifetimes"),
    ("study", "robot_lifetimes", ["study", "--out", "%/st", "--team-size", "1000", "--lifetimes", "10000"],
     "--lifetimes"),
    ("study", "out_file", ["study", "--out", "%/afile"], "afile"),
    ("study", "env_unknown", ["study", "--out", "%/st", "--env", "99"], "99"),
    # what --reference-only does not read is refused, not ignored; a repeated row
    ("study", "reference_only_team", ["study", "--out", "%/st", "--reference-only", "--weights", "%/nan_team.json"],
     "--weights: not read with --reference-only"),
    ("study", "reference_only_runs", ["study", "--out", "%/st", "--reference-only", "--runs", "a=%/log_random"],
     "--runs: not read with --reference-only"),
    ("study", "reference_envs_repeat", ["study", "--out", "%/st", "--reference-only", "--reference-envs", "4", "4"],
     "--reference-envs: 4 4 repeats a value"),
    ("study", "reference_teams_repeat", ["study", "--out", "%/st", "--reference-only", "--reference-team-sizes", "20",
                                         "20"], "--reference-team-sizes: 20 20 repeats a value"),
] + [("study", name, ["study", "--out", "%/st", "--runs", f"a=%/{name}"], f"{name}/generations.jsonl")
     for name in ("log_random", "log_not_json", "log_list", "log_best_text", "log_generation_negative",
                  "log_best_nan")]

CASES = VIEW_CASES + SHAPE_CASES + STUDY_CASES


def _resolve(a: str, sandbox_dir: Path, root: Path) -> str:
    return a.replace("@/", f"{sandbox_dir}/").replace("%/", f"{root}/")


def _one_line(rc: int, err: str, needle: str, logs: Path) -> str:
    lines = err.strip().splitlines()
    assert rc == 2, f"exit {rc}: {err}"
    assert len(lines) == 1, err
    assert "Traceback" not in err and "internal error" not in err, err
    assert needle in lines[0], f"{needle!r} not named in: {lines[0]}"
    assert not logs.exists(), "a crash log was written"
    return lines[0]


@pytest.mark.parametrize("boundary,name,argv,needle", CASES, ids=[f"{c[0]}:{c[1]}" for c in CASES])
def test_bad_input_is_refused_in_one_line(sandbox, hostile, capsys, monkeypatch, tmp_path,  # noqa: F811
                                          boundary, name, argv, needle):
    monkeypatch.setenv("GACC_LOG_DIR", str(tmp_path / "crash-logs"))
    argv = [_resolve(a, sandbox, hostile) for a in argv]
    before = snapshot(sandbox), snapshot(hostile)
    rc = main(argv)
    _one_line(rc, capsys.readouterr().err, _resolve(needle, sandbox, hostile), tmp_path / "crash-logs")
    assert (snapshot(sandbox), snapshot(hostile)) == before, "a refused command changed the sandbox"


# ---------------------------------------------------------------- OS faults on writes

EVOLVE = ["evolve", "--method", "cone", "--env", "shape-1", "--team", "2", "--generations", "2", "--epochs", "1",
          "--iterations", "20", "--population", "4", "--seed", "3", "--quiet"]
WRITERS = {
    "evolve": EVOLVE + ["--out", "#/run"],
    "evolve_no_bag": EVOLVE + ["--no-bag", "--out", "#/run"],
    "test_phase": ["test-phase", "@/run", "--lifetimes", "2", "--out", "#/tp"],
    "report": ["report", "@/results.csv", "--out", "#/rep"],
    "export": ["export", "@/run", "--out", "#/team.json"],
    "render": ["render", "@/run/bag", "--out", "#/a.png"],
    "render_gif": ["render", "@/run/bag", "--gif", "--out", "#/a.gif"],
}


def _can_mount() -> bool:
    if os.geteuid() != 0 or shutil.which("mount") is None:
        return False
    with tempfile.TemporaryDirectory() as d:
        ok = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4k", "tmpfs", d], capture_output=True).returncode == 0
        if ok:
            subprocess.run(["umount", d], check=True)
        return ok


MOUNT = _can_mount()
FAULTS = ["EFBIG"] + (["ENOSPC"] if MOUNT else [])
STRERROR = {"EFBIG": "File too large (EFBIG)", "ENOSPC": "No space left on device (ENOSPC)",
            "EROFS": "Read-only file system (EROFS)"}


@contextlib.contextmanager
def _fault(kind: str, folder: Path):
    """`folder` where every write fails with `kind` past its first few hundred bytes."""
    folder.mkdir()
    if kind == "EFBIG":
        soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
        resource.setrlimit(resource.RLIMIT_FSIZE, (400, hard))  # Python ignores SIGXFSZ: writes get EFBIG
        try:
            yield folder
        finally:
            resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))
        return
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4k", "tmpfs", str(folder)], check=True)  # one page
    try:
        yield folder
    finally:
        subprocess.run(["umount", str(folder)], check=True)


def _fault_line(rc: int, err: str, needle: str, logs: Path) -> str:
    """A fault after some work: what the work printed (progress), then the one error line."""
    lines = err.strip().splitlines()
    assert [line for line in lines if ": error: " in line] == lines[-1:], err
    return _one_line(rc, lines[-1], needle, logs)


def _trusted_leftovers(out: Path) -> list[str]:
    """What a later resume or reader would read and find broken or half-written."""
    from gacc_ros.evolution.checkpoint import read
    from gacc_ros.io import weights as wio

    bad = [str(p) for p in out.rglob(".*.tmp")]
    for p in out.rglob("checkpoint.npz"):
        try:
            read(p)
        except Exception as exc:  # noqa: BLE001
            bad.append(f"{p}: {exc}")
    for p in list(out.rglob("best_team.json")) + list(out.rglob("team.json")):
        try:
            wio.load(p)
        except Exception as exc:  # noqa: BLE001
            bad.append(f"{p}: {exc}")
    if (out / "tp").exists() and len(list((out / "tp").glob("*.csv"))) == 1:
        bad.append("test-phase wrote one table of two")
    for picture in ("a.png", "a.gif"):
        if (out / picture).exists():
            bad.append(f"{picture}: written although the disk refused it")
    return bad


@pytest.mark.parametrize("kind", FAULTS)
@pytest.mark.parametrize("command", list(WRITERS))
def test_a_write_fault_is_one_line_naming_the_file(sandbox, capsys, monkeypatch, tmp_path, command, kind):  # noqa: F811
    monkeypatch.setenv("GACC_LOG_DIR", str(tmp_path / "crash-logs"))
    before = snapshot(sandbox)
    with _fault(kind, tmp_path / "out") as out:
        argv = [a.replace("@/", f"{sandbox}/").replace("#/", f"{out}/") for a in WRITERS[command]]
        rc = main(argv)
        line = _fault_line(rc, capsys.readouterr().err, str(out), tmp_path / "crash-logs")
        assert STRERROR[kind] in line, line
        if command == "report":  # the file that failed, not just the folder
            assert f"{out}/rep/" in line, line
        assert _trusted_leftovers(out) == []
    assert snapshot(sandbox) == before


@pytest.mark.skipif(not MOUNT, reason="needs root and mount for a read-only folder")
def test_a_resume_in_a_read_only_folder_is_one_line(sandbox, capsys, monkeypatch, tmp_path):  # noqa: F811
    monkeypatch.setenv("GACC_LOG_DIR", str(tmp_path / "crash-logs"))
    ro = tmp_path / "ro"
    ro.mkdir()
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(ro)], check=True)
    try:
        shutil.copytree(sandbox / "run", ro / "run")
        subprocess.run(["mount", "-o", "remount,ro", str(ro)], check=True)
        before = snapshot(ro)
        for extra in ([], ["--no-bag"]):
            rc = main(["evolve", "--resume", str(ro / "run"), "--generations", "3", "--quiet", *extra])
            line = _one_line(rc, capsys.readouterr().err, str(ro / "run"), tmp_path / "crash-logs")
            assert STRERROR["EROFS"] in line, line
        assert snapshot(ro) == before
    finally:
        subprocess.run(["umount", str(ro)], check=True)


def test_a_fault_under_a_bag_names_the_first_file(sandbox, capsys, tmp_path, monkeypatch):  # noqa: F811
    """A full disk stops the bag; closing the bag then fails too: the line names the first fault,
    and a fresh session in a folder with space resumes nothing it should not (no checkpoint)."""
    monkeypatch.setenv("GACC_LOG_DIR", str(tmp_path / "crash-logs"))
    with _fault("EFBIG", tmp_path / "out") as out:
        rc = main(EVOLVE + ["--out", str(out / "run")])
    line = _one_line(rc, capsys.readouterr().err, str(out / "run"), tmp_path / "crash-logs")
    assert "File too large" in line
    rc = main(["evolve", "--resume", str(out / "run"), "--quiet"])
    err = capsys.readouterr().err
    assert rc in (0, 2) and "internal error" not in err and "Traceback" not in err, err
    if rc == 0:  # a checkpoint survived whole: the resumed run is complete and readable
        from gacc_ros.evolution.checkpoint import read

        assert len(read(out / "run")[0]["log"]) == 2
    assert json.loads((out / "run" / "recording.json").read_text())["bag"] is True
