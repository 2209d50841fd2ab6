"""world_node: the pymunk world (gacc_ros.world.pymunk_world) as a ROS 2 node.

    ros2 run gacc_ros world_node --ros-args --params-file config/graph.yaml

Per robot i it publishes /robot_<i>/sensors (gacc_msgs/RobotSensors: the 16 inputs the core's
sense step computes, 8 IR then 8 light) and takes /robot_<i>/motor_cmd (gacc_msgs/MotorCommand,
outputs MO-0..3 and the action) for the same step. It runs exactly the core's iteration, split
in two: PymunkWorld.sense(t), then PymunkWorld.apply(t, outputs, actions) with the commands, so
a lifetime through the graph equals the embedded evaluator's step for step.

Lockstep mode: step t is applied when every robot's command for t arrived, or command_timeout
passed; a robot without a valid command does nothing that step and counts as a fault.
Free mode: a step every 1/rate_hz s with the commands that arrived.
Also: /clock (sim time, iteration_dt per step), /world/state (gacc_msgs/WorldState), /world/markers
(visualization_msgs/MarkerArray), /tf (world -> robot_<i>/base_link at every step,
gacc_ros.interface.tf; every frame after frame_prefix, by default the namespace's), services
/world/reset_epoch (ResetEpoch) and /world/get_state.
These are the names in the default namespace: the node creates them relative, so `__ns` moves them.
"""

from __future__ import annotations

import dataclasses
import math
import os
import sys
import time

import numpy as np
from rclpy.clock import Clock as RosClock
from rclpy.clock import ClockType
from rclpy.node import Node

from gacc_ros.interface import messages, parameters, tf, topics, wire
from gacc_ros.io import markers
from gacc_ros.nodes.entry import run_node
from gacc_ros.task import environments
from gacc_ros.core import layout
from gacc_ros.world.pymunk_world import PymunkWorld
from gacc_ros.world.state import new_epoch

# read at each step or epoch, so they may change while the world runs; the rest is read-only
WORLD_LIVE = ("command_timeout", "start_timeout", "state_every", "markers_every", "loop", "exit_when_done")


