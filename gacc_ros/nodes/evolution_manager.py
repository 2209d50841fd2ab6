"""evolution_manager: runs an evolution (gacc_ros.evolution.start, the one run loop) and
evaluates each lifetime through the ROS graph or in-process.

    ros2 run gacc_ros evolution_manager --ros-args --params-file config/graph.yaml

evaluator 'graph': gacc_ros.nodes.graph_evaluator.GraphEvaluator (world_node and
controller_node(s) run each lifetime); 'embedded': the in-process pymunk evaluator
(gacc_ros.evaluation REGISTRY 'pymunk'). Publishes /evolution/generation_summary
(GenerationSummary), /evolution/lifetime (LifetimeResult) and the team of every lifetime
(/evolution/team, ControllerWeights per robot); with `bag` set it records those, the run's
settings (/gacc/run) and, with record_steps, every /world/state to an MCAP bag
(gacc_ros.io.bag_writer): the topics and types of a `gacc evolve` bag, so `gacc replay
--verify` re-simulates it (in the pymunk world, the graph's). With out_dir set the run directory is
that of `gacc evolve` (generations.jsonl, with the faults so far on each line, best_team.json,
checkpoint.npz). Faults (steps a robot had no valid command) are logged and carried in
LifetimeResult.faults.
"""

from __future__ import annotations

import sys
import threading
import time

import numpy as np
from rclpy.node import Node

from gacc_ros.evaluation import make_evaluator
from gacc_ros.evaluation.base import Closing, EvalResult
from gacc_ros.interface import messages, parameters, tf, topics
from gacc_ros.nodes.entry import run_node
from gacc_ros.task import environments


