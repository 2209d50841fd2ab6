"""controller_node: the evolved recurrent networks (section 3.3.5) for one robot or a set of them.

    ros2 run gacc_ros controller_node --ros-args --params-file config/graph.yaml \
        -r __node:=controller_0 -p robot_ids:=[0,1,2] -p weights_file:=best_team.json

For each robot i in robot_ids it takes /robot_<i>/sensors and answers with /robot_<i>/motor_cmd
for the same step, computed by gacc_ros.control.network.robot_step (the kernel the embedded
worlds use) with the robot's recurrent hidden state; the hidden state starts at zero at step 0
of every epoch and whenever new weights arrive. Weights come from weights_file (a team file:
robot i gets team[i]; a controller file: every robot gets it), from the service
/robot_<i>/load_controller (gacc_msgs/LoadController), or from the topic /controllers/weights
(gacc_msgs/ControllerWeights, latched). A robot without weights sends nothing (the world
counts it as a fault).
"""

from __future__ import annotations

import os
import sys

import numpy as np
from rclpy.node import Node

from gacc_ros.control.network import robot_step
from gacc_ros.errors import ConfigError, GaccError
from gacc_ros.interface import messages, parameters, topics, wire
from gacc_ros.io import weights as weights_io
from gacc_ros.nodes.entry import run_node
from gacc_ros.validation.sensors import sensors_problem


class ControllerNode(Node):
    # logged at start with the file section or -p each value came from
    KEY_PARAMETERS = ("robot_ids", "weights_file", "use_sim_time")

    def __init__(self, name: str = "controller_node"):
        super().__init__(name, automatically_declare_parameters_from_overrides=True)  # parameters.given
        from gacc_msgs.msg import ControllerWeights, MotorCommand, RobotSensors
        from gacc_msgs.srv import LoadController

        # the world kernel's version (world/versions.py), whose logistic the network computes
        self.v = parameters.declare(self, {**parameters.CONTROLLER, "kernel": parameters.TABLE1["kernel"]},
                                    known=parameters.GRAPH)
        ids = [int(i) for i in self.v["robot_ids"]]
        if not ids or min(ids) < 0 or len(set(ids)) != len(ids):
            raise ConfigError(f"parameter 'robot_ids' must be distinct non-negative robot indices, got {ids}")
        self.ids = ids
        self.weights: dict[int, np.ndarray] = {}
        self.hidden = {i: np.zeros(4) for i in ids}
        self.last_step: dict[int, int | None] = {i: None for i in ids}
        self.meta = {}
        if self.v["weights_file"]:
            arr, self.meta = weights_io.load(self.v["weights_file"])
            for i in ids:
                if arr.ndim == 2:
                    self.weights[i] = np.ascontiguousarray(arr)
                elif i < arr.shape[0]:
                    self.weights[i] = np.ascontiguousarray(arr[i])
                else:
                    raise ConfigError(f"{self.v['weights_file']}: team has {arr.shape[0]} robots; robot {i} does not exist")
        self._out = np.zeros(4)
        self._new_hidden = np.zeros(4)
        robot_step(np.zeros((4, 24)), np.zeros(16), np.zeros(4), self._out, self._new_hidden, self.v["kernel"])  # compile now
        self.pubs = {i: self.create_publisher(MotorCommand, topics.node_relative(topics.command_topic(i)), topics.commands_qos()) for i in ids}
        # sensors in and commands out as CDR bytes (interface/wire.py): no Python message per robot and step
        self.sensors_wire, self.command_wire = wire.SensorsWire(), wire.CommandWire()
        self.subs = [self.create_subscription(RobotSensors, topics.node_relative(topics.sensors_topic(i)),
                                              lambda data, i=i: self._on_sensors_bytes(i, data),
                                              topics.sensors_qos(), raw=True) for i in ids]
        self.srvs = [self.create_service(LoadController, topics.node_relative(topics.load_service(i)), lambda q, r, i=i: self._on_load(i, q, r))
                     for i in ids]
        self.create_subscription(ControllerWeights, topics.node_relative(topics.WEIGHTS), self._on_weights_topic, topics.latched_qos())
        self.steps = 0
        self.get_logger().info(f"controllers for robots {ids}; weights for {sorted(self.weights)}"
                               + (f" from {self.v['weights_file']}" if self.v["weights_file"] else ""))

    def set_weights(self, robot: int, shape, data) -> str | None:
        """Install weights for a robot; None on success, else why not."""
        if robot not in self.hidden:
            return f"robot {robot} is not run by {self.get_name()} (robots {self.ids})"
        try:
            arr = np.asarray(data, dtype=np.float64)
            shape = tuple(int(s) for s in shape)
            if shape == (96,):
                shape = (4, 24)
            arr = weights_io._check_array(arr.reshape(shape), f"robot {robot} weights", team=False)
        except (ValueError, GaccError) as exc:
            return str(exc)
        self.weights[robot] = np.ascontiguousarray(arr)
        self.hidden[robot] = np.zeros(4)
        return None

    def _on_load(self, robot: int, request, response):
        w = request.weights
        why = None if int(w.robot_id) == robot else f"weights.robot_id {w.robot_id} sent to robot {robot}'s service"
        why = why or self.set_weights(robot, w.shape, w.data)
        response.success, response.message = why is None, why or ""
        if why:
            self.get_logger().error(f"robot {robot}: refused weights: {why}")
        return response

    def _on_weights_topic(self, w) -> None:
        robot = int(w.robot_id)
        if robot in self.hidden:
            why = self.set_weights(robot, w.shape, w.data)
            if why:
                self.get_logger().error(f"robot {robot}: refused weights: {why}")

    def _on_sensors_bytes(self, robot: int, data: bytes) -> None:
        try:
            msg = self.sensors_wire.decode(data)
        except ValueError as exc:  # the world counts the missing command
            self.get_logger().error(f"robot {robot}: refused sensors: {exc}")
            return
        self._on_sensors(robot, msg)

    def _on_sensors(self, robot: int, msg) -> None:
        weights = self.weights.get(robot)
        if weights is None:
            self.get_logger().warning(f"robot {robot}: no weights yet; no command sent", throttle_duration_sec=5.0)
            return
        why = sensors_problem(msg, self.last_step[robot])
        if why:  # refused before it touches the hidden state; the world counts the missing command
            self.get_logger().error(f"robot {robot}: refused sensors: {why}")
            return
        self.last_step[robot] = int(msg.step)
        if msg.step == 0:
            self.hidden[robot] = np.zeros(4)  # a new epoch: the recurrent inputs start at zero
        inputs = messages.sensor_inputs(msg)
        out, new_hidden = np.empty(4), np.empty(4)
        robot_step(weights, inputs, self.hidden[robot], out, new_hidden, self.v["kernel"])
        self.hidden[robot] = new_hidden
        outputs = out.tolist()  # sigmoids of finite sums: never NaN, so index(max) is argmax, first of equal maxima
        self.pubs[robot].publish(self.command_wire.encode(msg.step, robot, outputs, outputs.index(max(outputs)),
                                                          answers=msg))
        self.steps += 1


def main(argv: list[str] | None = None) -> int:
    return run_node("controller_node", ControllerNode, argv, executor=os.environ.get("GACC_EXECUTOR", "events"))


if __name__ == "__main__":
    sys.exit(main())
