"""RobotSensors messages a controller receives: finite readings, and a step that moves on.

A NaN reading fed to the recurrent network would poison its hidden state for the rest of the
epoch; a message for a step already answered (a duplicate, or one delivered late and out of
order) would advance the hidden state twice. Step 0 starts an epoch and is always taken (so a
lost step 0 costs the rest of that epoch's commands: the world counts them as faults).
"""

from __future__ import annotations

import math


def sensors_problem(msg, last_step: int | None) -> str | None:
    """Why `msg` must not reach the network, or None. last_step: the step last answered."""
    readings = [*msg.ir, *msg.light]  # plain floats: this runs per robot and step
    if not all(map(math.isfinite, readings)):
        bad = next(k for k, v in enumerate(readings) if not math.isfinite(v))
        return f"step {msg.step}: input SI-{bad} is {float(readings[bad])} (NaN or infinite)"
    if last_step is not None and msg.step != 0 and msg.step <= last_step:
        return f"step {msg.step} is stale or out of order (step {last_step} was answered already)"
    return None
