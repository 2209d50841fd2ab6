"""Write rosbag2-compatible MCAP directory bags (DIR/DIR_0.mcap + metadata.yaml, version 9).

Works in-process without a ROS graph (the embedded evolution) and from a node (pass the
received message or its serialized bytes). Chunks are compressed and written straight to
the file as each one completes (the file is unbuffered) and at least every
``flush_interval_s``, so a process killed mid-run leaves a bag readable up to its last
complete chunk; metadata.yaml is written at open and replaced atomically at close. An OS
fault (a full disk, a file-size limit) is one WriteError naming the file; the bag is then left
as a kill leaves it (readable up to its last complete chunk), and closing it writes nothing more.
"""

from __future__ import annotations

import os
import threading
import time
from pathlib import Path

import mcap.writer
import numpy as np
import yaml
from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import MessageIndex
from mcap.writer import CompressionType, Writer

from gacc_ros.jit import copy_bytes, counted
from gacc_ros.errors import BagError
from gacc_ros.io import msgdef
from gacc_ros.io.atomic import writing
from gacc_ros.io.message_batch import MessageBatch

BAG_VERSION = 9
ROS_DISTRO = "kilted"
_COMPRESSION = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}


class _UnbufferedFile:
    """A file whose every write reaches the OS at once. mcap writes each finished chunk in a
    few large writes, so no Python-side buffer can hold a complete chunk when we are killed.
    (Not an io.RawIOBase: mcap would wrap that in a BufferedWriter.)"""

    def __init__(self, path: Path):
        self.path = path
        with writing(path):
            self._fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        self._pos = 0
        self.failed = False  # an OS fault cut a write short: the file ends mid-record

    def write(self, data) -> int:
        view = memoryview(data)
        try:
            with writing(self.path):
                while view:
                    n = os.write(self._fd, view)
                    view = view[n:]
                    self._pos += n
        except BaseException:
            self.failed = True
            raise
        return len(data)

    def tell(self) -> int:
        return self._pos

    def flush(self) -> None:
        pass  # nothing is buffered

    def close(self) -> None:
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1


def qos_profiles(profiles) -> list[dict]:
    """offered_qos_profiles as rosbag2 bag version 9 holds them: a list of mappings with
    lower-case policy names (metadata.yaml keeps the list itself; the MCAP channel, whose
    metadata values are strings, keeps it as YAML text).

    ``profiles`` is an rclpy QoSProfile, a list of them, or None (the default: reliable,
    volatile, keep_last 10)."""
    if profiles is None:
        from rclpy.qos import QoSProfile

        profiles = QoSProfile(depth=10)
    if not isinstance(profiles, (list, tuple)):
        profiles = [profiles]

    def dur(d):
        ns = int(d.nanoseconds)
        return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}

    return [
        {
            "history": p.history.name.lower(),
            "depth": int(p.depth),
            "reliability": p.reliability.name.lower(),
            "durability": p.durability.name.lower(),
            "deadline": dur(p.deadline),
            "lifespan": dur(p.lifespan),
            "liveliness": p.liveliness.name.lower(),
            "liveliness_lease_duration": dur(p.liveliness_lease_duration),
            "avoid_ros_namespace_conventions": bool(p.avoid_ros_namespace_conventions),
        }
        for p in profiles
    ]


# an MCAP message record's header (opcode, record length, then the Message record's fields)
_RECORD_HEADER = np.dtype([("opcode", "u1"), ("length", "<u8"), ("channel", "<u2"), ("sequence", "<u4"),
                           ("log_time", "<u8"), ("publish_time", "<u8")])


@counted  # one call a chunk
def _lay_records(buf, headers, payload, record_at, payload_at):
    """Message m's record into buf at record_at[m]: its header headers[31 m:31 (m + 1)], then
    its payload payload[payload_at[m]:payload_at[m + 1]] (one pass; numpy's masked copies took
    about 3 ms a megabyte). The caller sizes buf to hold every record; a record that would not
    fit, or a payload range outside payload, raises instead of writing (copy_bytes checks nothing)."""
    for m in range(len(record_at)):
        r, a, size = record_at[m], payload_at[m], payload_at[m + 1] - payload_at[m]
        if r < 0 or r + 31 + size > len(buf) or a < 0 or size < 0 or a + size > len(payload) \
                or 31 * (m + 1) > len(headers):
            raise ValueError("a message record out of its chunk buffer's bounds")
        copy_bytes(buf, r, headers, 31 * m, 31)
        copy_bytes(buf, r + 31, payload, a, size)


