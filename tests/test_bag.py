"""MCAP bags: written with real rclpy serialization, read back by two independent readers
(rosbags' AnyReader with the bag's own types, mcap's ROS 2 decoder), a recorder killed
mid-run, bad files, `gacc info` and `gacc replay`.

gacc_msgs types join the two-reader test when the package is importable (source
install/setup.sh); once install/ exists, it must be.
"""

from __future__ import annotations

import array
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from gacc_ros.errors import BagError
from gacc_ros.io import msgdef
from gacc_ros.io.bag_reader import bag_info, read_messages
from gacc_ros.io.bag_writer import BagWriter

from tests.generated_msgs import GACC_CLI, ROOT, gm  # noqa: F401

pytestmark = [pytest.mark.fast, pytest.mark.ros, pytest.mark.usefixtures("compiled_kernels")]


def ros_env() -> dict:
    """Environment for child processes: local-only DDS, a domain of this test session's own."""
    env = dict(os.environ)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env.setdefault("ROS_DOMAIN_ID", str(10 + os.getpid() % 80))
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH", "")]))
    return env


def gacc(*args, timeout=60) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", GACC_CLI, *map(str, args)], env=ros_env(),
                          capture_output=True, text=True, timeout=timeout)


# -- sample messages ------------------------------------------------------------------------
def std_messages(i: int) -> list[tuple[str, str, object]]:
    from builtin_interfaces.msg import Duration, Time
    from geometry_msgs.msg import Point, PoseStamped
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import ColorRGBA, Float64MultiArray, MultiArrayDimension, String
    from visualization_msgs.msg import Marker, MarkerArray

    pose = PoseStamped()
    pose.header.stamp = Time(sec=i, nanosec=1000 * i)
    pose.header.frame_id = "map"
    pose.pose.position.x, pose.pose.position.y = 0.1 * i, -2.5
    pose.pose.orientation.z, pose.pose.orientation.w = 0.6, 0.8
    markers = MarkerArray()
    for k in range(2):
        m = Marker(ns="robots", id=k, type=Marker.SPHERE_LIST, action=Marker.ADD, text=f"r{k} ✓")
        m.header.frame_id = "world"
        m.lifetime = Duration(sec=1, nanosec=5)
        m.scale.x = 0.055
        m.color = ColorRGBA(r=1.0, g=0.5, b=0.25, a=1.0)  # float32-exact values
        m.points = [Point(x=float(j), y=0.5 * j, z=0.0) for j in range(i % 4 + 1)]
        m.colors = [ColorRGBA(r=0.5, g=0.0, b=1.0, a=0.75)]
        m.frame_locked = bool(k)
        m.mesh_file.filename = "mesh.stl"
        m.mesh_file.data = [1, 2, 3, 255]
        markers.markers.append(m)
    arr = Float64MultiArray(data=[0.1 * j for j in range(i + 1)])
    arr.layout.dim = [MultiArrayDimension(label="x", size=i + 1, stride=i + 1)]
    return [
        ("/chatter", "std_msgs/msg/String", String(data=f"héllo {i}")),
        ("/pose", "geometry_msgs/msg/PoseStamped", pose),
        ("/markers", "visualization_msgs/msg/MarkerArray", markers),
        ("/array", "std_msgs/msg/Float64MultiArray", arr),
        ("/clock", "rosgraph_msgs/msg/Clock", Clock(clock=Time(sec=i, nanosec=500))),
    ]


