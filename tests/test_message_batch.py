"""MessageBatch: many messages as arrays, and BagWriter.write_batch writing them as
BagWriter.write writes them one by one."""

from __future__ import annotations

import numpy as np
import pytest
from mcap.reader import make_reader

from gacc_ros.io.bag_writer import BagWriter
from gacc_ros.io.message_batch import MessageBatch

pytestmark = [pytest.mark.fast]


def _messages(n: int):
    rng = np.random.default_rng(3)
    topics = [("/a", "/b", "/c")[k] for k in rng.integers(0, 3, n)]
    datas = [rng.integers(0, 256, int(rng.integers(0, 300)), dtype=np.uint8).tobytes() for _ in range(n)]
    times = np.sort(rng.integers(0, 10**9, n)).tolist()
    return topics, datas, times


def test_a_batch_gives_back_its_messages_in_order():
    topics, datas, times = _messages(200)
    batch = MessageBatch.of(topics, datas, times)
    assert len(batch) == 200 and sorted(batch.topics) == ["/a", "/b", "/c"]  # each name once
    assert list(batch.messages()) == list(zip(topics, datas, times))


def test_a_batch_whose_sizes_miss_its_payload_is_refused():
    with pytest.raises(ValueError, match="sizes add up to 5 bytes, payload has 4"):
        MessageBatch(["/a"], np.zeros(2, np.int64), np.zeros(2, np.int64), np.array([2, 3]), b"abcd")
    with pytest.raises(ValueError, match="2 topics, 1 times"):
        MessageBatch(["/a"], np.zeros(2, np.int64), np.zeros(1, np.int64), np.array([2, 2]), b"abcd")


def _records(path):
    with open(path / f"{path.name}_0.mcap", "rb") as f:
        reader = make_reader(f)
        out = [(ch.topic, m.log_time, m.publish_time, m.sequence, m.data) for _, ch, m in reader.iter_messages()]
        return out, reader.get_summary().statistics


def test_write_batch_writes_what_write_writes(tmp_path):
    """Same records (topic, times, sequence, bytes) and statistics, over many small chunks, and
    after messages written one by one (sequences go on from them)."""
    topics, datas, times = _messages(600)
    for name in ("single", "batch"):
        with BagWriter(tmp_path / name, chunk_size=4096) as bag:
            for t in ("/a", "/b", "/c"):
                bag.add_topic(t, "std_msgs/msg/String")
            for k in range(50):
                bag.write(topics[k], datas[k], times[k])
            if name == "single":
                for k in range(50, 600):
                    bag.write(topics[k], datas[k], times[k])
            else:
                bag.write_batch(MessageBatch.of(topics[50:], datas[50:], times[50:]))
    (single, s_stats), (batch, b_stats) = _records(tmp_path / "single"), _records(tmp_path / "batch")
    assert batch == single and len(batch) == 600
    assert b_stats.chunk_count > 5
    assert (b_stats.message_count, b_stats.channel_message_counts, b_stats.message_start_time,
            b_stats.message_end_time) == (s_stats.message_count, s_stats.channel_message_counts,
                                          s_stats.message_start_time, s_stats.message_end_time)
