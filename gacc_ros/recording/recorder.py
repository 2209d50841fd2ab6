"""Recording an embedded evolution to a rosbag2 MCAP bag.

Always recorded: the run's settings once (/gacc/run, JSON), each generation's summary
(/evolution/generation_summary) and its fittest team's genotypes (/evolution/team, one
ControllerWeights per robot). For selected lifetimes, every `record_every` generations (by
default each generation's fittest team), a showcase lifetime of that team is re-run and
recorded at full resolution: /clock, /robot_<i>/sensors, /robot_<i>/motor_cmd, /world/state,
/world/markers, /tf (world -> robot_<i>/base_link, as the world node sends it) and its result
(/evolution/lifetime). Every topic is recorded with the QoS its graph publisher offers
(topics.offered_qos). Its seed is derived from (run seed, generation), so
`gacc replay --verify` can re-simulate it from the bag alone. Bag time is simulated time.
"""

from __future__ import annotations

import numpy as np

from gacc_ros import __version__
from gacc_ros.evaluation import BatchEvaluator
from gacc_ros.interface import messages, tf, topics, wire
from gacc_ros.interface.topics import CLOCK, LIFETIME, MARKERS, RUN, STATE, SUMMARY, TEAM
from gacc_ros.io.bag_writer import BagWriter
from gacc_ros.io.message_batch import MessageBatch
from gacc_ros.recording import batch_encode, heap
from gacc_ros.seeds import sub_seed

__all__ = ["CLOCK", "LIFETIME", "MARKERS", "RUN", "STATE", "SUMMARY", "TEAM", "EvolutionRecorder", "record_lifetime"]


SHOWCASE_STREAM = 0x5EED  # last word of a showcase lifetime's sub-seed


def showcase_seed(run_seed: int, generation: int) -> int:
    """The showcase lifetime's seed for generation `generation` (numbered from 1)."""
    return sub_seed(run_seed, generation - 1, SHOWCASE_STREAM)  # by index: the seeds bags always had


def showcase_params(params: dict, record_epochs: int) -> dict:
    return {**params, "epochs": min(int(record_epochs), params["epochs"])}


def add_lifetime_topics(bag: BagWriter, n: int) -> None:
    """The topics of a recorded lifetime of n robots (once per bag; later calls do nothing)."""
    for i in range(n):
        for topic, kind in ((topics.sensors_topic(i), topics.SENSORS_TYPE), (topics.command_topic(i), topics.COMMAND_TYPE)):
            bag.add_topic(topic, kind, topics.offered_qos(topic))
    for topic in (STATE, CLOCK, MARKERS, LIFETIME):
        bag.add_topic(topic, topics.TYPES[topic], topics.offered_qos(topic))
    bag.add_topic(tf.TF, tf.TYPE, topics.offered_qos(tf.TF))


def record_lifetime(bag: BagWriter, env: str, team: np.ndarray, seed: int, params: dict, generation: int,
                    t0: float, write_epoch=None) -> float:
    """Run `team` for one showcase lifetime and write it at full resolution from sim time t0.

    Returns the sim time after it. World: the batch world (the same as `verify` re-runs).
    Messages are encoded in batches (recording.batch_encode), byte for byte the builders'
    messages: tests/test_cdr.py hands in, as write_epoch, a writer of one built message a
    sample (`_write_epoch`'s arguments) to check that.
    """
    n = team.shape[0]
    heap.keep_freed_memory()  # the next lifetime reuses this one's buffers (recording/heap.py)
    add_lifetime_topics(bag, n)
    ev = BatchEvaluator(env, n, params)
    btype = ev.environment.block_types()
    dt, I = params["iteration_dt"], params["iterations"]
    clock = [t0]

    def on_epoch(e, start, rec):
        seconds = clock[0] + np.arange(I + 1) * dt
        (write_epoch or _write_epoch)(bag, rec, e, seconds, btype, ev.cfg, env, seed, dt, I, n)
        clock[0] += (I + 1) * dt

    result = ev.evaluate(team[None], np.array([seed]), on_epoch=on_epoch)
    bag.write(LIFETIME, messages.lifetime_result(env, seed, generation, result), int(round(clock[0] * 1e9)))
    return clock[0]


