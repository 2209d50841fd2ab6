"""`gacc compile`: compile the simulation kernels (numba) into this machine's cache now.

    gacc compile           # once per machine and source version; later commands load them

Every command compiles what it needs on first use, so this is never required; it moves the
wait (about 40 s on two idle cores, minutes on a busy machine) to a moment of your choosing,
and lets several processes started together (the ROS graph, a Ray grid, the tests) load the
kernels instead of each compiling them. Each step runs a tiny real job on the paths that
compile: the batch world (an evolution recorded to a bag), the bag's re-simulation, the
pymunk world with each kind of controller, and one robot's network step (the controller node).
"""

from __future__ import annotations

import contextlib
import io
import os
import sys
import tempfile
import time
from pathlib import Path

from gacc_ros.evolution.rundir import BEST_TEAM

TINY = ["--epochs", "1", "--iterations", "20"]


def register(subparsers) -> None:
    p = subparsers.add_parser("compile", help="compile the simulation kernels into the cache now",
                              description=__doc__)
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=run)


def steps(folder: Path) -> list[tuple[str, list[str] | None]]:
    """(what, gacc arguments) of each step; None: the robot step, called directly."""
    run = folder / "run"
    return [
        ("the batch world (a recorded evolution)", ["evolve", "--method", "cone", "--env", "1", "--team-size", "2",
                                                     "--generations", "1", "--population", "4", *TINY,
                                                     "--out", str(run), "--quiet"]),
        ("the bag's re-simulation", ["replay", "--verify", str(run / "bag")]),
        ("the pymunk world, heuristic controller", ["simulate", "--env", "1", "--team-size", "2", *TINY]),
        ("the pymunk world, evolved network", ["simulate", "--env", "1", "--controller",
                                                str(run / BEST_TEAM), *TINY]),
        ("the batch world, reference strategies", ["simulate", "--env", "1", "--team-size", "2", "--world", "batch",
                                                    "--controller", "dropper", *TINY]),
        ("one robot's network step (controller node)", None),
    ]


def _robot_step() -> None:
    import numpy as np

    from gacc_ros.control.network import robot_step

    robot_step(np.zeros((4, 24)), np.zeros(16), np.zeros(4), np.zeros(4), np.zeros(4))


def _quietly(argv: list[str]) -> None:
    """Run `gacc argv` in this process, its output kept unless it fails."""
    from gacc_ros.cli import main
    from gacc_ros.errors import GaccError

    text = io.StringIO()
    with contextlib.redirect_stdout(text), contextlib.redirect_stderr(text):
        code = main(argv)
    if code != 0:
        raise GaccError(f"compile: `gacc {' '.join(argv)}` failed ({code}): {text.getvalue().strip()[-400:]}")


def run(args) -> int:
    from gacc_ros import _numba_cache

    _numba_cache.configure()
    say = (lambda *_: None) if args.quiet else (lambda line: print(line, flush=True))
    say(f"gacc compile: kernels cached in {os.environ.get('NUMBA_CACHE_DIR')}")
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="gacc-compile-") as tmp:
        todo = steps(Path(tmp))
        for k, (what, argv) in enumerate(todo, 1):
            say(f"gacc compile: step {k}/{len(todo)}: {what} ...")
            t = time.monotonic()
            _robot_step() if argv is None else _quietly(argv)
            say(f"gacc compile: step {k}/{len(todo)}: done in {time.monotonic() - t:.1f} s")
    say(f"gacc compile: all kernels compiled or loaded in {time.monotonic() - t0:.0f} s")
    sys.stdout.flush()
    return 0
