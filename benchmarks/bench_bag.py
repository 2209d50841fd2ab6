"""Bag write throughput: BagWriter with rclpy serialization, chunked and compressed, as a
recording run uses it. `run()` returns records {"name", "value", "unit", ...conditions}.

Recording overhead: one lifetime of a 20-robot team on environment 4 (1 epoch x 400
iterations) run bare, then run and recorded at full resolution (batches encoded from the arrays:
sensors and commands of every robot, world state, markers, /tf and /clock every iteration) into
one chunk flushed at the end, as gacc_ros.recording.recorder does for each generation's
showcase lifetime; bare and recorded alternate over the repetitions and both are reported by
their min and median. And that overhead spread over one evolution generation, which records
one such lifetime beside the lifetimes it evaluates. (The per-message recorder this was once compared with is gone: tests/test_cdr.py
keeps it as the batch recorder's oracle.)
"""

from __future__ import annotations

import json
import shutil
import tempfile
import time
from pathlib import Path

from common import conditions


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
            "payload_bytes_per_message": round(payload / n, 1), "file_bytes": size, **conditions()}
    return [
        {"name": f"bag_write_{kind}_{compression}", "value": round(n / elapsed, 1), "unit": "messages/s", **cond},
        {"name": f"bag_write_{kind}_{compression}_mb", "value": round(payload / elapsed / 1e6, 3),
         "unit": "MB/s", **cond},
    ]


REPETITIONS = 40


def _recorded(bag, team, params) -> float:
    """One showcase lifetime recorded as EvolutionRecorder records a generation's: into its run's
    bag (one chunk per generation), flushed whole at the generation's end. Seconds."""
    from gacc_ros.recording.recorder import record_lifetime

    t = time.perf_counter()
    record_lifetime(bag, "4", team, 1, params, 0, 0.0)
    bag.flush()
    return time.perf_counter() - t


def _recording_overhead(repetitions: int = REPETITIONS) -> list[dict]:
    """A lifetime bare and the same lifetime recorded, one after the other in each of
    `repetitions` rounds, so that both see the same load; the min and the median of each."""
    import numpy as np

    from gacc_ros import params as P
    from gacc_ros.evaluation import BatchEvaluator
    from gacc_ros.io.bag_writer import BagWriter
    from gacc_ros.recording.recorder import add_lifetime_topics

    params = P.merge(P.defaults(), {"epochs": 1, "iterations": 400, "genotypes_per_population": 40})
    team = np.random.default_rng(0).uniform(-1, 1, (20, 4, 24))
    ev = BatchEvaluator("4", 20, params)
    tmp = Path(tempfile.mkdtemp())
    bare, recorded = [], []
    try:
        with BagWriter(tmp / "bag", chunk_size=1 << 62, flush_interval_s=None) as bag:  # the recorder's settings
            add_lifetime_topics(bag, 20)  # a run adds them once, at its first recorded lifetime
            ev.evaluate(team[None], np.array([1]))  # compile
            _recorded(bag, team, params)
            for _ in range(repetitions):
                t = time.perf_counter()
                ev.evaluate(team[None], np.array([1]))
                bare.append(time.perf_counter() - t)
                recorded.append(_recorded(bag, team, params))
        size = sum(f.stat().st_size for f in (tmp / "bag").iterdir()) // (repetitions + 1)
    finally:
        shutil.rmtree(tmp)
    lo, mid = (min(bare), min(recorded)), (float(np.median(bare)), float(np.median(recorded)))
    lifetimes_per_generation = 40 // 4 + 2  # CONE: m + e lifetimes (docs/interpretations.md, I-20)
    cond = {"env": "4", "robots": 20, "iterations": 400, "epochs": 1, "messages": 401 * 4 + 400 * 40 + 1,
            "repetitions": repetitions, "simulation_s_min": round(lo[0], 5), "simulation_s_median": round(mid[0], 5),
            "recorded_s_min": round(lo[1], 5), "recorded_s_median": round(mid[1], 5), **conditions()}
    return [
        {"name": "recording one lifetime", "value": round(lo[1] - lo[0], 5), "unit": "s",
         "median": round(mid[1] - mid[0], 5), "bag_bytes_per_lifetime": size, **cond},
        {"name": "recorded lifetime / its simulation", "value": round(lo[1] / lo[0], 1), "unit": "x",
         "median": round(mid[1] / mid[0], 1), **cond},
        {"name": "recording overhead, one CONE generation",
         "value": round(100 * (lo[1] - lo[0]) / (lo[0] * lifetimes_per_generation), 1), "unit": "%",
         "lifetimes_per_generation": lifetimes_per_generation, **cond},
    ]


def run() -> list[dict]:
    records = _recording_overhead()
    for kind, n in (("string_64B", 20000), ("marker_array_10x10", 2000)):
        for compression in ("zstd", "lz4"):
            records += _one(kind, compression, n)
    return records


if __name__ == "__main__":
    print(json.dumps(run(), indent=1))
