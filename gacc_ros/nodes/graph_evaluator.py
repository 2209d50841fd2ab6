"""GraphEvaluator: the Evaluator protocol over the ROS graph (world_node + controller_node(s)).

Per lifetime it loads each robot's genotype into the controller nodes
(/robot_<i>/load_controller), then for each epoch resets the world (/world/reset_epoch: env,
seed, epoch) and waits for the world's final /world/state of that epoch, whose stats,
behaviour and switch counts make the lifetime's EvalResult exactly as the embedded
evaluators' run_lifetimes does. Faults (steps a robot had no valid command) are kept per
lifetime in `faults` (T, n) of the last call. A world that sends no /clock tick for
world_timeout seconds during an epoch (killed, say) fails the run at once.
"""

from __future__ import annotations

import time
from typing import Callable

import numpy as np

from gacc_ros.errors import GaccError
from gacc_ros.evaluation.base import Closing, EvalResult
from gacc_ros.evaluation.lifetime import collect
from gacc_ros.interface import messages, topics, wire
from gacc_ros.task import environments
from gacc_ros.core import layout


class GraphTimeout(GaccError):
    """Something the run waits for did not come in time."""


class GraphEvaluator(Closing):
    """Lifetimes through the graph, driven from `node` (spun by `spin_once`).

    on_state(data), when set, sees every /world/state as its CDR bytes (for a bag).

    generation() names the generation the weights messages carry; on_weights(msg) sees each
    ControllerWeights sent (for a bag); stopped() True makes a wait raise KeyboardInterrupt.
    """

    def __init__(self, node, env: str, team_size: int, params: dict, method: str, spin_once: Callable,
                 stopped: Callable[[], bool], generation: Callable[[], int], connect_timeout: float,
                 lifetime_timeout: float, world_timeout: float, on_weights: Callable | None = None):
        from gacc_msgs.msg import WorldState
        from gacc_msgs.srv import LoadController, ResetEpoch
        from rosgraph_msgs.msg import Clock

        self.node, self.env, self.params, self.method = node, str(env), dict(params), str(method)
        self.spec = environments.get(env)
        self.n = environments.team_size(env, team_size, "graph evaluator")
        self.cfg = layout.make_cfg(self.params)
        self.spin_once, self.stopped, self.generation = spin_once, stopped, generation
        self.connect_timeout, self.lifetime_timeout = float(connect_timeout), float(lifetime_timeout)
        self.world_timeout = float(world_timeout)
        self.world_seen = time.monotonic()
        self.on_weights = on_weights
        self.on_state: Callable | None = None
        self.final, self.expect = None, None
        self.faults = np.zeros((0, self.n), dtype=np.int64)
        self.loaded_once: set[int] = set()
        self._WorldState = WorldState
        # raw: a state of every step (state_every 1) is read only as far as its step and epoch
        self._sub = node.create_subscription(WorldState, topics.node_relative(topics.STATE), self._on_state,
                                             topics.state_qos(), raw=True)
        self._clock = node.create_subscription(Clock, topics.node_relative(topics.CLOCK), self._on_clock, topics.clock_qos(),
                                               raw=True)  # only its arrival counts
        self._reset = node.create_client(ResetEpoch, topics.node_relative(topics.RESET_SERVICE))
        self._load = [node.create_client(LoadController, topics.node_relative(topics.load_service(i))) for i in range(self.n)]

    # -- waiting, spinning the node ------------------------------------------------------------
    def spin_until(self, done, timeout: float, what: str) -> None:
        deadline = time.monotonic() + timeout
        while not done():
            if time.monotonic() > deadline:
                raise GraphTimeout(f"timed out after {timeout:.0f} s waiting for {what}")
            self.spin_once(0.05)
            if self.stopped():
                raise KeyboardInterrupt

    def call(self, client, request, what: str, timeout: float | None = None, answer_timeout: float | None = None):
        timeout = timeout or self.connect_timeout
        self.spin_until(client.service_is_ready, timeout, f"service {client.srv_name}")
        future = client.call_async(request)
        self.spin_until(future.done, answer_timeout or timeout, what)
        return future.result()

    def _on_clock(self, data: bytes) -> None:
        self.world_seen = time.monotonic()

    def _epoch_over(self) -> bool:
        """The epoch's final state came; a world gone silent fails the run at once."""
        if self.final is not None:
            return True
        silent = time.monotonic() - self.world_seen
        if silent > self.world_timeout:
            raise GraphTimeout(f"the world went silent: no /clock tick for {silent:.1f} s during an epoch "
                               "(is world_node still running?)")
        return False

    def _on_state(self, data: bytes) -> None:
        """A /world/state as CDR bytes; the expected epoch's final one is decoded."""
        from rclpy.serialization import deserialize_message

        self.world_seen = time.monotonic()
        if self.on_state is not None:
            self.on_state(data)
        if self.expect is None:
            return
        try:
            step, _, seed, epoch = wire.world_state_head(data)
        except ValueError as exc:
            self.node.get_logger().error(f"ignored a /world/state: {exc}", throttle_duration_sec=5.0)
            return
        if (seed, epoch) == self.expect and step == self.params["iterations"]:
            msg = deserialize_message(data, self._WorldState)
            if msg.done and msg.step == msg.iterations:
                self.final = msg

    # -- the protocol --------------------------------------------------------------------------
    def _load_team(self, team: np.ndarray) -> None:
        from gacc_msgs.srv import LoadController

        log = self.node.get_logger()
        for i in range(self.n):
            w = messages.weights(self.method, i, self.generation(), team[i])
            try:  # a controller that was there and went away: its robot's steps become faults
                res = self.call(self._load[i], LoadController.Request(weights=w), f"robot {i}'s controller",
                                timeout=1.0 if i in self.loaded_once else None)
            except GraphTimeout as exc:
                log.error(f"robot {i}: controller unreachable ({exc}); its steps count as faults")
                res = None
            if res is not None and not res.success:
                raise GaccError(f"robot {i}'s controller refused the weights: {res.message}")
            if res is not None:
                self.loaded_once.add(i)
            if self.on_weights is not None:
                self.on_weights(w)

    def _epoch(self, seed: int, e: int):
        from gacc_msgs.srv import ResetEpoch

        self.final, self.expect = None, (seed, e)
        res = self.call(self._reset, ResetEpoch.Request(env=self.env, seed=seed, epoch=e),
                        "the world's reset (is world_node still running?)", answer_timeout=self.world_timeout)
        if not res.success:
            raise GaccError(f"the world refused the reset: {res.message}")
        self.world_seen = time.monotonic()
        self.spin_until(self._epoch_over, self.lifetime_timeout, f"epoch {e} of seed {seed}")
        m, self.expect = self.final, None
        return m

    def evaluate(self, teams: np.ndarray, seeds: np.ndarray) -> EvalResult:
        """teams (T, n, 4, 24), seeds (T,) -> EvalResult (as gacc_ros.evaluation.lifetime)."""
        T, n = teams.shape[:2]
        E, I = self.params["epochs"], self.params["iterations"]
        stats = np.zeros((T, E, layout.NSTAT))
        behaviour = np.zeros((T, n, 8), dtype=np.int64)
        switches = np.zeros((T, n), dtype=np.int64)
        robot_placed = np.zeros((T, n))
        counts = {name: np.zeros((T, n), dtype=np.int64) for name in layout.ROBOT_COUNTS}
        self.faults = np.zeros((T, n), dtype=np.int64)
        for k in range(T):
            self._load_team(teams[k])
            for e in range(E):
                m = self._epoch(int(seeds[k]), e)
                stats[k, e] = np.asarray(m.stats, dtype=np.float64)
                behaviour[k] += np.asarray(m.behaviour, dtype=np.int64).reshape(n, 8)
                switches[k] += np.asarray(m.switches, dtype=np.int64)
                robot_placed[k] += np.asarray(m.robot_placed, dtype=np.float64)
                per_robot = np.asarray(m.robot_counts, dtype=np.int64).reshape(n, len(layout.ROBOT_COUNTS))
                for j, name in enumerate(layout.ROBOT_COUNTS):
                    counts[name][k] += per_robot[:, j]
                self.faults[k] += np.asarray(m.faults, dtype=np.int64)
            if self.faults[k].any():
                self.node.get_logger().warning(f"lifetime {k} (seed {int(seeds[k])}): faults per robot "
                                               f"{self.faults[k].tolist()}")
        return collect(self.spec, self.cfg, stats, behaviour, switches, robot_placed, I, counts)

    def close(self) -> None:
        for client in [self._reset, *self._load]:
            self.node.destroy_client(client)
        self.node.destroy_subscription(self._sub)
        self.node.destroy_subscription(self._clock)