def _write_epoch(bag, rec, e, seconds, btype, cfg, env, seed, dt, I, n) -> None:
    """One recorded epoch, every topic encoded in batches, written in bag order:
    per step /clock, /world/state, /world/markers, /tf, then each robot's sensors and command."""
    ns = np.round(seconds * 1e9).astype(np.int64)
    # every header is stamped with the step's /clock and log time, as the world node stamps its
    # messages: one time base in the whole bag (docs/graph.md, "Time")
    steps = np.arange(I + 1)
    robots, robot_sizes = batch_encode.robot_steps(rec, 0, btype, seconds)
    payload, sizes = batch_encode.interleave([
        batch_encode.clock_groups(seconds),
        batch_encode.world_state_groups(rec, 0, btype, env, seed, e, dt, I, seconds),
        batch_encode.marker_groups(rec, 0, btype, cfg, seconds),
        [(steps, wire.RobotsTFWire(n).encode_batch(seconds, rec.pose[0]))],  # stamped as /clock, as the world node
        [(steps[:I], robots)]], I + 1)
    names = [CLOCK, STATE, MARKERS, tf.TF] + [name for i in range(n) for name in (topics.sensors_topic(i), topics.command_topic(i))]
    per_step = 4 + 2 * n  # messages of a step but the last (which has no sensors or commands)
    message_sizes = np.empty((I + 1, per_step), np.int64)
    message_sizes[:, :4] = sizes[:, :4]
    message_sizes[:, 4:] = robot_sizes
    full = np.arange((I + 1) * per_step) < I * per_step + 4
    bag.write_batch(MessageBatch(names, np.tile(np.arange(per_step), I + 1)[full], np.repeat(ns, per_step)[full],
                                 message_sizes.reshape(-1)[full], payload))


class Fanout:
    """The BagWriter calls a recorder makes, sent to several writers (a bag and the live view)."""

    def __init__(self, writers: list):
        self.writers = writers

    def add_topic(self, topic: str, type_name: str, qos=None) -> None:
        for w in self.writers:
            w.add_topic(topic, type_name, qos)

    def write(self, topic: str, msg, t_ns: int) -> None:
        for w in self.writers:
            w.write(topic, msg, t_ns)

    def write_batch(self, batch: MessageBatch) -> None:
        for w in self.writers:
            w.write_batch(batch)

    def flush(self) -> None:
        for w in self.writers:
            w.flush()

    def close(self) -> None:
        for w in self.writers:
            w.close()


class EvolutionRecorder:
    """`on_generation` hook for gacc_ros.evolution.start's start and resume.

    bag_dir None records no bag; `live` is another writer with BagWriter's methods (the live
    view's view.player.LiveFeed, which the cli hands in) that gets every message too."""

    def __init__(self, bag_dir, method: str, env: str, team_size: int, params: dict, seed: int,
                 record_every: int = 1, record_epochs: int = 1, live=None, last: int | None = None):
        # one chunk per generation, flushed whole: a kill keeps a generation or drops it (recording/bag_resume.py)
        writers = [] if bag_dir is None else [BagWriter(bag_dir, chunk_size=1 << 62, flush_interval_s=None)]
        writers += [] if live is None else [live]
        if not writers:
            raise ValueError("EvolutionRecorder: neither a bag nor a live view to record to")
        self.bag_dir = None if bag_dir is None else writers[0].dir
        self.bag = writers[0] if len(writers) == 1 else Fanout(writers)
        self.method, self.env, self.seed = method, str(env), int(seed)
        self.params = dict(params)
        self.record_every = max(0, int(record_every))
        self.last = last  # a generation showcased whatever record_every says (the run's last)
        self.lifetime_params = showcase_params(self.params, record_epochs)
        self.clock = 0.0
        self.best_so_far = -np.inf
        for topic in (RUN, SUMMARY, TEAM):
            self.bag.add_topic(topic, topics.TYPES[topic], topics.offered_qos(topic))
        info = {"method": method, "env": self.env, "team_size": int(team_size), "seed": self.seed,
                "params": self.params, "lifetime_params": self.lifetime_params, "world": "batch",
                "gacc_ros": __version__}
        self.bag.write(RUN, messages.json_string(info), 0)

    def showcased(self, generation: int) -> bool:
        """Whether generation `generation` (numbered from 1) gets a showcase lifetime: the first
        and every `record_every`-th after it, and `last`."""
        return (bool(self.record_every) and (generation - 1) % self.record_every == 0) or generation == self.last

    def on_generation(self, generation: int, summary: dict, best_team: np.ndarray, result) -> None:
        """Record generation `generation` (numbered from 1, as in generations.jsonl)."""
        self.best_so_far = max(self.best_so_far, float(summary["best"]))
        ns = int(round(self.clock * 1e9))
        for i, controller in enumerate(best_team):
            self.bag.write(TEAM, messages.weights(self.method, i, generation, controller), ns)
        if self.showcased(generation):
            self.clock = record_lifetime(self.bag, self.env, best_team, showcase_seed(self.seed, generation),
                                         self.lifetime_params, generation, self.clock)
        evaluations = int(len(result.fitness)) if result is not None else 0
        self.bag.write(SUMMARY, messages.generation_summary(self.method, self.env, summary, self.best_so_far,
                                                            evaluations, float(summary.get("seconds", 0.0))),
                       int(round(self.clock * 1e9)))
        self.clock += self.params["iteration_dt"]
        self.bag.flush()

    def close(self) -> None:
        self.bag.close()
