"""evolution_manager: runs an evolution (gacc_ros.evolution, ask/tell) and evaluates each
lifetime through the ROS graph or in-process.

    ros2 run gacc_ros evolution_manager --ros-args --params-file config/graph.yaml

evaluator 'graph': per lifetime it loads each robot's genotype into the controller nodes
(/robot_<i>/load_controller), then for each epoch resets the world (/world/reset_epoch: env,
seed, epoch) and waits for the world's final /world/state of that epoch, whose stats, behaviour
and switch counts make the lifetime's EvalResult exactly as gacc_ros.evaluation does.
evaluator 'embedded': the in-process pymunk evaluator (make_evaluator(..., kind='pymunk')).
Publishes /evolution/generation (GenerationSummary) and /evolution/lifetime (LifetimeResult);
with `bag` set it records those, the team weights of every lifetime (/evolution/team_weights)
and, with record_steps, every /world/state to an MCAP bag (gacc_ros.io.bag_writer).
Faults (steps a robot had no valid command) are logged and carried in LifetimeResult.faults.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
from rclpy.node import Node

from gacc_ros.errors import ConfigError, GaccError
from gacc_ros.evaluation import make_evaluator
from gacc_ros.evaluation.base import EvalResult
from gacc_ros.nodes import common as C
from gacc_ros.task import environments, fitness
from gacc_ros.world import layout as F


class TimeoutError_(GaccError):
    """Something the run waits for did not come in time."""


class EvolutionManager(Node):
    def __init__(self, name: str = "evolution_manager"):
        super().__init__(name)
        from gacc_msgs.msg import GenerationSummary, LifetimeResult, WorldState
        from gacc_msgs.srv import ResetEpoch

        self.v = C.declare(self, {**C.TABLE1, **C.SHARED, **C.MANAGER})
        self.params = C.table1(self.v)
        if self.v["evaluator"] not in ("graph", "embedded"):
            raise ConfigError(f"parameter 'evaluator' must be 'graph' or 'embedded', got {self.v['evaluator']!r}")
        from gacc_ros.evolution import registry

        self.spec = environments.get(self.v["env"])
        self.n = self.spec.robots or int(self.v["robots"])
        self.algo = registry.create(self.v["method"], self.n, self.params, int(self.v["run_seed"]))
        self.cfg = F.make_cfg(self.params)
        self.summary_pub = self.create_publisher(GenerationSummary, C.SUMMARY_TOPIC, C.latched_qos())
        self.lifetime_pub = self.create_publisher(LifetimeResult, C.LIFETIME_TOPIC, C.latched_qos())
        self._GenerationSummary, self._LifetimeResult = GenerationSummary, LifetimeResult
        self.bag = None
        if self.v["bag"]:
            from gacc_ros.io.bag_writer import BagWriter

            self.bag = BagWriter(self.v["bag"])
            self.bag.add_topic(C.SUMMARY_TOPIC, "gacc_msgs/msg/GenerationSummary", C.latched_qos())
            self.bag.add_topic(C.LIFETIME_TOPIC, "gacc_msgs/msg/LifetimeResult", C.latched_qos())
            self.bag.add_topic("/evolution/team_weights", "gacc_msgs/msg/ControllerWeights", C.latched_qos())
            if self.v["record_steps"] and self.v["evaluator"] == "graph":
                self.bag.add_topic(C.STATE_TOPIC, "gacc_msgs/msg/WorldState", C.state_qos())
        self.out = Path(self.v["out_dir"]) if self.v["out_dir"] else None
        if self.out:
            self.out.mkdir(parents=True, exist_ok=True)
            (self.out / "generations.jsonl").write_text("")
        self.final = None
        self.expect = None
        if self.v["evaluator"] == "graph":
            from gacc_msgs.srv import LoadController

            from rosgraph_msgs.msg import Clock

            self.create_subscription(WorldState, C.STATE_TOPIC, self._on_state, C.state_qos())
            self.create_subscription(Clock, "/clock", self._on_clock, C.clock_qos())
            self.world_seen = time.monotonic()
            self.reset_client = self.create_client(ResetEpoch, C.RESET_SERVICE)
            self.load_clients = [self.create_client(LoadController, C.load_service(i)) for i in range(self.n)]
        else:
            self.evaluator = make_evaluator(self.v["env"], self.n, self.params, kind="pymunk")
        self.finished = False
        self.exit_code = 0
        self.lifetimes = 0
        self.faults_total = 0
        self.loaded_once: set[int] = set()

    # -- spinning from inside the run -----------------------------------------------------------
    def spin_until(self, done, timeout: float, what: str):
        deadline = time.monotonic() + timeout
        while not done():
            if time.monotonic() > deadline:
                raise TimeoutError_(f"timed out after {timeout:.0f} s waiting for {what}")
            self._ex.spin_once(timeout_sec=0.05)
            if self.stop_flag():
                raise KeyboardInterrupt

    def call(self, client, request, what: str, timeout: float | None = None, answer_timeout: float | None = None):
        timeout = timeout or self.v["connect_timeout"]
        self.spin_until(client.service_is_ready, timeout, f"service {client.srv_name}")
        future = client.call_async(request)
        self.spin_until(future.done, answer_timeout or timeout, what)
        return future.result()

    def _on_clock(self, msg) -> None:
        self.world_seen = time.monotonic()

    def _epoch_over(self) -> bool:
        """The epoch's final state came; a world gone silent (killed, say) fails the run at once."""
        if self.final is not None:
            return True
        silent = time.monotonic() - self.world_seen
        if silent > self.v["world_timeout"]:
            raise TimeoutError_(f"the world went silent: no /clock tick for {silent:.1f} s during an epoch "
                                "(is world_node still running?)")
        return False

    def _on_state(self, msg) -> None:
        self.world_seen = time.monotonic()
        if self.bag is not None and self.v["record_steps"]:
            self.bag.write(C.STATE_TOPIC, msg, time.time_ns())  # log time = receipt, as rosbag2
        if self.expect is not None and msg.done and (msg.seed, msg.epoch) == self.expect and msg.step == msg.iterations:
            self.final = msg

    # -- evaluation -------------------------------------------------------------------------------
    def evaluate_graph(self, teams: np.ndarray, seeds: np.ndarray, generation: int) -> EvalResult:
        from gacc_msgs.msg import ControllerWeights
        from gacc_msgs.srv import LoadController, ResetEpoch

        T, n = teams.shape[:2]
        E, I = int(self.params["epochs"]), int(self.params["iterations"])
        stats = np.zeros((T, E, F.NSTAT))
        behaviour = np.zeros((T, n, 8), dtype=np.int64)
        switches = np.zeros((T, n), dtype=np.int64)
        robot_placed = np.zeros((T, n))
        self.faults = np.zeros((T, n), dtype=np.int64)
        for k in range(T):
            for i in range(n):
                w = ControllerWeights(method=self.v["method"], robot_id=i, generation=generation, shape=[4, 24],
                                      data=teams[k, i].reshape(-1).tolist())
                try:  # a controller that was there and went away: its robot's steps become faults
                    res = self.call(self.load_clients[i], LoadController.Request(weights=w), f"robot {i}'s controller",
                                    timeout=1.0 if i in self.loaded_once else None)
                except TimeoutError_ as exc:
                    self.get_logger().error(f"robot {i}: controller unreachable ({exc}); its steps count as faults")
                    res = None
                if res is not None and not res.success:
                    raise GaccError(f"robot {i}'s controller refused the weights: {res.message}")
                if res is not None:
                    self.loaded_once.add(i)
                if self.bag is not None:
                    self.bag.write("/evolution/team_weights", w, time.time_ns())
            for e in range(E):
                self.final, self.expect = None, (int(seeds[k]), e)
                res = self.call(self.reset_client, ResetEpoch.Request(env=self.v["env"], seed=int(seeds[k]), epoch=e),
                                "the world's reset (is world_node still running?)", answer_timeout=self.v["world_timeout"])
                if not res.success:
                    raise GaccError(f"the world refused the reset: {res.message}")
                self.world_seen = time.monotonic()
                self.spin_until(self._epoch_over, self.v["lifetime_timeout"],
                                f"epoch {e} of seed {int(seeds[k])}")
                m, self.expect = self.final, None
                stats[k, e] = np.asarray(m.stats, dtype=np.float64)
                behaviour[k] += np.asarray(m.behaviour, dtype=np.int64).reshape(n, 8)
                switches[k] += np.asarray(m.switches, dtype=np.int64)
                robot_placed[k] += np.asarray(m.robot_placed, dtype=np.float64)
                self.faults[k] += np.asarray(m.faults, dtype=np.int64)
            if self.faults[k].any():
                self.get_logger().warning(f"lifetime {k} (seed {int(seeds[k])}): faults per robot {self.faults[k].tolist()}")
        fit = fitness.lifetime_fitness(self.spec.fitness, stats, n, I, self.cfg)
        return EvalResult(fitness=fit, placed=stats[:, :, F.ST_PLACED].astype(np.int64), behaviour=behaviour,
                          switches=switches, possible_switches=E * (I - 1),
                          stats={name: stats[:, :, j] for j, name in enumerate(F.STAT_NAMES)},
                          robot_fitness=fitness.robot_fitness(self.spec.fitness, robot_placed, fit, E))

    def evaluate(self, teams, seeds, generation):
        if self.v["evaluator"] == "graph":
            return self.evaluate_graph(teams, seeds, generation)
        self.faults = np.zeros(teams.shape[:2], dtype=np.int64)
        return self.evaluator.evaluate(teams, seeds)

    def publish_lifetimes(self, result: EvalResult, seeds, generation: int) -> None:
        spec = result.specialization()
        for k in range(len(result.fitness)):
            m = self._LifetimeResult(env=str(self.v["env"]), seed=int(seeds[k]), generation=generation, team_index=k,
                                     robots=self.n, fitness=float(result.fitness[k]),
                                     placed=result.placed[k].tolist(), behaviour=result.behaviour[k].reshape(-1).tolist(),
                                     switches=result.switches[k].tolist(),
                                     possible_switches=[int(result.possible_switches)] * self.n,
                                     specialization=spec[k].tolist(), faults=self.faults[k].tolist())
            self.lifetime_pub.publish(m)
            self.faults_total += int(self.faults[k].sum())
            if self.bag is not None:
                self.bag.write(C.LIFETIME_TOPIC, m, time.time_ns())

    def run(self) -> None:
        G = int(self.v["generations"])
        while self.algo.generation < G:
            t0 = time.monotonic()
            evaluations = 0
            while True:
                teams, seeds = self.algo.ask()
                result = self.evaluate(teams, seeds, self.algo.generation)
                self.publish_lifetimes(result, seeds, self.algo.generation)
                evaluations += len(seeds)
                self.algo.tell(result)
                if self.algo.done_generation:
                    break
            s = dict(self.algo.summary)
            msg = self._GenerationSummary(method=self.v["method"], env=str(self.v["env"]), generation=int(s["generation"]),
                                          best_fitness=float(s["best"]), mean_fitness=float(s["mean"]),
                                          best_fitness_so_far=float(self.algo.best_fitness),
                                          gst=float(s.get("gst") or 0.0), sst=float(s.get("sst") or 0.0),
                                          recombinations_between=int(s.get("inter") or 0),
                                          recombinations_within=int(s.get("intra") or 0),
                                          evaluations=evaluations, elapsed=time.monotonic() - t0)
            self.summary_pub.publish(msg)
            if self.bag is not None:
                self.bag.write(C.SUMMARY_TOPIC, msg, time.time_ns())
            if self.out:
                with open(self.out / "generations.jsonl", "a") as fh:
                    fh.write(json.dumps({**s, "seconds": round(msg.elapsed, 3), "faults": self.faults_total}) + "\n")
            self.get_logger().info(f"generation {msg.generation}: best {msg.best_fitness:.3f} mean {msg.mean_fitness:.3f} "
                                   f"({evaluations} lifetimes, {msg.elapsed:.2f} s, faults so far {self.faults_total})")
        if self.out:
            from gacc_ros.io import weights as wio

            wio.save_team(self.out / wio.BEST_TEAM_FILENAME, self.algo.best_team,
                          {"method": self.v["method"], "env": str(self.v["env"]), "generation": self.algo.generation,
                           "seed": int(self.v["run_seed"]), "fitness": float(self.algo.best_fitness)})

    def close(self) -> None:
        if self.bag is not None:
            self.bag.close()
            self.bag = None


