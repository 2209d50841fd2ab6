"""A minimal Foxglove WebSocket client for the live-view tests, written from the protocol, not
from our server code: JSON control messages (serverInfo, advertise, subscribe) and binary
messageData frames (opcode 1, uint32 subscription id, uint64 log time, payload).

foxglove-sdk 0.30 accepts only the subprotocol `foxglove.sdk.v1` (the same protocol as
`foxglove.websocket.v1` under a new name); the client offers both, as the Foxglove app does.
Payloads are decoded by independent decoders: protobuf from the advertised FileDescriptorSet
(foxglove.SceneUpdate), mcap_ros2 from the advertised ros2msg text (gacc_msgs, CDR).
"""

from __future__ import annotations

import base64
import contextlib
import json
import struct
import time

SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]


class Client:
    def __init__(self, url: str, timeout: float = 60.0):
        from websockets.sync.client import connect

        self._open = contextlib.ExitStack()  # websockets 17 wants its connection entered as a context
        self.ws = self._open.enter_context(connect(url, subprotocols=SUBPROTOCOLS, open_timeout=timeout, proxy=None))
        self.server_info = None
        self.channels: dict[str, dict] = {}  # topic -> advertised channel
        self._subs: dict[int, str] = {}  # subscription id -> topic
        self._decoders: dict[str, object] = {}

    def close(self) -> None:
        self._open.close()

    def _control(self, text: str) -> None:
        msg = json.loads(text)
        if msg["op"] == "serverInfo":
            self.server_info = msg
        elif msg["op"] == "advertise":
            for ch in msg["channels"]:
                self.channels[ch["topic"]] = ch

    def wait_for_topics(self, topics, timeout: float = 60.0) -> None:
        end = time.monotonic() + timeout
        while not set(topics) <= set(self.channels):
            left = end - time.monotonic()
            if left <= 0:
                raise TimeoutError(f"not advertised within {timeout} s: {sorted(set(topics) - set(self.channels))}")
            frame = self.ws.recv(timeout=left)
            if isinstance(frame, str):
                self._control(frame)

    def subscribe(self, topics) -> None:
        subs = []
        for topic in topics:
            sid = len(self._subs) + 1
            self._subs[sid] = topic
            subs.append({"id": sid, "channelId": self.channels[topic]["id"]})
        self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))

    def unsubscribe(self, topics) -> None:
        ids = [sid for sid, topic in self._subs.items() if topic in set(topics)]
        self.ws.send(json.dumps({"op": "unsubscribe", "subscriptionIds": ids}))
        for sid in ids:
            del self._subs[sid]

    def collect(self, until, timeout: float = 60.0) -> dict[str, list[tuple[int, bytes]]]:
        """topic -> [(log time, payload)] until until(received) is true (or the server closes)."""
        got: dict[str, list] = {t: [] for t in self._subs.values()}
        end = time.monotonic() + timeout
        while not until(got):
            left = end - time.monotonic()
            if left <= 0:
                raise TimeoutError(f"after {timeout} s: " + ", ".join(f"{t}: {len(v)}" for t, v in got.items()))
            frame = self.ws.recv(timeout=left)
            if isinstance(frame, str):
                self._control(frame)
                continue
            if frame[0] != 1:  # 2: the server's time (op + 8 bytes), not a message
                continue
            _, sid, log_time = struct.unpack_from("<BIQ", frame, 0)
            if sid not in self._subs:  # sent before the server read our unsubscribe
                continue
            got[self._subs[sid]].append((log_time, bytes(frame[13:])))
        return got

    def decode(self, topic: str, payload: bytes):
        """A payload of `topic` decoded with the schema the server advertised for it."""
        if topic not in self._decoders:
            ch = self.channels[topic]
            if ch["encoding"] == "protobuf":
                self._decoders[topic] = _protobuf_class(ch["schemaName"], ch["schema"]).FromString
            else:
                assert ch["encoding"] == "cdr" and ch["schemaEncoding"] == "ros2msg", ch
                from mcap.records import Schema
                from mcap_ros2.decoder import DecoderFactory

                schema = Schema(id=1, name=ch["schemaName"], encoding="ros2msg", data=ch["schema"].encode())
                self._decoders[topic] = DecoderFactory().decoder_for("cdr", schema)
        return self._decoders[topic](payload)


def _protobuf_class(name: str, schema_b64: str):
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

    files = descriptor_pb2.FileDescriptorSet.FromString(base64.b64decode(schema_b64))
    pool = descriptor_pool.DescriptorPool()
    pending = list(files.file)
    while pending:  # add each file after its dependencies
        before = len(pending)
        for f in list(pending):
            try:
                pool.Add(f)
                pending.remove(f)
            except TypeError:
                continue
        assert len(pending) < before, f"unresolvable schema files: {[f.name for f in pending]}"
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(name))


def read_url(proc, timeout: float = 300.0) -> str:
    """The ws:// address a `gacc ... --live`/`gacc view` child prints (its first such line).
    Lines are read by a thread, so a child that prints nothing cannot block the test past timeout."""
    import queue
    import threading

    lines: queue.Queue = queue.Queue()
    proc.lines = lines  # the rest of the child's stdout arrives here (rest_of_output)
    threading.Thread(target=lambda: [lines.put(line) for line in iter(proc.stdout.readline, "")] + [lines.put(None)],
                     daemon=True).start()
    seen, end = [], time.monotonic() + timeout
    while (left := end - time.monotonic()) > 0:
        try:
            line = lines.get(timeout=left)
        except queue.Empty:
            break
        if line is None:
            break
        seen.append(line)
        for word in line.split():
            if word.startswith("ws://"):
                return word
    raise AssertionError(f"no live view address printed within {timeout} s: {''.join(seen)}")


def rest_of_output(proc, timeout: float = 300.0) -> tuple[str, str]:
    """(stdout after the address line, stderr) of a child read_url has started reading, once it ends."""
    proc.wait(timeout=timeout)
    out = []
    while (line := proc.lines.get(timeout=timeout)) is not None:
        out.append(line)
    return "".join(out), proc.stderr.read()


def addresses(url: str) -> str:
    """ws://localhost:PORT -> ws://127.0.0.1:PORT (no name lookup in the test)."""
    return url.replace("localhost", "127.0.0.1")
