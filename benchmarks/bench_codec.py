"""The message codec's hot paths, without DDS: the graph's per-step bytes (interface/wire.py:
every robot's RobotSensors of a step, a MotorCommand per robot, their decoding) and one
recorded epoch's world states, sensors and commands encoded in batches
(recording/batch_encode.py). `run()` returns records {"name", "value", "unit", ...conditions};
each figure is the fastest of five repeats.
"""

from __future__ import annotations

import json
import time

from common import conditions

ROBOTS = 20
STEPS = 200


def _best(fn, repeats: int = 5) -> float:
    fn()  # layouts built, caches warm
    best = float("inf")
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def _wire() -> list[dict]:
    import numpy as np

    from gacc_ros.interface import wire

    rng = np.random.default_rng(0)
    inputs = rng.random((ROBOTS, 16))
    light, grip = rng.integers(0, 3, ROBOTS), rng.integers(0, 3, ROBOTS)
    carried, btype = rng.integers(-1, 6, ROBOTS), rng.integers(0, 2, 6)
    sensors, commands = wire.SensorsWire(), wire.CommandWire()
    datas = sensors.encode(3, inputs, light, grip, carried, btype, 0.3)
    answers = [sensors.decode(d) for d in datas]
    outputs = rng.random((ROBOTS, 4))
    cmds = [commands.encode(3, i, outputs[i], 1, answers[i]) for i in range(ROBOTS)]

    def encode_sensors():
        for t in range(STEPS):
            sensors.encode(t, inputs, light, grip, carried, btype, 0.1 * t)

    def decode_sensors():
        for _ in range(STEPS):
            for d in datas:
                sensors.decode(d)

    def encode_commands():
        for t in range(STEPS):
            for i in range(ROBOTS):
                commands.encode(t, i, outputs[i], 1, answers[i])

    def decode_commands():
        for _ in range(STEPS):
            for d in cmds:
                commands.decode(d)

    cond = {"robots": ROBOTS, "steps": STEPS, **conditions()}
    per = STEPS * ROBOTS
    return [{"name": f"wire {name}", "value": round(_best(fn) / per * 1e6, 3), "unit": "us/message", **cond}
            for name, fn in (("RobotSensors encode", encode_sensors), ("RobotSensors decode", decode_sensors),
                             ("MotorCommand encode", encode_commands), ("MotorCommand decode", decode_commands))]


def _batches() -> list[dict]:
    import numpy as np

    from gacc_ros import params as P
    from gacc_ros.evaluation import BatchEvaluator
    from gacc_ros.recording import batch_encode

    iterations = 400
    params = P.merge(P.defaults(), {"epochs": 1, "iterations": iterations})
    team = np.random.default_rng(0).uniform(-1, 1, (ROBOTS, 4, 24))
    ev = BatchEvaluator("4", ROBOTS, params)
    kept = []
    ev.evaluate(team[None], np.array([1]), on_epoch=lambda e, start, rec: kept.append(rec))
    rec, btype, dt = kept[0], ev.environment.block_types(), float(params["iteration_dt"])
    step_s = np.arange(iterations + 1) * dt
    cond = {"env": "4", "robots": ROBOTS, "iterations": iterations, **conditions()}
    return [
        {"name": "batch world states, one epoch", "unit": "ms", **cond, "value": round(1e3 * _best(
            lambda: batch_encode.world_states(rec, 0, btype, "4", 1, 0, dt, iterations, step_s)), 2)},
        {"name": "batch sensors and commands, one epoch", "unit": "ms", **cond, "value": round(1e3 * _best(
            lambda: batch_encode.robot_steps(rec, 0, btype, step_s)), 2)},
        {"name": "batch clock, one epoch", "unit": "ms", **cond, "value": round(1e3 * _best(
            lambda: batch_encode.clock(step_s)), 3)},
    ]


def run() -> list[dict]:
    return _wire() + _batches()


if __name__ == "__main__":
    print(json.dumps(run(), indent=1))
