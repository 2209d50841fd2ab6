"""Many messages for a bag at once, as arrays: what BagWriter.write_batch takes.

A recorded lifetime is about 17,000 messages; keeping them as one payload buffer with arrays
of topics, times and sizes lets the writer lay them into MCAP chunks with numpy, without a
Python object per message.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import accumulate

import numpy as np


@dataclass(frozen=True)
class MessageBatch:
    """Message k is on ``topics[topic[k]]`` at ``t_ns[k]`` [ns]; its CDR bytes are the
    ``sizes[k]`` bytes of ``payload`` after those of messages 0..k-1. Messages are in bag order.

    topics: distinct topic names; topic, t_ns, sizes: (n,) int64; payload: bytes of sum(sizes).
    """

    topics: list
    topic: np.ndarray
    t_ns: np.ndarray
    sizes: np.ndarray
    payload: bytes

    def __post_init__(self):
        n = len(self.topic)
        if not (len(self.t_ns) == len(self.sizes) == n):
            raise ValueError(f"message batch: {n} topics, {len(self.t_ns)} times and {len(self.sizes)} sizes")
        if int(np.sum(self.sizes)) != len(self.payload):
            raise ValueError(f"message batch: sizes add up to {int(np.sum(self.sizes))} bytes, payload has "
                             f"{len(self.payload)}")

    @classmethod
    def of(cls, topics: list, datas: list, t_ns: list) -> "MessageBatch":
        """From one topic name, one bytes object and one time per message."""
        names = list(dict.fromkeys(topics))
        index = {t: k for k, t in enumerate(names)}
        n = len(datas)
        return cls(names, np.fromiter(map(index.__getitem__, topics), np.int64, n),
                   np.asarray(t_ns, np.int64).reshape(n), np.fromiter(map(len, datas), np.int64, n),
                   b"".join(datas))

    def __len__(self) -> int:
        return len(self.topic)

    def messages(self):
        """(topic, bytes, t_ns) per message, in order."""
        sizes = self.sizes.tolist()
        for name, t, end, size in zip(self.topic.tolist(), self.t_ns.tolist(), accumulate(sizes), sizes):
            yield self.topics[name], self.payload[end - size:end], t
