"""What feeds the live view: a recorded bag, or a running evolution's recorder.

Both hand the view CDR bytes, never rclpy messages, and pace them by their simulated time:
a message at bag time t goes out (t - t0) / rate wall seconds after the first one.

- `play_bag`: a bag's messages with the schemas it carries (`gacc view`, `gacc replay --live`).
- `LiveFeed`: the writer interface of io.bag_writer.BagWriter (add_topic, write, write_batch,
  flush, close), so recording.recorder.EvolutionRecorder writes to it as to a bag. Single
  messages (run settings, generation summaries, teams, lifetime results) go out at once; a
  recorded lifetime (the fittest team of a generation, written with write_batch) is played by a
  thread at `rate`. When the evolution records lifetimes faster than they can be watched, the
  player finishes the lifetime it shows and then jumps to the newest, skipping those between.
"""

from __future__ import annotations

import contextlib
import io
import re
import threading
import time
from pathlib import Path
from typing import Iterable, Iterator

from gacc_ros.errors import BagError
from gacc_ros.interface import cdr
from gacc_ros.io import bag_reader


def pace(view, messages: Iterable[tuple], rate: float, stop: threading.Event) -> int:
    """Publish (topic, type, t_ns, data, schema_text) tuples at their recorded spacing / rate."""
    count, t0, wall0 = 0, None, 0.0
    for topic, type_name, t_ns, data, schema_text in messages:
        if t0 is None:
            t0, wall0 = t_ns, time.monotonic()
        delay = wall0 + (t_ns - t0) / 1e9 / rate - time.monotonic()
        if delay > 0 and stop.wait(delay):
            break
        if stop.is_set():
            break
        view.publish(topic, type_name, data, t_ns, schema_text)
        count += 1
    view.flush_scene()
    return count


# -- bags ---------------------------------------------------------------------------------------
ROS_TYPE = re.compile(r"[A-Za-z][A-Za-z0-9_]*/msg/[A-Za-z][A-Za-z0-9_]*")  # what a ros2msg schema names


def bag_topics(bag) -> list[tuple[str, str, str]]:
    """(topic, type, schema text) of every channel of a complete bag, from its summaries; each
    schema a ROS type name with UTF-8 text that parses (the view decodes states with it)."""
    from mcap.reader import SeekingReader

    out = {}
    for path in bag_reader.bag_files(bag):
        bag_reader._check_magic(path)
        with open(path, "rb") as f:
            try:
                summary = SeekingReader(f).get_summary()
            except Exception:  # noqa: BLE001 - mcap raises many kinds on a broken tail
                summary = None
        if summary is None:
            raise BagError(f"{path}: truncated MCAP file (no valid footer); the live view plays complete bags")
        for channel in summary.channels.values():
            schema = summary.schemas.get(channel.schema_id)
            where = f"{path}: topic {channel.topic}"
            if schema is None or schema.encoding != "ros2msg":
                raise BagError(f"{where} has no ros2msg schema")
            if not ROS_TYPE.fullmatch(schema.name):
                raise BagError(f"{where}: schema name {schema.name!r} is not a ROS type (package/msg/Type)")
            try:
                text = schema.data.decode("utf-8")
                if channel.message_encoding == "cdr":
                    with contextlib.redirect_stderr(io.StringIO()):  # its parser prints the bad line, then raises
                        bag_reader.schema_decoder(schema.name, schema.data)
            except UnicodeDecodeError as exc:
                raise BagError(f"{where}: schema {schema.name} is not UTF-8 text (bad byte at offset {exc.start})") \
                    from None
            except Exception as exc:  # noqa: BLE001 - mcap_ros2 raises its own kinds on a bad definition
                raise BagError(f"{where}: schema {schema.name} does not parse ({' '.join(str(exc).split())[:120]})") \
                    from None
            if channel.message_encoding != "cdr":
                raise BagError(f"{where}: message encoding {channel.message_encoding!r}, the view reads cdr")
            out.setdefault(channel.topic, (channel.topic, schema.name, text))
    return sorted(out.values())


MAX_SPAN_S = 1e7  # simulated seconds one bag may span: 10 000 lifetimes of 10 x 1000 x 0.1 s


def check_playback(bag, topics: list[str] | None, start_s: float) -> None:
    """What playing a bag trusts, checked before any port is taken: each topic's log times never
    go back in the order they were written, --start lies within the bag, and the run settings
    (/gacc/run) give an arena the scene can draw (params.SPECS ranges, finite)."""
    from gacc_ros.interface import topics as T

    last: dict[str, int] = {}
    first = end = None
    for raw in bag_reader.iter_written(bag):
        if raw.t_ns < last.get(raw.topic, raw.t_ns):
            raise BagError(f"{Path(bag)}: topic {raw.topic}: log time {raw.t_ns} ns comes after "
                           f"{last[raw.topic]} ns (times run backwards)")
        last[raw.topic] = raw.t_ns
        if topics is None or raw.topic in topics:
            first = raw.t_ns if first is None else min(first, raw.t_ns)
            end = raw.t_ns if end is None else max(end, raw.t_ns)
        if raw.topic == T.RUN:
            _check_run(bag, raw)
    length = 0.0 if first is None else (end - first) / 1e9
    if length > MAX_SPAN_S:
        raise BagError(f"{Path(bag)}: its messages span {length:.3g} s of simulated time, more than the limit of "
                       f"{MAX_SPAN_S:g} s (a message far after the rest would keep the view waiting)")
    if start_s > length:
        raise BagError(f"--start {start_s:g}: {Path(bag)} lasts {length:.3f} s"
                       f"{' on the topics asked for' if topics else ''}; nothing would be played")