class EvolutionManager(Node):
    # logged at start with the file section or -p each value came from
    KEY_PARAMETERS = ("method", "generations", "evaluator", "out_dir", "bag", "env", "robots", "use_sim_time")

    def __init__(self, name: str = "evolution_manager"):
        super().__init__(name, automatically_declare_parameters_from_overrides=True)  # parameters.given
        from gacc_msgs.msg import GenerationSummary, LifetimeResult

        from gacc_ros.evolution import registry

        self.v, self.params = parameters.declare_graph(self, parameters.MANAGER, {"evaluator": ("graph", "embedded"),
                                                                                   "method": tuple(registry.names()),
                                                                                   "tf_convention": tf.CONVENTIONS})
        self.env, self.method = str(self.v["env"]), str(self.v["method"])
        self.n = environments.team_size(self.env, int(self.v["robots"]), "parameter 'robots'")
        self.summary_pub = self.create_publisher(GenerationSummary, topics.node_relative(topics.SUMMARY), topics.latched_qos())
        self.lifetime_pub = self.create_publisher(LifetimeResult, topics.node_relative(topics.LIFETIME), topics.latched_qos())
        from gacc_msgs.msg import ControllerWeights

        self.team_pub = self.create_publisher(ControllerWeights, topics.node_relative(topics.TEAM), topics.latched_qos())
        self.bag = None
        if self.v["bag"]:
            from gacc_ros.io.bag_writer import BagWriter

            self.bag = BagWriter(self.v["bag"])
            for topic in (topics.RUN, topics.SUMMARY, topics.TEAM, topics.LIFETIME):
                self.bag.add_topic(topic, topics.TYPES[topic], topics.offered_qos(topic))
            if self.v["record_steps"] and self.v["evaluator"] == "graph":
                self.bag.add_topic(topics.STATE, topics.TYPES[topics.STATE], topics.offered_qos(topics.STATE))
                self.bag.add_topic(tf.TF, tf.TYPE, topics.offered_qos(tf.TF))
            self._record(topics.RUN, self._run_settings())
        self.evaluator = None
        self.generation = 1  # the number of the generation being evaluated, from 1
        self.evaluations = 0
        self.faults_total = 0
        self.finished = False
        self.exit_code = 0

    def _run_settings(self):
        """/gacc/run as `gacc evolve` writes it; both evaluators run the pymunk world."""
        from gacc_ros import __version__

        return messages.json_string({"method": self.method, "env": self.env, "team_size": self.n,
                                     "seed": int(self.v["run_seed"]), "params": self.params,
                                     "lifetime_params": self.params, "world": "pymunk",
                                     "evaluator": str(self.v["evaluator"]), "gacc_ros": __version__})

    def _team(self, w) -> None:
        self.team_pub.publish(w)
        self._record(topics.TEAM, w)

    def _record(self, topic: str, msg) -> None:
        if self.bag is not None:
            # log time = receipt on the node's clock, as rosbag2: wall time, or with
            # use_sim_time the world's /clock, the time base of the stamps (docs/graph.md, "Time")
            self.bag.write(topic, msg, self.get_clock().now().nanoseconds)

    def _make_evaluator(self, executor, stopped):
        if self.v["evaluator"] == "embedded":
            return make_evaluator(self.env, self.n, self.params, kind="pymunk")
        from gacc_ros.nodes.graph_evaluator import GraphEvaluator

        ev = GraphEvaluator(self, self.env, self.n, self.params, self.method,
                            lambda timeout: executor.spin_once(timeout_sec=timeout), stopped, lambda: self.generation,
                            self.v["connect_timeout"], self.v["lifetime_timeout"], self.v["world_timeout"],
                            on_weights=self._team)
        if self.v["record_steps"]:
            ev.on_state = lambda m: self._record(topics.STATE, m)
            if self.bag is not None:  # the world's frames of every step, so the bag draws in 3D by frame
                from tf2_msgs.msg import TFMessage

                convention = self.v["tf_convention"]
                # the global /tf carries every team of the domain: this world's messages name its root
                ours = (tf.default_prefix(convention, self.get_namespace()) + tf.WORLD).encode()
                self.create_subscription(TFMessage, tf.topic(convention),
                                         lambda m: self._record(tf.TF, m) if ours in m else None, tf.qos(), raw=True)
        return ev

    def evaluate(self, teams: np.ndarray, seeds: np.ndarray) -> EvalResult:
        """The evaluator's result, each lifetime published (and recorded) as it comes.
        team_index counts the generation's lifetimes (a generation may have several rounds)."""
        if self.v["evaluator"] == "embedded":  # the graph evaluator announces each team as it loads it
            for team in teams:
                for i, controller in enumerate(team):
                    self._team(messages.weights(self.method, i, self.generation, controller))
        if self.v["evaluator"] == "embedded":  # a lifetime never returns to a loop: a signal ends it there
            with self.stopped.interruptible():
                result = self.evaluator.evaluate(teams, seeds)
        else:
            result = self.evaluator.evaluate(teams, seeds)
        faults = self.evaluator.faults if self.v["evaluator"] == "graph" else None  # only there can robots fail
        for k in range(len(result.fitness)):
            f = np.zeros(self.n, dtype=np.int64) if faults is None else faults[k]
            m = messages.lifetime_result(self.env, int(seeds[k]), self.generation, result, k, faults=f,
                                         team_index=self.evaluations + k)
            self.lifetime_pub.publish(m)
            self.faults_total += int(f.sum())
            self._record(topics.LIFETIME, m)
        self.evaluations += len(seeds)
        return result

    def on_generation(self, generation: int, summary: dict, best_team, result) -> None:
        elapsed = time.monotonic() - self.t_generation
        msg = messages.generation_summary(self.method, self.env, summary, summary["best_ever"], self.evaluations, elapsed)
        self.summary_pub.publish(msg)
        self._record(topics.SUMMARY, msg)
        self.get_logger().info(f"generation {msg.generation}: best {msg.best_fitness:.3f} mean {msg.mean_fitness:.3f} "
                               f"({self.evaluations} lifetimes, {elapsed:.2f} s, faults so far {self.faults_total})")
        self.generation, self.evaluations, self.t_generation = generation + 1, 0, time.monotonic()

    def run(self, executor, stopped) -> None:
        """The evolution, through evolution.start. The graph evaluator spins this node while it
        waits; beside the embedded one a thread spins it (parameter services, late subscribers)."""
        self.stopped = stopped
        if self.v["evaluator"] == "graph":
            self._run(executor, stopped)
            return
        done = threading.Event()
        spinner = threading.Thread(target=_spin_until, args=(executor, done), name="spin", daemon=True)
        spinner.start()
        try:
            self._run(executor, stopped)
        finally:
            done.set()
            spinner.join()

    def _run(self, executor, stopped) -> None:
        from gacc_ros.evolution.start import RunSpec, start

        self.evaluator = self._make_evaluator(executor, stopped)
        self.t_generation = time.monotonic()
        with self.evaluator:
            spec = RunSpec(self.method, self.env, self.n, self.params, int(self.v["run_seed"]),
                           int(self.v["generations"]), source="evolution_manager")
            res = start(spec, self.v["out_dir"] or None, progress=False, on_generation=self.on_generation,
                                 evaluator=_Published(self), log_extra=lambda: {"faults": self.faults_total})
        self.get_logger().info(f"done: best fitness {res['best_fitness']:.3f}, {self.faults_total} faults")

    def close(self) -> None:
        if self.bag is not None:
            self.bag.close()
            self.bag = None


def _spin_until(executor, done: threading.Event) -> None:
    while not done.is_set():
        executor.spin_once(timeout_sec=0.1)


class _Published(Closing):
    """The manager's evaluator as the run loop sees it: every lifetime published."""

    def __init__(self, manager: EvolutionManager):
        self.manager, self.env, self.params = manager, manager.env, manager.params

    def evaluate(self, teams: np.ndarray, seeds: np.ndarray) -> EvalResult:
        return self.manager.evaluate(teams, seeds)


def main(argv: list[str] | None = None) -> int:
    return run_node("evolution_manager", EvolutionManager, argv, work=lambda node, executor, stopped: node.run(executor, stopped))


if __name__ == "__main__":
    sys.exit(main())