def gacc_messages(i: int) -> list[tuple[str, str, object]]:
    if gm is None:
        return []
    ws = gm.WorldState(step=i, env="env1", seed=7, epoch=0, fitness=0.5 * i)
    ws.header.stamp.sec = i
    ws.header.frame_id = "world"
    ws.robots = [gm.RobotState(robot_id=r, pose=gm.Pose2D(x=1.0 + r, y=2.0, theta=0.1 * i),
                               carried_block=r - 1, light_setting=1) for r in range(3)]
    ws.blocks = [gm.BlockState(block_id=b, type=1 + b % 2, pose=gm.Pose2D(x=5.0, y=5.0 + 0.01 * b),
                               carried_by=-1, placed=b < 2, structure_id=0 if b < 2 else -1)
                 for b in range(4)]
    ws.structures = [gm.Structure(structure_id=0, block_ids=[0, 1], block_types=[1, 2],
                                  correct=2, required=4)]
    sens = gm.RobotSensors(step=i, robot_id=1, ir=[0.125 * k for k in range(8)],
                           light=[1.0 - 0.125 * k for k in range(8)], carried_block=-1)
    cmd = gm.MotorCommand(step=i, robot_id=1, outputs=[0.1, 0.9, 0.2, 0.3], action=1)
    gen = gm.GenerationSummary(method="cone", env="env1", generation=i + 1, best_fitness=1.5 * i)
    w = gm.ControllerWeights(method="cone", robot_id=0, generation=i, shape=[4, 24],
                             data=list(np.linspace(-1, 1, 96)))
    return [
        ("/world/state", "gacc_msgs/msg/WorldState", ws),
        ("/robot_1/sensors", "gacc_msgs/msg/RobotSensors", sens),
        ("/robot_1/cmd", "gacc_msgs/msg/MotorCommand", cmd),
        ("/evolution/generation_summary", "gacc_msgs/msg/GenerationSummary", gen),
        ("/evolution/genotypes", "gacc_msgs/msg/ControllerWeights", w),
    ]


def write_bag(path: Path, n: int = 30, compression: str = "zstd", chunk_size: int = 4096):
    written = []
    with BagWriter(path, compression=compression, chunk_size=chunk_size) as bag:
        for i in range(n):
            for topic, type_name, msg in std_messages(i) + gacc_messages(i):
                bag.add_topic(topic, type_name)
                t_ns = 1_000_000_000 + i * 10_000_000
                bag.write(topic, msg, t_ns)
                written.append((topic, type_name, t_ns, msg))
    return written


def assert_same(ref, other, where="msg"):
    """Field-by-field equality of an rclpy message and any reader's decoded object."""
    if hasattr(ref, "get_fields_and_field_types"):
        for name in ref.get_fields_and_field_types():
            assert_same(getattr(ref, name), getattr(other, name), f"{where}.{name}")
    elif isinstance(ref, (list, tuple, array.array, np.ndarray, bytes, bytearray)):
        other = list(other) if not isinstance(other, (bytes, bytearray)) else list(other)
        assert len(ref) == len(other), f"{where}: length {len(ref)} != {len(other)}"
        for k, (a, b) in enumerate(zip(list(ref), other)):
            assert_same(a, b, f"{where}[{k}]")
    else:
        a = ref.item() if hasattr(ref, "item") else ref
        b = other.item() if hasattr(other, "item") else other
        assert a == b or (a != a and b != b), f"{where}: wrote {a!r}, read {b!r}"  # NaN reads back as NaN


