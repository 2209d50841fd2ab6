"""Read MCAP bags (a rosbag2 directory or a single .mcap file), tolerating cut-off recordings.

A complete file (footer and summary present) is read through its index, in log-time order.
A file without a valid footer -- a recorder that was killed -- is *truncated*: by default that
is a BagError (one line naming the file); with ``allow_truncated=True`` it is read record by
record up to the last complete chunk. Problems always surface as BagError, never as a
traceback from the mcap library.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Iterable, Iterator

import yaml
from mcap.reader import SeekingReader
from mcap.records import Channel, Header, Message, Schema
from mcap.stream_reader import StreamReader

from gacc_ros.errors import BagError
from gacc_ros.io.msgdef import split_type_name

MCAP_MAGIC = b"\x89MCAP0\r\n"


@dataclass
class RawMessage:
    topic: str
    type_name: str
    t_ns: int
    data: bytes
    schema: Schema | None
    channel: Channel


def bag_files(bag_path) -> list[Path]:
    """The .mcap files of a bag: the file itself, or those a directory bag lists/holds."""
    path = Path(bag_path)
    if not path.exists():
        raise BagError(f"{path}: no such bag (file or directory)")
    if path.is_file():
        return [path]
    files: list[Path] = []
    meta = path / "metadata.yaml"
    if meta.exists():
        files = _listed_files(path, meta)
    if not files:
        files = sorted(path.glob("*.mcap"))
    if not files:
        inner = sorted((p for p in path.glob("bag*") if (p / "metadata.yaml").exists()
                        and (p.name == "bag" or p.name[4:].isdigit())), key=lambda p: int(p.name[4:] or 1))
        if inner:  # a run directory: its bags are its bag/, bag_2/, ... folders
            raise BagError(f"{path}: a run directory, not a bag; its bag{'s' if len(inner) > 1 else ''}: "
                           f"{', '.join(str(p) for p in inner)}")
        raise BagError(f"{path}: empty bag directory (no .mcap file)")
    return files


def _listed_files(path: Path, meta: Path) -> list[Path]:
    """The files metadata.yaml names; each must be there (never another .mcap in its place)."""
    from gacc_ros.validation.files import read_text

    try:
        info = yaml.safe_load(read_text(meta, "rosbag2 metadata file", error=BagError))
        names = info["rosbag2_bagfile_information"].get("relative_file_paths") or []
        if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
            raise TypeError
    except (yaml.YAMLError, TypeError, KeyError, AttributeError, RecursionError):
        raise BagError(f"{meta}: not a rosbag2 metadata file (no rosbag2_bagfile_information."
                       "relative_file_paths list)") from None
    for name in names:
        if Path(name).is_absolute() or ".." in Path(name).parts:
            raise BagError(f"{meta}: lists {name!r}, which is outside the bag directory")
        if not (path / name).is_file():
            raise BagError(f"{meta}: lists {name}, which is missing from {path}")
    return [path / name for name in names]


def _check_magic(path: Path) -> None:
    try:
        size = path.stat().st_size
        with open(path, "rb") as f:
            head = f.read(len(MCAP_MAGIC))
    except OSError as exc:
        raise BagError(f"{path}: cannot read ({exc.strerror})") from None
    if size == 0:
        raise BagError(f"{path}: empty file (0 bytes), not a bag")
    if head != MCAP_MAGIC:
        raise BagError(f"{path}: not an MCAP file (bad magic bytes)")


def _summary(path: Path, f):
    """The file's summary, or None when the footer is missing or broken (a truncated file)."""
    try:
        return SeekingReader(f).get_summary(), True
    except Exception:  # noqa: BLE001 - mcap raises many kinds on a broken tail
        return None, False


def _iter_file(path: Path, topics: set[str] | None, allow_truncated: bool) -> Iterator[RawMessage]:
    _check_magic(path)
    with open(path, "rb") as f:
        summary, complete = _summary(path, f)
        if not complete and not allow_truncated:
            raise BagError(f"{path}: truncated MCAP file (no valid footer; the recording was cut off); "
                           "`gacc info --partial` and `gacc replay --verify --partial` read its complete chunks")
        f.seek(0)
        if summary is not None and summary.chunk_indexes:
            try:
                reader = SeekingReader(f)
                for schema, channel, msg in reader.iter_messages(
                        topics=list(topics) if topics else None, log_time_order=True):
                    yield _raw(schema, channel, msg)
            except BagError:
                raise
            except Exception as exc:  # noqa: BLE001
                raise BagError(f"{path}: corrupt MCAP data ({type(exc).__name__}: {exc})") from None
            return
        yield from _stream_file(path, f, topics)


