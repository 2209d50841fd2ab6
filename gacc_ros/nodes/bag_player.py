"""Publishing a bag with its recorded timing (`gacc replay`): a short-lived ROS node.

Messages are published as the recorded CDR bytes (no decode/encode round trip), each topic
with the QoS its original publisher offered. A topic whose recorded type hash is not the
installed type's (the bag was recorded before a field was added, say) would reach every
subscriber as bytes it cannot deserialize, so the player refuses such a bag, unless asked to
republish those topics decoded by the bag's own definitions and re-encoded as the installed
type, field by field (`by_bag_schema`).
"""

from __future__ import annotations

import importlib
import sys
import time

import yaml

from gacc_ros.errors import BagError
from gacc_ros.io.bag_reader import bag_info, decode_by_schema, iter_raw, message_class, type_change


def qos_from_yaml(text: str):
    """The first offered QoS profile recorded for a topic (bag v9 strings or v8 integers)."""
    from rclpy.duration import Duration
    from rclpy.qos import (DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile,
                           ReliabilityPolicy)

    try:
        profiles = yaml.safe_load(text) if text else None
    except yaml.YAMLError:
        profiles = None
    if not profiles:
        return QoSProfile(depth=10)
    p = profiles[0]

    def policy(enum, value, default):
        if isinstance(value, int):
            return enum(value)
        return enum.__members__.get(str(value).upper(), default)

    def dur(d):
        return Duration(seconds=int(d.get("sec", 0)), nanoseconds=int(d.get("nsec", 0))) if d else Duration()

    return QoSProfile(
        history=policy(HistoryPolicy, p.get("history"), HistoryPolicy.KEEP_LAST),
        depth=max(1, int(p.get("depth") or 10)),
        reliability=policy(ReliabilityPolicy, p.get("reliability"), ReliabilityPolicy.RELIABLE),
        durability=policy(DurabilityPolicy, p.get("durability"), DurabilityPolicy.VOLATILE),
        deadline=dur(p.get("deadline")), lifespan=dur(p.get("lifespan")),
        liveliness=policy(LivelinessPolicy, p.get("liveliness"), LivelinessPolicy.SYSTEM_DEFAULT),
        liveliness_lease_duration=dur(p.get("liveliness_lease_duration")),
        avoid_ros_namespace_conventions=bool(p.get("avoid_ros_namespace_conventions", False)),
    )


def due(t_ns: int, first_ns: int, rate: float) -> float:
    """Seconds after the first replayed message at which the message logged at t_ns goes out."""
    return (t_ns - first_ns) / 1e9 / rate


def converted(src, cls):
    """A message of the installed class cls with the fields of src (a message decoded by the
    bag's definition) that cls has; a field the bag lacks keeps its default."""
    out = cls()
    for name, kind in cls.get_fields_and_field_types().items():
        if not hasattr(src, name):
            continue
        value, nested = getattr(src, name), _message_class(kind)
        if nested is not None:
            value = [converted(v, nested) for v in value] if _is_array(kind) else converted(value, nested)
        setattr(out, name, value)
    return out


def _is_array(kind: str) -> bool:
    return kind.startswith("sequence<") or kind.endswith("]")


def _message_class(kind: str):
    """The class of a field type such as 'std_msgs/Header' or 'sequence<gacc_msgs/RobotState>'
    (None for a primitive type)."""
    base = kind.removeprefix("sequence<").split(">")[0].split(",")[0].split("[")[0].strip()
    if "/" not in base:
        return None
    pkg, name = base.split("/")
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


def changed_topics(wanted) -> dict[str, str]:
    """topic -> why its recorded type is not the installed one, for the topics to replay."""
    return {name: why for name, t in wanted.items() if (why := type_change(t)) is not None}


def refusal(bag, changed: dict[str, str]) -> str:
    name = sorted(changed)[0]
    more = f" (and {len(changed) - 1} more topic(s))" if len(changed) > 1 else ""
    return (f"{bag}: {name}: {changed[name]}{more}: subscribers of the installed type could not decode it; "
            "record the bag again, or replay with --by-bag-schema to republish it decoded by the bag's own definitions")


def replay(bag, rate=1.0, start_s=0.0, topics=None, delay_s=0.5, linger_s=1.0, node_name="gacc_replay",
           by_bag_schema=False):
    """Publish the bag's messages at their recorded spacing / ``rate``; returns
    (messages published, topics, wall seconds). A topic whose recorded type is not the
    installed one is refused (BagError), or with by_bag_schema re-encoded as the installed type."""
    info = bag_info(bag)
    if topics:
        missing = sorted(set(topics) - set(info.topics))
        if missing:
            raise BagError(f"{bag}: no topic(s) {', '.join(missing)} in the bag")
    wanted = {name: t for name, t in info.topics.items() if not topics or name in topics}
    if not wanted or info.start_ns is None:
        raise BagError(f"{bag}: nothing to replay (no messages on the selected topics)")
    changed = changed_topics(wanted)
    if changed and not by_bag_schema:
        raise BagError(refusal(bag, changed))

    import rclpy

    rclpy.init()
    node = rclpy.create_node(node_name)
    try:
        pubs = {}
        for name, t in wanted.items():
            cls = message_class(t.type_name)
            if cls is None:
                print(f"gacc replay: skipping {name}: type {t.type_name} is not installed "
                      "(source its install/setup.sh)", file=sys.stderr)
                continue
            pubs[name] = node.create_publisher(cls, name, qos_from_yaml(t.qos))
        time.sleep(max(0.0, delay_s))
        t_from = info.start_ns + int(start_s * 1e9)
        count, first, wall0 = 0, None, time.monotonic()
        for raw in iter_raw(bag, topics=list(pubs)):
            if raw.t_ns < t_from:
                continue
            if first is None:
                first, wall0 = raw.t_ns, time.monotonic()
            wait = wall0 + due(raw.t_ns, first, rate) - time.monotonic()
            if wait > 0:
                time.sleep(wait)
            if raw.topic in changed:
                pubs[raw.topic].publish(converted(decode_by_schema(raw.schema, raw.data), message_class(raw.type_name)))
            else:
                pubs[raw.topic].publish(raw.data)
            count += 1
        wall = time.monotonic() - wall0
        # DDS sends asynchronously: leaving at once would drop what is still in flight
        from rclpy.duration import Duration

        for pub in pubs.values():
            pub.wait_for_all_acked(Duration(seconds=linger_s))
        return count, len(pubs), wall
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
