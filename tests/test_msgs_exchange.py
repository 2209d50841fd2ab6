"""Two nodes in separate processes exchange every gacc_msgs message and call every service.

The peer is this file run as a script (`python tests/test_msgs_exchange.py --peer`): for each
message type it echoes /gacc_test/to_peer/<Type> back on /gacc_test/from_peer/<Type>, and it
serves every service on /gacc_test/<Service>, answering with a response derived from the
request's bytes. The test fills each message with distinct values in every field (nested
messages, arrays and sequences included), so a field lost or mangled on the wire fails.
New .msg/.srv files are picked up automatically from the installed package.
"""

from __future__ import annotations

import importlib
import math
import re
import select
import subprocess
import sys
import threading
import time
import zlib
from pathlib import Path

import numpy as np
import pytest

pytestmark = [pytest.mark.fast, pytest.mark.ros, pytest.mark.usefixtures("compiled_kernels")]

REQUIRED_MSGS = {"RobotSensors", "MotorCommand", "Pose2D", "RobotState", "BlockState", "Structure",
                 "WorldState", "ControllerWeights", "LifetimeResult", "GenerationSummary"}
REQUIRED_SRVS = {"ResetEpoch", "LoadController", "GetWorldState"}
PEER_LIFETIME_S = 90.0
EXCHANGE_TIMEOUT_S = 30.0

INT_RANGES = {"int8": (-100, 100), "uint8": (0, 250), "int16": (-3000, 3000), "uint16": (0, 60000),
              "int32": (-10**6, 10**6), "uint32": (0, 10**6), "int64": (-10**12, 10**12),
              "uint64": (0, 10**12), "octet": (0, 255), "char": (0, 127)}


# -- interfaces and values -------------------------------------------------------------------

def interface_names(kind: str) -> list[str]:
    """Names of the installed gacc_msgs interfaces of a kind ("msg" or "srv")."""
    from ament_index_python.packages import get_package_share_directory

    share = Path(get_package_share_directory("gacc_msgs")) / kind
    return sorted(p.stem for p in share.glob(f"*.{kind}"))


def interface(kind: str, name: str):
    return getattr(importlib.import_module(f"gacc_msgs.{kind}"), name)


def fill(msg, rng: np.random.Generator):
    """Set every field of msg (recursively) to a random, non-default value; return msg."""
    from rosidl_parser import definition as d

    def value(t):
        if isinstance(t, d.NamespacedType):
            cls = getattr(importlib.import_module(".".join(t.namespaces)), t.name)
            return fill(cls(), rng)
        if isinstance(t, (d.UnboundedString, d.BoundedString, d.UnboundedWString, d.BoundedWString)):
            s = f"v{int(rng.integers(10**6))}"
            return s[: t.maximum_size] if hasattr(t, "maximum_size") else s
        if isinstance(t, d.BasicType):
            if t.typename == "boolean":
                return True  # the default is False
            if t.typename in ("float", "double", "long double"):
                # multiples of 1/64: exact in float32 too, so equality after the trip is exact
                return float(rng.integers(1, 64 * 100)) / 64.0
            lo, hi = INT_RANGES[t.typename]
            v = int(rng.integers(max(lo, 1), hi + 1))
            return bytes([v]) if t.typename == "octet" else v
        raise TypeError(f"no filler for {t!r}")

    def values(t):
        if isinstance(t, d.Array):
            return [value(t.value_type) for _ in range(t.size)]
        if isinstance(t, d.AbstractSequence):
            n = 3 if not isinstance(t, d.BoundedSequence) else min(3, t.maximum_size)
            return [value(t.value_type) for _ in range(n)]
        return value(t)

    for name, slot_type in zip(msg.get_fields_and_field_types(), msg.SLOT_TYPES):
        setattr(msg, name, values(slot_type))
    return msg