def _check_run(bag, raw) -> None:
    """A /gacc/run message: JSON whose 'params' are a run's parameters, within range."""
    import json

    from gacc_ros import params as P
    from gacc_ros.errors import GaccError

    where = f"{Path(bag)}: /gacc/run at {raw.t_ns} ns"
    try:
        info = json.loads(bag_reader.decode_by_schema(raw.schema, raw.data).data)
    except Exception as exc:  # noqa: BLE001 - a payload that is no std_msgs/String of JSON
        raise BagError(f"{where}: not a std_msgs/String of JSON ({type(exc).__name__})") from None
    params = info.get("params", {}) if isinstance(info, dict) else None
    if not isinstance(params, dict):
        raise BagError(f"{where}: 'params' must be a mapping of the run's parameters")
    try:
        full = P.recorded(params, where)
    except GaccError as exc:
        raise BagError(str(exc)) from None
    if full["zone_size"] >= full["arena_size"]:
        raise BagError(f"{where}: zone_size {full['zone_size']} does not fit in arena_size {full['arena_size']}")


def bag_messages(bag, topics: list[str] | None, start_s: float) -> Iterator[tuple]:
    """The bag's messages from start_s on; no schema text (play_bag advertised every topic with it)."""
    first = None
    for raw in bag_reader.iter_raw(bag, topics):
        first = raw.t_ns if first is None else first
        if raw.t_ns - first >= start_s * 1e9:
            yield raw.topic, raw.type_name, raw.t_ns, raw.data, None


def play_bag(view, bag, rate: float = 1.0, start_s: float = 0.0, topics: list[str] | None = None,
             loop: bool = False, wait_for_viewer: bool = True, stop: threading.Event | None = None,
             on_start=None) -> int:
    """Advertise a bag's topics, wait for a viewer (unless told not to), then play it (again and
    again with loop, until `stop`). Returns the messages published."""
    stop = stop or threading.Event()
    channels = bag_topics(bag)
    known = {t for t, _, _ in channels}
    missing = sorted(set(topics or ()) - known)
    if missing:
        raise BagError(f"{Path(bag)}: no topic {missing[0]} (it has {', '.join(sorted(known))})")
    for topic, type_name, text in channels:
        if topics is None or topic in topics:
            view.add_topic(topic, type_name, text)
    if on_start is not None:
        on_start()
    if wait_for_viewer:
        while not view.subscriptions.any.wait(0.2):
            if stop.is_set():
                return 0
    total = 0
    while not stop.is_set():
        try:
            total += pace(view, bag_messages(bag, topics, start_s), rate, stop)
        except BagError as exc:  # a message the view could not draw: name the bag
            if str(exc).startswith(str(Path(bag))):
                raise
            raise BagError(f"{Path(bag)}: {exc}") from None
        if not loop:
            break
    return total


# -- a running evolution -----------------------------------------------------------------------
class LiveFeed:
    """A BagWriter look-alike that sends a recorder's messages to a LiveView (module docstring)."""

    def __init__(self, view, rate: float):
        self.view, self.rate = view, float(rate)
        self._types: dict[str, str] = {}
        self._lifetime: list[tuple] = []  # write_batch messages since the last flush
        self._next = None  # the newest complete lifetime waiting for the player
        self._wake = threading.Condition()
        self._closing = False
        self._stop = threading.Event()
        self.played = self.skipped = 0
        self._thread = threading.Thread(target=self._play, name="gacc-live-view", daemon=True)
        self._thread.start()

    def add_topic(self, topic: str, type_name: str, qos=None) -> None:
        self._types[topic] = type_name
        self.view.add_topic(topic, type_name)

    def write(self, topic: str, msg, t_ns: int) -> None:
        data = bytes(msg) if isinstance(msg, (bytes, bytearray, memoryview)) else cdr.serialize(msg)
        self.view.publish(topic, self._types[topic], data, int(t_ns))

    def write_batch(self, batch) -> None:
        self._lifetime.extend((t, self._types[t], ns, d, None) for t, d, ns in batch.messages())

    def flush(self) -> None:
        """The end of a generation: its recorded lifetime (if any) is ready to be watched."""
        if not self._lifetime:
            return
        with self._wake:
            if self._next is not None:
                self.skipped += 1
            self._next, self._lifetime = self._lifetime, []
            self._wake.notify()

    def _play(self) -> None:
        while True:
            with self._wake:
                while self._next is None and not self._closing:
                    self._wake.wait()
                lifetime, self._next = self._next, None
            if lifetime is None:
                return
            pace(self.view, lifetime, self.rate, self._stop)
            self.played += 1

    def close(self, finish: bool = True) -> None:
        """Stop: with finish, after the lifetimes still waiting have played (Ctrl-C cuts it short).
        A second call does nothing (the recorder closes its writers after the cli closed this)."""
        if self._closing:
            return
        self.flush()
        with self._wake:
            self._closing = True
            if not finish:
                self._next = None
                self._stop.set()
            self._wake.notify()
        try:
            self._thread.join()
        except KeyboardInterrupt:
            self._stop.set()
            self._thread.join()
            raise
        finally:
            self.view.close()