class _ReusedStream:
    """What mcap's RecordBuilder writes through (in place of its BytesIO), in one bytearray kept
    from chunk to chunk: a fresh BytesIO a chunk costs a page fault every 4 kB, about 4 ms for
    a recorded lifetime's 8 MB chunk here."""

    def __init__(self):
        self._data = bytearray(1 << 16)
        self._pos = self._end = 0

    def tell(self) -> int:
        return self._pos

    def seek(self, pos: int) -> None:
        self._pos = pos

    def _room(self, nbytes: int) -> int:
        """Make room for nbytes at the current position; returns it."""
        at = self._pos
        if at + nbytes > len(self._data):
            self._data.extend(bytes(max(at + nbytes, 2 * len(self._data)) - len(self._data)))
        self._pos = at + nbytes
        self._end = max(self._end, self._pos)
        return at

    def write(self, data) -> None:
        data = memoryview(data).cast("B")
        at = self._room(data.nbytes)
        self._data[at:at + data.nbytes] = data

    def reserve(self, nbytes: int) -> np.ndarray:
        """The next nbytes, as a writable array (release it before the next write)."""
        at = self._room(nbytes)
        return np.frombuffer(self._data, np.uint8, nbytes, at)

    def take(self) -> memoryview:
        """Everything written, as a view valid until the next write; then start again, empty."""
        view = memoryview(self._data)[:self._end]
        self._pos = self._end = 0
        return view


class _ChunkRecords(RecordBuilder):
    """The records of mcap's chunk in progress (ChunkBuilder.record_writer) in a _ReusedStream.
    mcap reads a finished chunk's bytes (end) to compress them and checksum them, then ends it
    again to reset it, before anything is written to the next chunk."""

    def __init__(self):  # RecordBuilder's own makes a BytesIO, its only state
        self._buffer = _ReusedStream()

    def end(self) -> memoryview:
        return self._buffer.take()


MCAP_VERSION = "1.6.0"  # the mcap whose internals mcap_internals reaches (requirements.lock pins it)


def mcap_internals(writer: Writer) -> tuple:
    """The one place that reaches into mcap's Writer, by the private names of MCAP_VERSION
    (tests/test_bag.py checks the installed version is that one and the names exist): its
    Statistics, its chunk size, the chunk in progress (a function: a finished chunk is
    replaced) and the function that finishes the chunk once it is full."""
    return (writer._Writer__statistics, writer._Writer__chunk_size, lambda: writer._Writer__chunk_builder,
            writer._Writer__maybe_finalize_chunk)


ZSTD_LEVEL = -1  # a fast level: on a recorded lifetime's chunk smaller than level 3, in 60% of its time
_ZSTANDARD = mcap.writer.zstandard  # the zstandard module mcap imports (its dependency, not one of ours)


class _ChunkZstd:
    """What mcap's writer calls to compress a chunk (`zstandard.compress(data)`, level 3, a new
    compressor each chunk), at ZSTD_LEVEL with one compressor per thread. Any zstd reader
    decodes every level. Installed in place of the zstandard module in mcap.writer for the
    whole process: only BagWriter writes MCAP here."""

    def __init__(self, level: int):
        self.level = level
        self._local = threading.local()  # a ZstdCompressor must not be used by two threads at once

    def compress(self, data) -> bytes:
        compressor = getattr(self._local, "compressor", None)
        if compressor is None:
            compressor = self._local.compressor = _ZSTANDARD.ZstdCompressor(level=self.level)
        return compressor.compress(data)


mcap.writer.zstandard = _ChunkZstd(ZSTD_LEVEL)


class _PackedMessageIndex(MessageIndex):
    """A message index written in one piece (mcap writes it two integers at a time). Its
    records are (log time, offset) tuples, as mcap appends them, or (m, 2) arrays of them, as
    write_batch appends them, in chunk order."""

    def write(self, stream) -> None:
        parts, run = [], []
        for r in self.records:
            if isinstance(r, np.ndarray):
                parts += [np.asarray(run, "<u8").reshape(-1, 2), r] if run else [r]
                run = []
            else:
                run.append(r)
        parts.append(np.asarray(run, "<u8").reshape(-1, 2))
        data = np.concatenate(parts).astype("<u8").tobytes()
        stream.start_record(Opcode.MESSAGE_INDEX)
        stream.write2(self.channel_id)
        stream.write4(len(data))
        stream.write(data)
        stream.finish_record()