def _stream_file(path: Path, f, topics: set[str] | None) -> Iterator[RawMessage]:
    """Record-by-record read: everything up to the first incomplete record or chunk."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    records = StreamReader(f).records
    first = True
    while True:
        try:
            record = next(records)
        except StopIteration:
            return
        except Exception:  # noqa: BLE001 - the cut-off tail: stop at the last complete chunk
            if first:
                raise BagError(f"{path}: corrupt MCAP file (no readable header record after the magic bytes)") from None
            return
        if first and not isinstance(record, Header):
            raise BagError(f"{path}: corrupt MCAP file (the first record is not a header)")
        first = False
        if isinstance(record, Schema):
            schemas[record.id] = record
        elif isinstance(record, Channel):
            channels[record.id] = record
        elif isinstance(record, Message):
            channel = channels.get(record.channel_id)
            if channel is None:
                raise BagError(f"{path}: message on unknown channel {record.channel_id}")
            if topics and channel.topic not in topics:
                continue
            yield _raw(schemas.get(channel.schema_id), channel, record)


def _raw(schema, channel, msg) -> RawMessage:
    type_name = schema.name if schema is not None else ""
    return RawMessage(channel.topic, type_name, msg.log_time, msg.data, schema, channel)


def iter_raw(bag_path, topics: Iterable[str] | None = None,
             allow_truncated: bool = False) -> Iterator[RawMessage]:
    """Undecoded messages of every file of the bag, file by file."""
    wanted = set(topics) if topics else None
    for path in bag_files(bag_path):
        yield from _iter_file(path, wanted, allow_truncated)


def iter_written(bag_path) -> Iterator[RawMessage]:
    """Undecoded messages of every file of a complete bag in the order they were written (not
    sorted by log time: a check of that order reads them so)."""
    for path in bag_files(bag_path):
        _check_magic(path)
        with open(path, "rb") as f:
            yield from _stream_file(path, f, None)


# -- decoding ---------------------------------------------------------------------------------
_CLASSES: dict[str, object] = {}


def message_class(type_name: str):
    """The generated rclpy class for 'pkg/msg/Type', or None if that package is not installed."""
    if type_name not in _CLASSES:
        pkg, ns, name = split_type_name(type_name)
        try:
            _CLASSES[type_name] = getattr(importlib.import_module(f"{pkg}.{ns}"), name)
        except (ImportError, AttributeError):
            _CLASSES[type_name] = None
    return _CLASSES[type_name]


def _installed_matches(schema: Schema | None, type_name: str) -> bool:
    """Whether the bag's definition of type_name is the installed one. A bag recorded before a
    definition changed (e.g. WorldState's stamp became a std_msgs/Header) must be
    decoded from its own schema: the installed class would misread its bytes."""
    if schema is None or schema.encoding != "ros2msg":
        return True  # nothing to compare with: trust the installed type
    from gacc_ros.io.msgdef import full_definition

    try:
        installed = full_definition(type_name)  # cached until msgdef.clear_caches
    except Exception:  # noqa: BLE001 - an installed type without its .msg files: use the bag's
        return False
    return _same_text(bytes(schema.data), installed)


@lru_cache(maxsize=64)
def _same_text(definition: bytes, installed: str) -> bool:
    """definition == installed, once per pair (bytes and str keep their hashes)."""
    try:
        return definition.decode() == installed
    except UnicodeDecodeError:
        return False


@lru_cache(maxsize=64)
def schema_decoder(type_name: str, definition: bytes):
    """The one decoder of CDR messages by a ros2msg definition (a bag's schema, a channel's):
    bytes -> an object with the definition's field names, built by mcap_ros2 once per process
    and definition. It needs no rclpy and no installed type, so it reads a bag of types not
    installed here and a bag written with older definitions as it was written. A definition
    that does not parse raises mcap_ros2's error."""
    from mcap_ros2.decoder import DecoderFactory

    return DecoderFactory().decoder_for("cdr", Schema(id=0, name=type_name, encoding="ros2msg", data=definition))


def decode_by_schema(schema: Schema | None, data):
    """A message decoded by its own schema (`schema_decoder`); BagError without a ros2msg one."""
    if schema is None or schema.encoding != "ros2msg":
        raise BagError(f"no ros2msg schema to decode a message by ({schema.encoding if schema else 'none'})")
    return schema_decoder(schema.name, bytes(schema.data))(bytes(data))


def decode(raw: RawMessage):
    """A bag's message: rclpy's deserialization when the type is installed with the bag's
    definition, else decoded by the bag's own schema (`schema_decoder`, the same field names)."""
    cls = message_class(raw.type_name) if raw.type_name else None
    if cls is not None and _installed_matches(raw.schema, raw.type_name):
        from rclpy.serialization import deserialize_message

        return deserialize_message(raw.data, cls)
    if raw.schema is None:
        raise BagError(f"topic {raw.topic} has no schema; cannot decode it")
    return decode_by_schema(raw.schema, raw.data)


def read_messages(bag_path, topics: Iterable[str] | None = None,
                  allow_truncated: bool = False) -> Iterator[tuple[str, str, int, object]]:
    """Yield (topic, type_name, t_ns, message) for every message of the bag."""
    for raw in iter_raw(bag_path, topics, allow_truncated):
        try:
            msg = decode(raw)
        except BagError:
            raise
        except Exception as exc:  # noqa: BLE001
            raise BagError(f"{bag_path}: cannot decode a {raw.type_name} on {raw.topic} "
                           f"({type(exc).__name__}: {exc})") from None
        yield raw.topic, raw.type_name, raw.t_ns, msg


# -- summary ----------------------------------------------------------------------------------
@dataclass
class TopicInfo:
    name: str
    type_name: str
    count: int = 0
    qos: str = ""
    type_hash: str = ""
    definition: bytes = b""  # the schema the bag holds for type_name (ros2msg text)


@dataclass
class BagInfo:
    path: Path
    files: list[Path]
    topics: dict[str, TopicInfo] = field(default_factory=dict)
    message_count: int = 0
    start_ns: int | None = None
    end_ns: int | None = None
    size_bytes: int = 0
    truncated: bool = False  # some file has no valid footer (read with allow_truncated)

    @property
    def duration_ns(self) -> int:
        return 0 if self.start_ns is None else self.end_ns - self.start_ns


def bag_info(bag_path, allow_truncated: bool = False) -> BagInfo:
    """Topics, counts and time range, from a full pass over the messages (exact for partial
    bags too, whose summary is missing)."""
    files = bag_files(bag_path)
    info = BagInfo(Path(bag_path), files, size_bytes=sum(f.stat().st_size for f in files))
    for path in files:
        _check_magic(path)
        with open(path, "rb") as f:
            summary, complete = _summary(path, f)
        info.truncated |= not complete
        for ch in (summary.channels.values() if summary else ()):  # topics without messages too
            schema = summary.schemas.get(ch.schema_id)
            info.topics.setdefault(ch.topic, TopicInfo(
                ch.topic, schema.name if schema else "", qos=ch.metadata.get("offered_qos_profiles", ""),
                type_hash=ch.metadata.get("topic_type_hash", ""), definition=schema.data if schema else b""))
    for raw in iter_raw(bag_path, allow_truncated=allow_truncated):
        t = info.topics.get(raw.topic)
        if t is None:
            meta = raw.channel.metadata
            t = info.topics[raw.topic] = TopicInfo(raw.topic, raw.type_name,
                                                   qos=meta.get("offered_qos_profiles", ""),
                                                   type_hash=meta.get("topic_type_hash", ""),
                                                   definition=raw.schema.data if raw.schema else b"")
        t.count += 1
        info.message_count += 1
        info.start_ns = raw.t_ns if info.start_ns is None else min(info.start_ns, raw.t_ns)
        info.end_ns = raw.t_ns if info.end_ns is None else max(info.end_ns, raw.t_ns)
    return info


def type_change(topic: TopicInfo) -> str | None:
    """Why the installed type of a recorded topic is not the type recorded (a subscriber of the
    installed type could not decode the recorded bytes), or None if they are the same or the
    type is not installed. The type hashes (RIHS01) decide where the bag and the installed
    package both have one; else the definitions' text."""
    from gacc_ros.io.msgdef import type_hash

    if message_class(topic.type_name) is None:
        return None
    installed = type_hash(topic.type_name)
    if topic.type_hash and installed:
        if topic.type_hash == installed:
            return None
        return (f"the bag's {topic.type_name} has type hash {topic.type_hash[:15]}..., "
                f"the installed one {installed[:15]}...")
    if topic.definition and not _installed_matches(Schema(id=0, name=topic.type_name, encoding="ros2msg", data=topic.definition),
                                                   topic.type_name):
        return f"the bag's definition of {topic.type_name} is not the installed one"
    return None
