"""RobotSensors messages a controller receives: finite readings, and a step that moves on.

A NaN reading fed to the recurrent network would poison its hidden state for the rest of the
epoch; a message for a step already answered (a duplicate, or one delivered late and out of
order) would advance the hidden state twice. Step 0 starts an epoch and is always taken (so a
lost step 0 costs the rest of that epoch's commands: the world counts them as faults).
"""

from __future__ import annotations

import numpy as np


def sensors_problem(msg, last_step: int | None) -> str | None:
    """Why `msg` must not reach the network, or None. last_step: the step last answered."""
    readings = np.concatenate([np.asarray(msg.ir, dtype=np.float64), np.asarray(msg.light, dtype=np.float64)])
    if not np.isfinite(readings).all():
        bad = int(np.flatnonzero(~np.isfinite(readings))[0])
        return f"step {msg.step}: input SI-{bad} is {readings[bad]} (NaN or infinite)"
    if last_step is not None and msg.step != 0 and msg.step <= last_step:
        return f"step {msg.step} is stale or out of order (step {last_step} was answered already)"
    return None