class WorldNode(Node):
    # logged at start with the file section or -p each value came from
    KEY_PARAMETERS = ("mode", "env", "robots", "seed", "iterations", "tf_convention", "frame_prefix", "use_sim_time")

    def __init__(self, name: str = "world_node"):
        super().__init__(name, automatically_declare_parameters_from_overrides=True)  # parameters.given
        from gacc_msgs.msg import MotorCommand, RobotSensors, WorldState
        from gacc_msgs.srv import GetWorldState, ResetEpoch
        from rosgraph_msgs.msg import Clock
        from tf2_msgs.msg import TFMessage
        from visualization_msgs.msg import MarkerArray

        # on the global /tf, frames default to the namespace's prefix, so that two namespaced
        # worlds do not collide; the convention decides the prefix's default, so it comes first
        given = parameters.given(self)
        convention = parameters.declare(self, {"tf_convention": parameters.TF_CONVENTION}, known=parameters.GRAPH,
                                        choices={"tf_convention": tf.CONVENTIONS}, overrides=given)["tf_convention"]
        prefix = dataclasses.replace(parameters.WORLD["frame_prefix"],
                                     default=tf.default_prefix(convention, self.get_namespace()))
        section = {**{k: s for k, s in parameters.WORLD.items() if k != "tf_convention"}, "frame_prefix": prefix}
        self.v, self.params = parameters.declare_graph(self, section, {"mode": ("lockstep", "free")}, live=WORLD_LIVE,
                                                       table=parameters.TABLE1_WORLD, overrides=given)
        self.tf_convention = convention
        self.frame_prefix = str(self.v["frame_prefix"])
        parameters.check_frame_prefix(self.frame_prefix)  # a -p value, as a params file's is checked
        self.world_frame = self.frame_prefix + tf.WORLD
        self.lockstep = self.v["mode"] == "lockstep"
        self.spec = environments.get(self.v["env"])
        self.n = environments.team_size(self.v["env"], int(self.v["robots"]), "parameter 'robots'")
        self.cfg = layout.make_cfg(self.params)
        self.dt = self.params["iteration_dt"]
        self.iterations = self.params["iterations"]
        self._WorldState, self._Clock = WorldState, Clock
        # the per-step topics go as CDR bytes (interface/wire.py): no Python message per robot and step
        self.sensors_wire, self.command_wire = wire.SensorsWire(self.frame_prefix), wire.CommandWire()
        self.clock_wire, self.tf_wire = wire.ClockWire(), wire.RobotsTFWire(self.n, self.frame_prefix, root=convention == "global")
        self._warm_up()  # before any topic or service shows: a client that sees them finds the node ready

        self.sensor_pubs = [self.create_publisher(RobotSensors, topics.node_relative(topics.sensors_topic(i)), topics.sensors_qos())
                            for i in range(self.n)]
        self.cmd_subs = [self.create_subscription(MotorCommand, topics.node_relative(topics.command_topic(i)),
                                                  lambda data, i=i: self._on_command_bytes(i, data),
                                                  topics.commands_qos(), raw=True)
                         for i in range(self.n)]
        self.state_pub = self.create_publisher(WorldState, topics.node_relative(topics.STATE), topics.state_qos())
        self.marker_pub = self.create_publisher(MarkerArray, topics.node_relative(topics.MARKERS), topics.markers_qos())
        self.clock_pub = self.create_publisher(Clock, topics.node_relative(topics.CLOCK), topics.clock_qos())
        self.tf_pub = self.create_publisher(TFMessage, tf.topic(convention), tf.qos())
        self.create_service(ResetEpoch, topics.node_relative(topics.RESET_SERVICE), self._on_reset)
        self.create_service(GetWorldState, topics.node_relative(topics.GET_STATE_SERVICE), self._on_get_state)

        self.phase = "idle"  # idle -> connecting -> waiting (for step t's commands) -> ... -> done
        self.t = 0
        self.total_steps = 0  # over all epochs: /clock never goes back
        self.tf_sent_at = -1  # the total_steps of the last /tf sent
        self.outputs = np.zeros((self.n, 4))
        self.actions = np.zeros(self.n, dtype=np.int64)
        self.received = np.zeros(self.n, dtype=bool)
        # this step's commands as they arrive, robot -> (outputs, action): plain Python per
        # command, the arrays are filled once per step (_advance)
        self.commands: dict[int, tuple] = {}
        self.fault_now = np.zeros(self.n, dtype=bool)
        self.refused = 0
        self._named: set[tuple[int, str]] = set()  # (robot, fault) already logged
        self.finished = False
        self.exit_code = 0
        self.seed, self.epoch, self.env_name = int(self.v["seed"]), int(self.v["epoch"]), str(self.v["env"])
        self.state = None
        period = 1.0 / self.v["rate_hz"] if not self.lockstep else min(max(self.v["command_timeout"] / 5, 0.001), 0.02)
        # on the steady clock: with use_sim_time the node's clock is the /clock it publishes itself
        self.create_timer(period, self._tick, clock=RosClock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"world: env {self.env_name}, {self.n} robots, {self.iterations} iterations, "
                               f"{self.v['mode']} mode")
        if self.v["autostart"]:
            self.reset(self.env_name, self.seed, self.epoch)

    def _warm_up(self) -> None:
        """Load the compiled kernels and build the encoders now, on a throwaway world: on a cold
        cache that takes seconds, which must not fall into the first epoch's steps."""
        zeros = np.zeros(self.n, dtype=np.int64)
        state = new_epoch(self.spec, self.n, self.cfg, np.array([int(self.v["seed"])]), int(self.v["epoch"]), zeros[None])
        world = PymunkWorld(state, 0, self.cfg, self.spec.rule, self.params, np.zeros((self.n, 4, 24)))
        inputs = world.sense(0)
        self.sensors_wire.encode(0, inputs, zeros, zeros, zeros - 1, state.btype, 0.0)
        world.apply(0, np.full((self.n, 4), 0.5), zeros, np.zeros((self.n, 8), dtype=np.int64), zeros.copy(),
                    np.zeros(layout.NSTAT))

    # -- epochs ------------------------------------------------------------------------------
    def reset(self, env: str, seed: int, epoch: int) -> None:
        spec = environments.get(env)
        environments.team_size(env, self.n, f"this world of {self.n} robots")
        self.spec, self.env_name, self.seed, self.epoch = spec, str(env), int(seed), int(epoch)
        kinds = np.zeros((1, self.n), dtype=np.int64)
        self.state = new_epoch(spec, self.n, self.cfg, np.array([self.seed]), self.epoch, kinds)
        self.world = PymunkWorld(self.state, 0, self.cfg, spec.rule, self.params, np.zeros((self.n, 4, 24)))
        self.stats = layout.empty_stats()
        self.behaviour = np.zeros((self.n, 8), dtype=np.int64)
        self.switches = np.zeros(self.n, dtype=np.int64)
        self.faults = np.zeros(self.n, dtype=np.int64)
        self.fault_now[:] = False
        self.outputs[:] = 0.0
        self.actions[:] = 0
        self.t = 0
        self.prev_pose = self.state.rf[0][:, [layout.X, layout.Y, layout.HEADING]].copy()
        self.phase = "connecting"
        self.connect_deadline = time.monotonic() + self.v["start_timeout"]
        self._publish_state(force=True)
        self._tick()

    def _connected(self) -> bool:
        return all(p.get_subscription_count() > 0 for p in self.sensor_pubs) and \
            all(s.get_publisher_count() > 0 for s in self.cmd_subs)

    def _begin_step(self) -> None:
        inputs = self.world.sense(self.t)
        ri = self.state.ri[0]
        self.commands.clear()
        self.phase = "waiting"
        self.deadline = time.monotonic() + self.v["command_timeout"]
        seconds = self.total_steps * self.dt  # the stamp of this step's world state
        datas = self.sensors_wire.encode(self.t, inputs, ri[:, layout.SETTING], ri[:, layout.GRIP], ri[:, layout.CARRY],
                                         self.state.btype, seconds)
        for pub, data in zip(self.sensor_pubs, datas):
            pub.publish(data)

    def _advance(self) -> None:
        self.received[:] = False
        if self.commands:
            got = np.fromiter(self.commands, np.int64, len(self.commands))
            self.received[got] = True
            self.outputs[got] = [c[0] for c in self.commands.values()]
            self.actions[got] = [c[1] for c in self.commands.values()]
        skip = ~self.received
        self.fault_now[:] = skip
        if skip.any():
            self.faults[skip] += 1
            self.get_logger().warning(f"step {self.t}: no command from robot(s) {np.flatnonzero(skip).tolist()} "
                                      f"(they do nothing; faults so far {int(self.faults.sum())})",
                                      throttle_duration_sec=1.0)
        self.prev_pose = self.state.rf[0][:, [layout.X, layout.Y, layout.HEADING]].copy()
        self.world.apply(self.t, self.outputs, self.actions, self.behaviour, self.switches, self.stats, skip)
        self.t += 1
        self.total_steps += 1
        self.clock_pub.publish(self.clock_wire.encode(self.total_steps * self.dt))
        done = self.t >= self.iterations
        if done:
            self.phase = "done"
        self._publish_state(force=done)
        k = self.v["markers_every"]
        if k and (self.t % k == 0 or done):
            self._publish_markers()
        if not done:
            self._begin_step()
            return
        self.get_logger().info(f"epoch {self.epoch} of seed {self.seed} done: {int(self.stats[layout.ST_PLACED])} placed, "
                               f"{int(self.faults.sum())} faults, {self.refused} refused commands")
        if self.v["loop"]:
            epoch, seed = self.epoch + 1, self.seed
            if epoch >= self.params["epochs"]:
                epoch, seed = 0, seed + 1
            self.reset(self.env_name, seed, epoch)
        elif self.v["autostart"] and self.v["exit_when_done"]:
            self.finished = True

    def _tick(self) -> None:
        if self.phase == "connecting":
            if self._connected() or time.monotonic() > self.connect_deadline:
                if not self._connected():
                    self.get_logger().warning("start: not every robot's controller is connected; starting anyway")
                self._begin_step()
                if not self.lockstep:
                    return  # the next tick applies this step
        elif self.phase == "waiting":
            if not self.lockstep or time.monotonic() > self.deadline:
                self._advance()

    def _on_command_bytes(self, i: int, data: bytes) -> None:
        try:
            msg = self.command_wire.decode(data)
        except ValueError as exc:
            self._refuse(i, "bytes", f"refused motor command: {exc}")
            return
        self._on_command(i, msg)

    def _on_command(self, i: int, msg) -> None:
        fault = messages.command_fault(msg, i)
        if fault is not None:
            self._refuse(i, fault[0], f"refused motor command for step {msg.step}: {fault[1]}")
            return
        if self.phase != "waiting" or msg.step != self.t:
            return  # a command for a step that is over (after a timeout or a reset)
        self.commands[i] = (msg.outputs, msg.action)
        if self.lockstep and len(self.commands) == self.n:
            self._advance()

    def _refuse(self, i: int, kind: str, text: str) -> None:
        """Count a refused command; name its sender once per robot and kind of fault (a hostile
        controller sends one every step: the log gets one line, the epoch's summary the count)."""
        self.refused += 1
        if (i, kind) in self._named:
            return
        self._named.add((i, kind))
        topic = topics.command_topic(i)
        senders = sorted({f"{e.node_namespace.rstrip('/')}/{e.node_name}"
                          for e in self.get_publishers_info_by_topic(self.cmd_subs[i].topic_name)})
        self.get_logger().error(f"robot {i}: {text} (on {topic} from {', '.join(senders) or 'a node not discovered yet'}; "
                                "further commands refused for this reason are counted, not logged)")

    # -- state -----------------------------------------------------------------------------------
    def state_msg(self):
        seconds = self.total_steps * self.dt
        if self.state is None:
            m = self._WorldState(env=self.env_name, step=self.t, iterations=self.iterations, done=self.phase == "done")
            m.header = messages.header(seconds, self.world_frame)
            return m
        s = self.state
        rf, ri, bf, bi, btype = s.rf[0], s.ri[0], s.bf[0], s.bi[0], s.btype
        pose = rf[:, [layout.X, layout.Y, layout.HEADING]]
        linear, angular = np.zeros(self.n), np.zeros(self.n)
        if self.t:
            for i in range(self.n):
                dx, dy = pose[i, 0] - self.prev_pose[i, 0], pose[i, 1] - self.prev_pose[i, 1]
                linear[i] = math.hypot(dx, dy) / self.dt
                angular[i] = math.remainder(pose[i, 2] - self.prev_pose[i, 2], 2 * math.pi) / self.dt
        blocks = np.column_stack([bf[:, 0], bf[:, 1], bi[:, layout.BSTATE], bi[:, layout.BSTRUCT]])
        structures = []
        for sid in range(int(s.n_structures[0, 0])):
            size = int(s.sizes[0, sid])
            ids = [k for k in range(len(btype)) if bi[k, layout.BSTATE] == layout.PLACED and bi[k, layout.BSTRUCT] == sid]
            structures.append(messages.structure(sid, ids, [int(c) + 1 for c in s.cells[0, sid, :size, 2]], correct=size,
                                                 required=int(self.spec.structure_size)))
        counts = {"stats": self.stats, "behaviour": self.behaviour, "switches": self.switches,
                  "robot_placed": ri[:, layout.N_PLACED], "faults": self.faults,
                  "robot_counts": ri[:, list(layout.ROBOT_COUNTS.values())]}
        msg = messages.world_state(seconds, self.env_name, self.seed, self.epoch, self.t, self.iterations,
                                    self.phase == "done", pose, ri[:, layout.SETTING], ri[:, layout.CARRY], blocks, btype,
                                    structures, self.stats[layout.ST_PLACED], actions=self.actions, outputs=self.outputs,
                                    gripper=ri[:, layout.GRIP], speeds=(linear, angular), faults_now=self.fault_now,
                                    counts=counts)
        msg.header.frame_id = self.world_frame
        return msg

    def _publish_state(self, force: bool = False) -> None:
        pose = self.state.rf[0][:, [layout.X, layout.Y, layout.HEADING]]
        # every step, so TF never goes stale; but a reset keeps the clock where the last epoch
        # ended, and a second transform at a stamp already sent is one that tf2 drops
        # (TF_REPEATED_DATA): the new epoch's start poses wait for its first step's stamp
        if self.total_steps != self.tf_sent_at:
            self.tf_pub.publish(self.tf_wire.encode(self.total_steps * self.dt, pose))
            self.tf_sent_at = self.total_steps
        k = self.v["state_every"]
        if force or (k and self.t % k == 0):
            self.state_pub.publish(self.state_msg())

    def _publish_markers(self) -> None:
        drawn = markers.build(self.state, 0, self.cfg, messages.time(self.total_steps * self.dt),
                              self.fault_now, self.params["block_size"])
        if self.frame_prefix:
            for m in drawn.markers:
                m.header.frame_id = self.world_frame
        self.marker_pub.publish(drawn)

    # -- services --------------------------------------------------------------------------------
    def _on_reset(self, request, response):
        try:
            self.reset(request.env or self.env_name, int(request.seed), int(request.epoch))
            response.success, response.message = True, ""
        except Exception as exc:  # noqa: BLE001 - the caller gets the reason
            response.success, response.message = False, str(exc)
            self.get_logger().error(f"reset_epoch refused: {exc}")
        return response

    def _on_get_state(self, request, response):
        response.state = self.state_msg()
        return response


def main(argv: list[str] | None = None) -> int:
    return run_node("world_node", WorldNode, argv, executor=os.environ.get("GACC_EXECUTOR", "events"))


if __name__ == "__main__":
    sys.exit(main())