def differences(a, b, path: str = "") -> list[str]:
    """Field paths where a and b differ (empty when equal), comparing values, not identity."""
    if hasattr(a, "get_fields_and_field_types"):
        if type(a) is not type(b):
            return [f"{path}: {type(a).__name__} != {type(b).__name__}"]
        out = []
        for name in a.get_fields_and_field_types():
            out += differences(getattr(a, name), getattr(b, name), f"{path}.{name}" if path else name)
        return out
    if isinstance(a, (list, tuple, np.ndarray)) or type(a).__name__ == "array":
        a, b = list(a), list(b)
        if len(a) != len(b):
            return [f"{path}: length {len(a)} != {len(b)}"]
        out = []
        for i, (x, y) in enumerate(zip(a, b)):
            out += differences(x, y, f"{path}[{i}]")
        return out
    if isinstance(a, float) or isinstance(b, float):
        return [] if math.isclose(float(a), float(b), rel_tol=0, abs_tol=0) else [f"{path}: {a!r} != {b!r}"]
    return [] if a == b else [f"{path}: {a!r} != {b!r}"]


def canonical(value) -> str:
    """A text form of a message's field values (not its wire bytes: an empty message's
    placeholder byte is not guaranteed to be the same in two processes)."""
    if hasattr(value, "get_fields_and_field_types"):
        return "{" + ",".join(f"{k}={canonical(getattr(value, k))}" for k in value.get_fields_and_field_types()) + "}"
    if isinstance(value, (list, tuple, np.ndarray)) or type(value).__name__ == "array":
        return "[" + ",".join(canonical(v) for v in value) + "]"
    return repr(value.item() if isinstance(value, np.generic) else value)


def expected_response(srv, request):
    """The response the peer gives: filled from a seed taken from the request's field values."""
    seed = zlib.crc32(canonical(request).encode())
    return fill(srv.Response(), np.random.default_rng(seed))


def qos():
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


# -- the peer process ---------------------------------------------------------------------------

def peer_main() -> int:
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    rclpy.init()
    node = rclpy.create_node("gacc_test_peer")
    keep = []
    for name in interface_names("msg"):
        cls = interface("msg", name)
        pub = node.create_publisher(cls, f"/gacc_test/from_peer/{name}", qos())
        keep.append(pub)
        keep.append(node.create_subscription(cls, f"/gacc_test/to_peer/{name}", pub.publish, qos()))
    for name in interface_names("srv"):
        srv = interface("srv", name)

        def answer(request, response, srv=srv):
            return expected_response(srv, request)

        keep.append(node.create_service(srv, f"/gacc_test/{name}", answer))

    stop = threading.Event()

    def watch_stdin():  # the test closes our stdin to stop us
        sys.stdin.read()
        stop.set()

    threading.Thread(target=watch_stdin, daemon=True).start()
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    print("READY", flush=True)
    deadline = time.monotonic() + PEER_LIFETIME_S
    while not stop.is_set() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    node.destroy_node()
    rclpy.shutdown()
    return 0


# -- the test -------------------------------------------------------------------------------------

