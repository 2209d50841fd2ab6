"""The live view's WebSocket server (foxglove-sdk): ros2msg channels and the arena as a scene.

Every topic it is given becomes a channel of the same name with message encoding `cdr` and
its `ros2msg` schema (the full definition that bags carry, io/msgdef.py, or the bag's own), so
Foxglove decodes sensors, commands, states, markers and generation summaries as it would from
a ROS graph. Each /world/state is also drawn as a SceneUpdate on /world/scene (view/scene.py),
at most SCENE_HZ times a wall-clock second: decoding a state in Python takes about 2 ms.

The server advertises the Time capability and broadcasts the simulated time of each state, so
Foxglove's clock follows the simulation. No ROS: nothing here imports rclpy.
"""

from __future__ import annotations

import json
import threading
import time

from gacc_ros.errors import BagError, GaccError
from gacc_ros.interface import topics
from gacc_ros.io import bag_reader, msgdef
from gacc_ros.view.scene import Geometry, scene_update

SCENE = "/world/scene"
SCENE_HZ = 20.0
DEFAULT_PORT = 8765  # Foxglove's default for a WebSocket connection
SDK_PIN = "foxglove-sdk==0.30.3"  # as requirements.lock


def _sdk():
    try:
        import foxglove
    except ImportError:
        raise GaccError(f"the live view needs the Foxglove SDK: pip install {SDK_PIN}") from None
    return foxglove


class _Subscriptions:
    """foxglove ServerListener: tracks subscriptions, so a player can wait for a viewer.

    The SDK calls on_unsubscribe when a viewer unsubscribes, once per subscribed channel when
    it disconnects, and when a subscribed channel goes away; each is an ordinary event."""

    def __init__(self):
        self.any = threading.Event()  # someone has subscribed (stays set)
        self._lock = threading.Lock()
        self._held: set[tuple[int, int]] = set()  # (client id, channel id) now subscribed

    def on_subscribe(self, client, channel) -> None:
        with self._lock:
            self._held.add((client.id, channel.id))
        self.any.set()

    def on_unsubscribe(self, client, channel) -> None:
        with self._lock:
            self._held.discard((client.id, channel.id))

    @property
    def active(self) -> int:
        """How many (viewer, channel) subscriptions are open now."""
        with self._lock:
            return len(self._held)


class LiveView:
    """A Foxglove WebSocket server on host:port (port 0: any free one; `port` is the real one)."""

    def __init__(self, host: str = "127.0.0.1", port: int = DEFAULT_PORT, params: dict | None = None,
                 name: str = "gacc_ros live view"):
        fox = _sdk()
        self._fox = fox
        self._ctx = fox.Context()
        self.subscriptions = _Subscriptions()
        try:
            self._server = fox.start_server(name=name, host=host, port=port, context=self._ctx,
                                            capabilities=[fox.Capability.Time],
                                            server_listener=self.subscriptions)
        except RuntimeError as exc:
            why = " ".join(str(exc).split())
            if "in use" in why:
                raise GaccError(f"--port {port}: address already in use on {host} (another program holds it; "
                                "choose another port, or --port 0 for any free one)") from None
            raise GaccError(f"cannot start the live view on {host}:{port} ({why})") from None
        self.host, self.port = host, int(self._server.port)
        self.url = f"ws://{'localhost' if host == '127.0.0.1' else host}:{self.port}"
        from foxglove.channels import SceneUpdateChannel

        self._scene = SceneUpdateChannel(SCENE, context=self._ctx)
        self._channels: dict[str, object] = {}
        self._schemas: dict[str, tuple[str, bytes]] = {}  # topic -> (type, definition), to decode by
        self._lock = threading.Lock()  # the player thread and the evolution thread both publish
        self.geometry = Geometry.of(params)
        self._last_scene = -1.0
        self._held = None  # the newest state not drawn yet (throttled): (data, t_ns)
        self.scenes = 0
        self.messages = 0

    # -- channels ---------------------------------------------------------------------------
    def add_topic(self, topic: str, type_name: str, schema_text: str | None = None) -> None:
        """Advertise `topic` now (a viewer can subscribe before its first message)."""
        with self._lock:
            self._channel(topic, type_name, schema_text)

    def _channel(self, topic: str, type_name: str, schema_text: str | None):
        channel = self._channels.get(topic)
        if channel is None:
            text = schema_text if schema_text is not None else msgdef.full_definition(type_name)
            schema = self._fox.Schema(name=type_name, encoding="ros2msg", data=text.encode("utf-8"))
            channel = self._channels[topic] = self._fox.Channel(topic, schema=schema, message_encoding="cdr",
                                                                context=self._ctx)
            self._schemas[topic] = (type_name, text.encode("utf-8"))
        return channel

    # -- messages ---------------------------------------------------------------------------
    def publish(self, topic: str, type_name: str, data: bytes, t_ns: int, schema_text: str | None = None) -> None:
        """One CDR message on `topic` at (simulated) time t_ns; a state also updates the scene."""
        with self._lock:
            self._channel(topic, type_name, schema_text).log(bytes(data), log_time=int(t_ns))
            self.messages += 1
            if topic == topics.RUN:
                self._read_run(data)
            elif topic == topics.STATE:
                self._server.broadcast_time(int(t_ns))
                self._held = (data, int(t_ns))
                if time.monotonic() - self._last_scene >= 1.0 / SCENE_HZ:
                    self._draw()

    def flush_scene(self) -> None:
        """Draw the newest state if the throttle held it back (the end of an epoch, of a bag)."""
        with self._lock:
            self._draw()

    def _draw(self) -> None:
        if self._held is None:
            return
        data, t_ns = self._held
        self._held = None
        try:
            scene = scene_update(self._decode(topics.STATE, data), self.geometry, t_ns)
        except Exception as exc:  # noqa: BLE001 - bytes that are no WorldState of the channel's schema
            why = " ".join(f"{type(exc).__name__}: {exc}".split())[:160]
            raise BagError(f"{topics.STATE} at {t_ns} ns: {len(data)} bytes that are no WorldState ({why})") from None
        self._scene.log(scene, log_time=t_ns)
        self._last_scene = time.monotonic()
        self.scenes += 1

    def _decode(self, topic: str, data: bytes):
        """A message as an object with its field names, from the channel's schema (mcap_ros2; no rclpy)."""
        return bag_reader.schema_decoder(*self._schemas[topic])(bytes(data))

    def _read_run(self, data: bytes) -> None:
        """A run's settings (/gacc/run, std_msgs/String of JSON) fix the arena the scene draws."""
        try:
            info = json.loads(self._decode(topics.RUN, data).data)
            self.geometry = Geometry.of(info.get("params"))
        except (ValueError, AttributeError, TypeError, GaccError):
            pass  # a run message of another writer: keep the default arena

    def close(self) -> None:
        self._server.stop()