def main(argv: list[str] | None = None) -> int:
    import signal

    import rclpy
    import rclpy.exceptions
    from rclpy.executors import SingleThreadedExecutor

    argv = list(sys.argv if argv is None else argv)
    try:
        for path in C.params_file_from_argv(argv):
            C.check_params_file(path)
    except GaccError as exc:
        print(f"evolution_manager: error: {exc}", file=sys.stderr)
        return 2
    rclpy.init(args=argv, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    stop = {"flag": False}
    signal.signal(signal.SIGINT, lambda *a: stop.__setitem__("flag", True))
    signal.signal(signal.SIGTERM, lambda *a: stop.__setitem__("flag", True))
    node, code = None, 0
    try:
        node = EvolutionManager()
        node._ex = SingleThreadedExecutor()
        node._ex.add_node(node)
        node.stop_flag = lambda: stop["flag"]
        node.run()
        node.get_logger().info(f"done: best fitness {float(node.algo.best_fitness):.3f}, {node.faults_total} faults")
    except (GaccError, rclpy.exceptions.ParameterException) as exc:
        print(f"evolution_manager: error: {exc}", file=sys.stderr)
        code = 2
    except KeyboardInterrupt:
        code = 130
    finally:
        if node is not None:
            node.close()
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return code


if __name__ == "__main__":
    sys.exit(main())