def start_peer(env: dict[str, str]) -> subprocess.Popen:
    peer = subprocess.Popen([sys.executable, __file__, "--peer"], env=env, text=True,
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    ready, _, _ = select.select([peer.stdout], [], [], 30.0)
    line = peer.stdout.readline() if ready else ""
    if line.strip() != "READY":
        peer.kill()
        _, err = peer.communicate(timeout=10)
        raise AssertionError(f"peer did not start (got {line!r}); its stderr:\n{err[-3000:]}")
    return peer


def stop_peer(peer: subprocess.Popen) -> str:
    try:
        _, err = peer.communicate(input="", timeout=15)
    except subprocess.TimeoutExpired:
        peer.kill()
        _, err = peer.communicate()
    return err


def test_every_field_is_documented():
    """docs/messages.md has a section per interface with a row per field (source files, no ROS)."""
    root = Path(__file__).resolve().parent.parent
    docs = (root / "docs" / "messages.md").read_text()
    sections = {m.group(1): m.group(2) for m in re.finditer(r"^### (\w+)\n(.*?)(?=^##|\Z)", docs, re.M | re.S)}
    pkg = root / "msg_defs" / "gacc_msgs"  # interface files only (cmake/ holds build helpers)
    sources = sorted([*pkg.glob("msg/*.msg"), *pkg.glob("srv/*.srv")])
    assert {p.stem for p in sources} >= REQUIRED_MSGS | REQUIRED_SRVS
    for path in sources:
        assert path.stem in sections, f"docs/messages.md has no section for {path.stem}"
        for line in path.read_text().splitlines():
            line = line.split("#", 1)[0].strip()
            if not line or line == "---" or "=" in line:  # comments, separator, constants
                continue
            field = line.split()[1]
            assert f"| {field} |" in sections[path.stem], f"{path.stem}.{field} is not in docs/messages.md"


def test_installed_interfaces_include_the_required_ones(ros_workspace):
    assert REQUIRED_MSGS <= set(interface_names("msg"))
    assert REQUIRED_SRVS <= set(interface_names("srv"))
    from gacc_msgs.msg import RobotSensors

    assert len(RobotSensors().ir) == 8 and len(RobotSensors().light) == 8


def test_every_message_and_service_crosses_processes(ros_workspace, ros_subprocess_env):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    msg_names, srv_names = interface_names("msg"), interface_names("srv")
    rng = np.random.default_rng(20240601)
    sent = {name: fill(interface("msg", name)(), rng) for name in msg_names}
    for name, msg in sent.items():  # the filler must really set fields, or the test proves nothing
        assert differences(msg, type(msg)()), f"{name}: filled message equals the default"

    peer = start_peer(ros_subprocess_env)
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node("gacc_test_driver", context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        received: dict[str, object] = {}
        subs = [node.create_subscription(interface("msg", name), f"/gacc_test/from_peer/{name}",
                                         lambda m, name=name: received.setdefault(name, m), qos())
                for name in msg_names]
        pubs = {name: node.create_publisher(interface("msg", name), f"/gacc_test/to_peer/{name}", qos())
                for name in msg_names}
        for name, pub in pubs.items():
            pub.publish(sent[name])

        requests = {name: fill(interface("srv", name).Request(), rng) for name in srv_names}
        clients = {name: node.create_client(interface("srv", name), f"/gacc_test/{name}") for name in srv_names}
        futures = {}
        deadline = time.monotonic() + EXCHANGE_TIMEOUT_S
        while time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
            for name, client in clients.items():
                if name not in futures and client.service_is_ready():
                    futures[name] = client.call_async(requests[name])
            if len(received) == len(msg_names) and len(futures) == len(srv_names) \
                    and all(f.done() for f in futures.values()):
                break
        del subs
    finally:
        rclpy.shutdown(context=context)
        err = stop_peer(peer)

    missing = sorted(set(msg_names) - set(received))
    assert not missing, f"no echo for {missing}; peer stderr:\n{err[-2000:]}"
    for name in msg_names:
        assert differences(sent[name], received[name]) == [], f"{name} changed on the way"
    unanswered = sorted(n for n in srv_names if n not in futures or not futures[n].done())
    assert not unanswered, f"no response from {unanswered}; peer stderr:\n{err[-2000:]}"
    for name in srv_names:
        expected = expected_response(interface("srv", name), requests[name])
        assert differences(expected, futures[name].result()) == [], f"{name} response differs"

    # A few fields by name, as the nodes will use them.
    sensors, world = received["RobotSensors"], received["WorldState"]
    assert list(sensors.ir) == list(sent["RobotSensors"].ir) and len(sensors.ir) == 8
    assert sensors.robot_id == sent["RobotSensors"].robot_id
    assert [r.pose.theta for r in world.robots] == [r.pose.theta for r in sent["WorldState"].robots]
    assert received["ControllerWeights"].method == sent["ControllerWeights"].method
    assert peer.returncode == 0, f"peer exited {peer.returncode}:\n{err[-2000:]}"


if __name__ == "__main__" and "--peer" in sys.argv:
    sys.exit(peer_main())