# -- tests ----------------------------------------------------------------------------------
@pytest.mark.parametrize("compression", ["zstd", "lz4"])
def test_two_independent_readers_read_back_every_message(tmp_path, compression):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    bag = tmp_path / "run"
    written = write_bag(bag, compression=compression)
    assert len({t for t, *_ in written}) == (10 if gm is not None else 5)

    # rosbags, with an empty typestore: every type comes from the bag's own schemas
    with AnyReader([bag], default_typestore=get_typestore(Stores.EMPTY)) as reader:
        got = [(c.topic, c.msgtype, t, reader.deserialize(raw, c.msgtype))
               for c, t, raw in reader.messages()]
        digests = {c.topic: c.digest for c in reader.connections}
    assert len(got) == len(written)
    for (topic, type_name, t_ns, msg), (g_topic, g_type, g_t, g_msg) in zip(written, got):
        assert (topic, type_name, t_ns) == (g_topic, g_type, g_t)
        assert_same(msg, g_msg, topic)
    assert all(d.startswith("RIHS01_") for d in digests.values())

    # the mcap package's ROS 2 decoder
    with open(bag / "run_0.mcap", "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        got = list(reader.iter_decoded_messages())
        summary = reader.get_summary()
    assert len(got) == len(written)
    for (topic, type_name, t_ns, msg), (schema, channel, message, decoded) in zip(written, got):
        assert (channel.topic, schema.name, message.log_time) == (topic, type_name, t_ns)
        assert schema.encoding == "ros2msg" and channel.message_encoding == "cdr"
        assert schema.data.decode() == msgdef.full_definition(type_name)
        qos = yaml.safe_load(channel.metadata["offered_qos_profiles"])
        assert qos[0]["reliability"] == "reliable" and qos[0]["history"] == "keep_last"
        assert channel.metadata["topic_type_hash"] == msgdef.type_hash(type_name)
        assert_same(msg, decoded, topic)
    assert summary.statistics.chunk_count > 5  # small chunks: the bag really is chunked
    assert {c.compression for c in summary.chunk_indexes} == {compression}

    # our own reader (rclpy deserialization) agrees too
    ours = list(read_messages(bag))
    assert [(t, ty, ts) for t, ty, ts, _ in ours] == [(t, ty, ts) for t, ty, ts, _ in written]
    for (_, _, _, msg), (_, _, _, back) in zip(written, ours):
        assert back == msg


def test_the_one_schema_decoder_reads_every_message_by_the_bags_own_definitions(tmp_path):
    """bag_reader.schema_decoder, which the reader, the live view and the player share: one
    decoder per definition, reading what was written without the installed types."""
    from gacc_ros.io import bag_reader

    bag = tmp_path / "run"
    written = write_bag(bag)
    raws = list(bag_reader.iter_raw(bag))
    assert len(raws) == len(written)
    for (topic, type_name, t_ns, msg), raw in zip(written, raws):
        assert (raw.topic, raw.type_name, raw.t_ns) == (topic, type_name, t_ns)
        assert_same(msg, bag_reader.decode_by_schema(raw.schema, raw.data), topic)
        assert bag_reader.schema_decoder(raw.schema.name, raw.schema.data) is \
            bag_reader.schema_decoder(type_name, msgdef.full_definition(type_name).encode())
    with pytest.raises(BagError, match="no ros2msg schema"):
        bag_reader.decode_by_schema(None, raws[0].data)


def test_mcap_internals_are_those_of_the_locked_mcap(tmp_path):
    """write_batch reaches mcap's privates through bag_writer.mcap_internals only, by the names of
    the mcap version requirements.lock pins: a new mcap fails here first, by name."""
    import importlib.metadata

    from mcap.writer import Writer

    from gacc_ros.io import bag_writer

    locked = [line.split("==")[1].strip() for line in (ROOT / "requirements.lock").read_text().splitlines()
              if line.startswith("mcap==")]
    assert locked == [bag_writer.MCAP_VERSION] == [importlib.metadata.version("mcap")]
    with open(tmp_path / "x.mcap", "wb") as f:
        writer = Writer(f, chunk_size=1234)
        writer.start()
        stats, limit, chunk, finalize = bag_writer.mcap_internals(writer)
        assert limit == 1234 and stats.message_count == 0 and chunk().num_messages == 0 and callable(finalize)
        writer.finish()
    reached = [p.relative_to(ROOT).as_posix() for p in (ROOT / "gacc_ros").rglob("*.py") if "_Writer__" in p.read_text()]
    assert reached == ["gacc_ros/io/bag_writer.py"]
    assert (ROOT / "gacc_ros/io/bag_writer.py").read_text().count("_Writer__") == 4  # in mcap_internals only


def test_chunks_are_compressed_by_bag_writers_zstd(tmp_path):
    """bag_writer compresses mcap's chunks itself (its _ChunkZstd in place of mcap.writer's
    zstandard) and keeps the chunk's records in its own buffer (a _ChunkRecords as the chunk
    builder's record_writer, from the first chunk to the last): both by mcap's names, and the
    chunks decode with zstandard as any reader decodes them."""
    import mcap.writer
    import zstandard
    from mcap.reader import make_reader

    from gacc_ros.io import bag_writer

    assert isinstance(mcap.writer.zstandard, bag_writer._ChunkZstd)
    assert mcap.writer.zstandard.level == bag_writer.ZSTD_LEVEL
    with BagWriter(tmp_path / "c") as bag:
        bag.add_topic("/n", "std_msgs/msg/String")
        chunk = bag_writer.mcap_internals(bag._mcap)[2]
        for k in range(3):
            bag.write("/n", b"\0\1\0\0\2\0\0\0" + bytes([48 + k, 0]), k)  # a CDR std_msgs/String
            bag.flush()
            assert isinstance(chunk().record_writer, bag_writer._ChunkRecords)
    assert [(t, msg.data) for _, _, t, msg in read_messages(tmp_path / "c")] == [(0, "0"), (1, "1"), (2, "2")]
    write_bag(tmp_path / "z", n=30)
    data = (tmp_path / "z" / "z_0.mcap").read_bytes()
    with open(tmp_path / "z" / "z_0.mcap", "rb") as f:
        chunks = list(make_reader(f).get_summary().chunk_indexes)
    assert chunks and all(c.compression == "zstd" for c in chunks)
    for c in chunks:  # a Chunk record: opcode, length, 3 x u64, crc, compression, records' length
        at = c.chunk_start_offset + 9 + 8 * 3 + 4 + 4 + len("zstd") + 8
        raw = zstandard.ZstdDecompressor().decompress(data[at:at + c.compressed_size])
        assert len(raw) == c.uncompressed_size


def test_schema_holds_nested_definitions_and_metadata_is_v9(tmp_path):
    bag = tmp_path / "meta"
    written = write_bag(bag, n=3)
    text = msgdef.full_definition("visualization_msgs/msg/MarkerArray")
    assert "\n" + "=" * 80 + "\nMSG: std_msgs/Header\n" in text
    assert text.count("MSG: ") == len(set(line for line in text.splitlines() if line.startswith("MSG: ")))
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["version"] == 9 and meta["storage_identifier"] == "mcap"
    assert meta["relative_file_paths"] == ["meta_0.mcap"]
    assert meta["message_count"] == len(written)
    assert meta["duration"]["nanoseconds"] == 20_000_000
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in meta["topics_with_message_count"]}
    assert set(counts.values()) == {3}
    for t in meta["topics_with_message_count"]:
        qos = t["topic_metadata"]["offered_qos_profiles"]
        assert isinstance(qos, list) and qos[0]["reliability"] == "reliable"  # v9: a sequence
        assert t["topic_metadata"]["type_description_hash"].startswith("RIHS01_")
    if gm is not None:
        ws = msgdef.full_definition("gacc_msgs/msg/WorldState")
        for nested in ("gacc_msgs/RobotState", "gacc_msgs/BlockState", "gacc_msgs/Pose2D",
                       "gacc_msgs/Structure", "builtin_interfaces/Time"):
            assert f"MSG: {nested}\n" in ws



