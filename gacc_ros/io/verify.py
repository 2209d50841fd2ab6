"""Re-simulate the lifetimes recorded in a bag and compare trajectories (the lead implements
this; `gacc replay --verify BAG` calls it)."""

from __future__ import annotations

from gacc_ros.errors import GaccError


def verify_bag(path) -> tuple[bool, str]:
    """(ok, message): whether every recorded lifetime re-simulates to the same trajectory."""
    raise GaccError("replay --verify is not yet implemented (gacc_ros.io.verify.verify_bag)")
