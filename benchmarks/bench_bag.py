"""Bag write throughput: BagWriter with rclpy serialization, chunked and compressed, as a
recording run uses it. `run()` returns records {"name", "value", "unit", ...conditions}.

The 'recording overhead on a lifetime' record needs the world (gacc_ros.evaluation) and is
added beside these once it exists.
"""

from __future__ import annotations

import json
import shutil
import tempfile
import time
from pathlib import Path


def _messages(kind: str, n: int):
    if kind == "string_64B":
        from std_msgs.msg import String

        return "std_msgs/msg/String", [String(data=f"{i:08d}" + "x" * 56) for i in range(n)]
    from geometry_msgs.msg import Point
    from visualization_msgs.msg import Marker, MarkerArray

    msgs = []
    for i in range(n):  # one marker per robot and block: the size of a world-state snapshot
        arr = MarkerArray()
        for k in range(10):
            m = Marker(ns="world", id=k, type=Marker.CUBE_LIST)
            m.points = [Point(x=0.01 * j + i, y=0.02 * k, z=0.0) for j in range(10)]
            arr.markers.append(m)
        msgs.append(arr)
    return "visualization_msgs/msg/MarkerArray", msgs


def _one(kind: str, compression: str, n: int) -> list[dict]:
    from rclpy.serialization import serialize_message

    from gacc_ros.io.bag_writer import BagWriter

    type_name, msgs = _messages(kind, n)
    payload = sum(len(serialize_message(m)) for m in msgs)
    tmp = Path(tempfile.mkdtemp(prefix="bench_bag_"))
    try:
        start = time.perf_counter()
        with BagWriter(tmp / "bag", compression=compression) as bag:
            bag.add_topic("/bench", type_name)
            for i, m in enumerate(msgs):
                bag.write("/bench", m, i * 1_000_000)
        elapsed = time.perf_counter() - start
        size = sum(f.stat().st_size for f in (tmp / "bag").iterdir())
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    cond = {"message": kind, "compression": compression, "messages": n,
            "payload_bytes_per_message": round(payload / n, 1), "file_bytes": size}
    return [
        {"name": f"bag_write_{kind}_{compression}", "value": round(n / elapsed, 1), "unit": "messages/s", **cond},
        {"name": f"bag_write_{kind}_{compression}_mb", "value": round(payload / elapsed / 1e6, 3),
         "unit": "MB/s", **cond},
    ]


def run() -> list[dict]:
    records = []
    for kind, n in (("string_64B", 20000), ("marker_array_10x10", 2000)):
        for compression in ("zstd", "lz4"):
            records += _one(kind, compression, n)
    return records


if __name__ == "__main__":
    print(json.dumps(run(), indent=1))