def shape(node):
    """A YAML tree's layout: mappings by key, sequences by their first item, scalars by type."""
    if isinstance(node, dict):
        return {k: shape(v) for k, v in node.items()}
    if isinstance(node, list):
        return [shape(node[0])] if node else []
    return type(node).__name__


def test_metadata_matches_rosbags_own_v9_writer(tmp_path):
    """rosbags parses our metadata.yaml as v9, and its own Writer, given the same connections
    and messages, writes a metadata.yaml of the same layout and values."""
    from rosbags.rosbag2 import Reader, StoragePlugin, Writer

    ours = tmp_path / "ours"
    write_bag(ours, n=3)
    ref = tmp_path / "ref"
    with Reader(ours) as reader, Writer(ref, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        assert reader.message_count == 3 * len(reader.connections)
        conns = {}
        for c in reader.connections:
            assert c.ext.offered_qos_profiles[0].reliability.name == "RELIABLE"
            conns[c.id] = writer.add_connection(
                c.topic, c.msgtype, msgdef=c.msgdef.data, rihs01=c.digest,
                offered_qos_profiles=c.ext.offered_qos_profiles)
        for c, t, raw in reader.messages():
            writer.write(conns[c.id], t, raw)
        writer.set_custom_data("writer", "gacc_ros")

    def load(bag):
        meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
        meta.pop("ros_distro")  # "rosbags" there
        # files are named after the bag directory, rosbag2-style DIR_0.mcap by us, DIR.mcap there
        name = lambda f: f.replace(f"{bag.name}_0.", "BAG.").replace(f"{bag.name}.", "BAG.")  # noqa: E731
        meta["relative_file_paths"] = [name(f) for f in meta["relative_file_paths"]]
        meta["files"] = [{**f, "path": name(f["path"])} for f in meta["files"]]
        return meta

    got, want = load(ours), load(ref)
    assert shape(got) == shape(want)
    assert got == want


RECORDER = textwrap.dedent("""
    import sys, time
    from std_msgs.msg import String
    from gacc_ros.io.bag_writer import BagWriter
    bag = BagWriter(sys.argv[1], chunk_size=4096, flush_interval_s=None)
    bag.add_topic("/count", "std_msgs/msg/String")
    i = 0
    while True:
        bag.write("/count", String(data="message %06d " % i + "x" * 60), 1000 + i)
        i += 1
        if i == 3000:
            print("READY", flush=True)
        if i > 3000:
            time.sleep(0.001)
""")


@pytest.mark.slow
def test_killed_recorder_leaves_a_readable_partial_bag(tmp_path):
    bag = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-c", RECORDER, str(bag)], env=ros_env(),
                            stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "READY"
        time.sleep(0.2)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
    assert proc.returncode == -signal.SIGKILL
    # metadata.yaml was written at open, the .mcap has no footer
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["topics_with_message_count"][0]["topic_metadata"]["name"] == "/count"
    with pytest.raises(BagError, match="truncated"):
        list(read_messages(bag))
    got = [msg.data for _, _, _, msg in read_messages(bag, allow_truncated=True)]
    # ~50 messages fit a 4 KiB chunk: all but the chunk in progress at READY are on disk
    assert len(got) >= 3000 - 100
    assert got == ["message %06d " % i + "x" * 60 for i in range(len(got))]
    result = gacc("info", bag)
    assert result.returncode == 2 and "truncated" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and "Traceback" not in result.stderr
    result = gacc("info", "--partial", bag)
    assert result.returncode == 0, result.stderr
    assert f"messages:    {len(got)}" in result.stdout


def make_bad(kind: str, tmp_path: Path) -> Path:
    if kind == "truncated":
        good = tmp_path / "good"
        write_bag(good, n=10)
        data = (good / "good_0.mcap").read_bytes()
        path = tmp_path / "truncated.mcap"
        path.write_bytes(data[: len(data) // 2])
    elif kind == "empty file":
        path = tmp_path / "empty.mcap"
        path.write_bytes(b"")
    elif kind == "empty directory":
        path = tmp_path / "emptydir"
        path.mkdir()
    elif kind == "not mcap":
        path = tmp_path / "notes.mcap"
        path.write_text("this is not a bag\n")
    else:
        path = tmp_path / "missing"
    return path


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["truncated", "empty file", "empty directory", "not mcap", "missing"])
def test_bad_bags_give_one_line_and_exit_2(tmp_path, kind):
    path = make_bad(kind, tmp_path)
    with pytest.raises(BagError, match=str(path.name)):
        list(read_messages(path))
    for command in (["info", path], ["replay", path], ["render", path, "--out", tmp_path / "x.png"]):
        result = gacc(*command)
        assert result.returncode == 2, (command, result.stdout, result.stderr)
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and str(path) in lines[0] and "Traceback" not in result.stderr, lines


def test_info_lists_topics_counts_and_generations(tmp_path):
    bag = tmp_path / "info"
    write_bag(bag, n=12)
    result = gacc("info", bag)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert "duration:    0.110 s" in out and "messages:    " in out
    for line in ("/chatter", "std_msgs/msg/String", "visualization_msgs/msg/MarkerArray"):
        assert line in out
    assert any(line.split()[-1] == "12" for line in out.splitlines() if "/pose" in line)
    if gm is not None:
        assert "generations: 12 on /evolution/generation_summary (first 1, last 12)" in out
    info = bag_info(bag)
    assert info.message_count == 12 * len(info.topics)


def test_replay_republishes_with_recorded_timing(tmp_path):
    import rclpy
    from std_msgs.msg import String

    bag = tmp_path / "timed"
    with BagWriter(bag) as w:
        w.add_topic("/a", "std_msgs/msg/String")
        w.add_topic("/b", "std_msgs/msg/String")
        for i in range(20):  # 50 ms apart in the bag
            w.write("/a", String(data=f"a{i}"), 5_000_000_000 + i * 50_000_000)
            w.write("/b", String(data=f"b{i}"), 5_000_000_000 + i * 50_000_000)
    env = ros_env()
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ["ROS_DOMAIN_ID"] = env["ROS_DOMAIN_ID"]
    rclpy.init()
    try:
        node = rclpy.create_node("test_replay_listener")
        got: list[tuple[str, float]] = []
        node.create_subscription(String, "/a", lambda m: got.append((m.data, time.monotonic())), 100)
        node.create_subscription(String, "/b", lambda m: got.append((m.data, time.monotonic())), 100)
        proc = subprocess.Popen([sys.executable, "-c", GACC_CLI, "replay", str(bag), "--rate", "2",
                                 "--start", "0.5", "--topics", "/a", "--delay", "3"],
                                env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 30
        while proc.poll() is None and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.02)
        end = time.monotonic() + 0.5
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.02)
        out, err = proc.communicate(timeout=10)
        assert proc.returncode == 0, err
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
    assert "published 10 messages on 1 topics" in out, (out, err)
    assert [d for d, _ in got] == [f"a{i}" for i in range(10, 20)]  # --start 0.5 s, only /a
    # the player sleeps until each message is due, so its own time is at least the schedule's
    wall = float(out.split(" in ")[-1].split()[0])
    assert wall >= 9 * 0.025, out  # 9 gaps of 50 ms at rate 2


def test_replay_schedules_messages_at_their_recorded_spacing_over_the_rate():
    from gacc_ros.nodes.bag_player import due

    logged = [5_000_000_000 + i * 50_000_000 for i in range(20)]
    assert [due(t, logged[0], 2.0) for t in logged] == pytest.approx([i * 0.025 for i in range(20)], abs=1e-12)
    assert [due(t, logged[0], 0.5) for t in logged] == pytest.approx([i * 0.1 for i in range(20)], abs=1e-12)


def test_the_committed_sample_is_rosbag2_v9_with_the_offered_qos_and_tf():
    """bags/sample as committed: offered_qos_profiles a YAML sequence (rosbag2_storage decodes
    one for version >= 9), each profile the one the topic's graph publisher offers (latched
    markers and summaries stay transient-local), /tf with every recorded step, small."""
    from rosbags.rosbag2 import Reader

    from gacc_ros.interface import topics
    from gacc_ros.io.bag_writer import qos_profiles

    sample = ROOT / "bags" / "sample"
    meta = yaml.safe_load((sample / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["version"] == 9 and meta["storage_identifier"] == "mcap"
    assert meta["relative_file_paths"] == ["sample_0.mcap"] and [f["path"] for f in meta["files"]] == ["sample_0.mcap"]
    recorded = {}
    for t in meta["topics_with_message_count"]:
        tm = t["topic_metadata"]
        assert isinstance(tm["offered_qos_profiles"], list), tm["name"]
        assert tm["offered_qos_profiles"] == qos_profiles(topics.offered_qos(tm["name"])), tm["name"]
        recorded[tm["name"]] = (tm["offered_qos_profiles"][0], t["message_count"])
    for name in ("/world/markers", "/evolution/generation_summary", "/evolution/team"):
        assert recorded[name][0]["durability"] == "transient_local", name
    assert recorded["/world/state"][0]["durability"] == "volatile"
    assert recorded["/tf"][1] == recorded["/world/state"][1] == recorded["/clock"][1] > 0  # a transform per step
    assert sum(count for _, count in recorded.values()) == meta["message_count"]
    with Reader(sample) as reader:  # rosbags parses it as v9, QoS included
        assert {c.topic for c in reader.connections} == set(recorded)
        for c in reader.connections:
            assert c.ext.offered_qos_profiles[0].durability.name.lower() == recorded[c.topic][0]["durability"]
    frames = [m for _, _, _, m in read_messages(sample, topics=["/tf"])]
    n = len(frames[0].transforms) // 2  # world -> robot_i/odom, robot_i/odom -> robot_i/base_link (REP 105)
    assert [(t.header.frame_id, t.child_frame_id) for t in frames[0].transforms] == \
        [("world", f"robot_{i}/odom") for i in range(n)] + [(f"robot_{i}/odom", f"robot_{i}/base_link") for i in range(n)]
    assert sum(f.stat().st_size for f in sample.iterdir()) < 2_000_000  # it is committed: keep it small


def test_chunk_records_are_laid_by_their_offsets_and_never_past_the_buffer():
    """The records of a chunk are copied by memcpy (jit.copy_bytes checks nothing), so the
    writer's layer checks every record's bounds and refuses rather than writes past them."""
    from gacc_ros.io.bag_writer import _lay_records

    headers = np.arange(62, dtype=np.uint8)  # two 31-byte record headers
    payload = np.frombuffer(b"abcdefg", dtype=np.uint8)
    record_at, payload_at = np.array([0, 34]), np.array([0, 3, 7])
    buf = np.zeros(34 + 31 + 4, dtype=np.uint8)
    _lay_records(buf, headers, payload, record_at, payload_at)
    assert bytes(buf) == bytes(range(31)) + b"abc" + bytes(range(31, 62)) + b"defg"
    with pytest.raises(ValueError, match="out of its chunk buffer's bounds"):
        _lay_records(np.zeros(len(buf) - 1, dtype=np.uint8), headers, payload, record_at, payload_at)
    with pytest.raises(ValueError, match="out of its chunk buffer's bounds"):
        _lay_records(buf, headers, payload[:6], record_at, payload_at)