class BagWriter:
    """``with BagWriter(dir) as bag: bag.add_topic(...); bag.write(topic, msg, t_ns)``."""

    def __init__(self, dir_path, compression: str = "zstd", chunk_size: int = 1 << 20,
                 flush_interval_s: float | None = 1.0):
        if compression not in _COMPRESSION:
            raise BagError(f"{dir_path}: unknown compression {compression!r} (zstd, lz4, none)")
        self.dir = Path(dir_path)
        if self.dir.exists() and any(self.dir.iterdir()):
            raise BagError(f"{self.dir}: bag directory exists and is not empty")
        with writing(self.dir):
            self.dir.mkdir(parents=True, exist_ok=True)
        self.file_name = f"{self.dir.name}_0.mcap"
        self._file = _UnbufferedFile(self.dir / self.file_name)
        try:
            self._mcap = Writer(self._file, chunk_size=chunk_size, compression=_COMPRESSION[compression])
            self._mcap.start(profile="ros2", library="gacc_ros bag_writer (mcap python)")
            mcap_internals(self._mcap)[2]().record_writer = _ChunkRecords()  # before any record is in it
        except BaseException:  # a full disk at once: no writer to close later
            self._file.close()
            raise
        self._flush_interval = flush_interval_s
        self._last_flush = time.monotonic()
        self._schemas: dict[str, int] = {}
        self._topics: dict[str, dict] = {}  # topic -> {channel, type, qos, hash, count}
        self._start: int | None = None
        self._end: int | None = None
        self._closed = False
        self._write_metadata()

    # -- topics and messages -------------------------------------------------------------
    def add_topic(self, topic: str, msg_type_name: str, qos=None) -> None:
        """Register ``topic`` of type 'pkg/msg/Type' with its offered QoS profile(s)."""
        if topic in self._topics:
            if self._topics[topic]["type"] != msg_type_name:
                raise BagError(f"{self.dir}: topic {topic} already added with another type")
            return
        if msg_type_name not in self._schemas:
            text = msgdef.full_definition(msg_type_name)
            self._schemas[msg_type_name] = self._mcap.register_schema(
                name=msg_type_name, encoding="ros2msg", data=text.encode("utf-8"))
        qos_list = qos_profiles(qos)
        meta = {"offered_qos_profiles": yaml.safe_dump(qos_list, sort_keys=False, default_flow_style=False)}
        type_hash = msgdef.type_hash(msg_type_name)
        if type_hash:
            meta["topic_type_hash"] = type_hash
        channel = self._mcap.register_channel(topic=topic, message_encoding="cdr",
                                              schema_id=self._schemas[msg_type_name], metadata=meta)
        self._topics[topic] = {"channel": channel, "type": msg_type_name, "qos": qos_list,
                               "hash": type_hash or "", "count": 0}
        self._write_metadata()

    def write(self, topic: str, msg, t_ns: int) -> None:
        """Append a ROS message (or its CDR bytes) on ``topic`` at time ``t_ns``."""
        info = self._topics.get(topic)
        if info is None:
            raise BagError(f"{self.dir}: topic {topic} was not added (call add_topic first)")
        if isinstance(msg, (bytes, bytearray, memoryview)):
            data = bytes(msg)
        else:
            from rclpy.serialization import serialize_message

            data = serialize_message(msg)
        t_ns = int(t_ns)
        self._mcap.add_message(channel_id=info["channel"], log_time=t_ns, publish_time=t_ns,
                               data=data, sequence=info["count"])
        info["count"] += 1
        self._start = t_ns if self._start is None else min(self._start, t_ns)
        self._end = t_ns if self._end is None else max(self._end, t_ns)
        if self._flush_interval is not None and time.monotonic() - self._last_flush > self._flush_interval:
            self.flush()

    def write_batch(self, batch: MessageBatch) -> None:
        """``write`` for every message of the batch, in one pass.

        Builds the MCAP message records itself and hands them to the writer's chunk builder a
        chunk at a time, doing the bookkeeping mcap's add_message does per message (message
        indexes, statistics). mcap has no public call for that: `mcap_internals` is where its
        internals are reached; tests/test_bag.py reads its bags back with two independent readers.
        """
        stats, limit, current_chunk, maybe_finalize_chunk = mcap_internals(self._mcap)
        missing = [t for t in batch.topics if t not in self._topics]
        if missing:
            raise BagError(f"{self.dir}: topic {missing[0]} was not added (call add_topic first)")
        n = len(batch)
        if n == 0:
            return
        # every message's record header at once: opcode, record length, channel, sequence, log/publish time
        sizes, times = batch.sizes, batch.t_ns.astype(np.uint64)
        infos = [self._topics[t] for t in batch.topics]
        channels = np.array([info["channel"] for info in infos], np.int64)[batch.topic]
        sequence = np.zeros(n, np.int64)
        by_channel = {}
        for k, info in enumerate(infos):
            at = np.flatnonzero(batch.topic == k)
            sequence[at] = info["count"] + np.arange(len(at))
            info["count"] += len(at)
            stats.channel_message_counts[info["channel"]] += len(at)
            by_channel[info["channel"]] = at
        headers = np.zeros(n, _RECORD_HEADER)
        headers["opcode"], headers["length"], headers["channel"] = 0x05, 22 + sizes, channels
        headers["sequence"], headers["log_time"], headers["publish_time"] = sequence, times, times
        records = 31 + sizes
        payload = np.frombuffer(batch.payload, np.uint8)
        payload_at = np.concatenate([[0], np.cumsum(sizes)])
        k = 0
        while k < n:
            chunk = current_chunk()
            ends = chunk.count + np.cumsum(records[k:])
            starts = ends - records[k:]
            j = k + max(1, int(np.searchsorted(starts, limit, side="right")))  # at least one: a chunk may hold only channels
            starts = starts[: j - k]
            for ch, at in by_channel.items():
                mine = at[(at >= k) & (at < j)]
                if len(mine):
                    index = chunk.message_indices.get(ch)
                    if not isinstance(index, _PackedMessageIndex):  # none yet, or mcap's own (from write)
                        index = chunk.message_indices[ch] = _PackedMessageIndex(
                            channel_id=ch, records=[] if index is None else list(index.records))
                    index.records.append(np.stack([times[mine], starts[mine - k].astype(np.uint64)], axis=1))
            _lay_records(chunk.record_writer._buffer.reserve(int(ends[j - k - 1] - starts[0])),
                         headers[k:j].view(np.uint8).reshape(-1), payload, starts - starts[0], payload_at[k:j + 1])
            lo, hi = int(times[k:j].min()), int(times[k:j].max())
            chunk.message_start_time = lo if chunk.num_messages == 0 else min(chunk.message_start_time, lo)
            chunk.message_end_time = max(chunk.message_end_time, hi)
            chunk.num_messages += j - k
            stats.message_start_time = lo if stats.message_count == 0 else min(stats.message_start_time, lo)
            stats.message_end_time = max(stats.message_end_time, hi)
            stats.message_count += j - k
            self._start = lo if self._start is None else min(self._start, lo)
            self._end = hi if self._end is None else max(self._end, hi)
            maybe_finalize_chunk()
            k = j
        if self._flush_interval is not None and time.monotonic() - self._last_flush > self._flush_interval:
            self.flush()

    def flush(self) -> None:
        """End the chunk in progress and hand it to the OS (it survives a kill from now on)."""
        self._mcap.flush()
        self._last_flush = time.monotonic()

    # -- metadata -------------------------------------------------------------------------
    @property
    def message_count(self) -> int:
        return sum(t["count"] for t in self._topics.values())

    def metadata(self) -> dict:
        start = self._start or 0
        duration = (self._end - self._start) if self._start is not None else 0
        count = self.message_count
        return {"rosbag2_bagfile_information": {
            "version": BAG_VERSION,
            "storage_identifier": "mcap",
            "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": count,
            "topics_with_message_count": [
                {"topic_metadata": {"name": name, "type": t["type"], "serialization_format": "cdr",
                                    "offered_qos_profiles": t["qos"],
                                    "type_description_hash": t["hash"]},
                 "message_count": t["count"]}
                for name, t in self._topics.items()
            ],
            # rosbag2's own compression layer is unused: MCAP compresses its chunks itself
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [self.file_name],
            "files": [{"path": self.file_name, "starting_time": {"nanoseconds_since_epoch": start},
                       "duration": {"nanoseconds": duration}, "message_count": count}],
            "custom_data": {"writer": "gacc_ros"},
            "ros_distro": ROS_DISTRO,
        }}

    def _write_metadata(self) -> None:
        text = yaml.safe_dump(self.metadata(), sort_keys=False, default_flow_style=False)
        tmp = self.dir / "metadata.yaml.tmp"
        try:
            with writing(self.dir / "metadata.yaml"):
                tmp.write_text(text, encoding="utf-8")
                os.replace(tmp, self.dir / "metadata.yaml")
        finally:
            tmp.unlink(missing_ok=True)

    # -- closing ---------------------------------------------------------------------------
    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        if self._file.failed:  # the file ends mid-record: leave it as a kill would
            self._file.close()
            return
        info = self.metadata()["rosbag2_bagfile_information"]
        try:
            # rosbag2's MCAP plugin keeps a copy of the bag metadata inside the file as well
            self._mcap.add_metadata("rosbag2", {
                "serialized_metadata": yaml.safe_dump(info, sort_keys=False),
                "ros_distro": ROS_DISTRO})
            self._mcap.finish()
        finally:
            self._file.close()
        self._write_metadata()

    def __enter__(self) -> "BagWriter":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
