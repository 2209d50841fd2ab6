"""The sensing of this checkout against an older revision's, over the same world states, in one
process: REV's world/sensors.py is loaded beside this checkout's (it must take the placed
blocks as grid lists, as before 2a21c71), both are compiled, and each is timed in turn over
ROUNDS rounds of ITERATIONS calls. Checks first that both give the same readings.

    python benchmarks/sense_against.py [REV]   (default a423d73)

Prints ns a robot-step, the fastest round, for the team-50 evolved team after 500 iterations
(kernels 1 and 2) and a random team of 100 (kernel 2).
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from common import setup

from gacc_ros.core import layout as F
from gacc_ros.jit import kernel
from gacc_ros.world import grid, sensors

ROOT = Path(__file__).resolve().parents[1]
ROUNDS, ITERATIONS = 15, 300


def _load(rev: str):
    source = subprocess.run(["git", "-C", str(ROOT), "show", f"{rev}:gacc_ros/world/sensors.py"], check=True,
                            capture_output=True, text=True).stdout
    path = Path(tempfile.mkdtemp(prefix="gacc-sense-")) / "old_sensors.py"
    path.write_text(source)
    spec = importlib.util.spec_from_file_location("old_sensors", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _timer(sense):
    @kernel
    def run(rf, ri, bf, bi, btype, cfg, rh, rn, bh, bn, ph, pn, inputs, its):
        for _ in range(its):
            sense(rf, ri, bf, bi, btype, cfg, rh, rn, bh, bn, ph, pn, inputs)
    return run


def main() -> None:
    rev = sys.argv[1] if len(sys.argv) > 1 else "a423d73"
    old, new = _timer(_load(rev).sense), _timer(sensors.sense)
    for robots, evolved, version in ((50, 500, 2), (50, 500, 1), (100, None, 2)):
        _, _, cfg, _, st, _ = setup(robots, 1, kernel=version, evolved_after=evolved)
        rf, ri, bf, bi, bt = st.rf[0], st.ri[0], st.bf[0], st.bi[0], st.btype
        g, Q, cell = int(cfg[F.C_GRID]), bf.shape[0], cfg[F.C_CELL]
        rh, rn = np.zeros(g * g, np.int64), np.zeros(robots, np.int64)
        bh, bn, ph, pn = np.zeros(g * g, np.int64), np.zeros(Q, np.int64), np.zeros(g * g, np.int64), np.zeros(Q, np.int64)
        ps, po = np.zeros(2 * g * g + 1, np.int64), np.zeros(Q, np.int64)
        grid.build(rf[:, F.X], rf[:, F.Y], cell, g, rh, rn, np.zeros(robots, np.int64))
        grid.build_where(bf[:, 0], bf[:, 1], bi[:, F.BSTATE], F.FREE, cell, g, bh, bn)
        grid.build_where(bf[:, 0], bf[:, 1], bi[:, F.BSTATE], F.PLACED, cell, g, ph, pn)
        grid.build_by_type(bf[:, 0], bf[:, 1], bi[:, F.BSTATE], F.PLACED, bt, cell, g, ps, po)
        a, b, rf0 = np.zeros((robots, 16)), np.zeros((robots, 16)), rf.copy()
        old(rf, ri, bf, bi, bt, cfg, rh, rn, bh, bn, ph, pn, a, 1)
        rf[:] = rf0
        new(rf, ri, bf, bi, bt, cfg, rh, rn, bh, bn, ps, po, b, 1)
        if not np.array_equal(a, b):
            raise SystemExit(f"sense_against: {rev} and this checkout read differently")
        times = {"old": [], "new": []}
        for _ in range(ROUNDS):
            for name, fn, ph_, pn_ in (("old", old, ph, pn), ("new", new, ps, po)):
                t = time.perf_counter()
                fn(rf, ri, bf, bi, bt, cfg, rh, rn, bh, bn, ph_, pn_, a, ITERATIONS)
                times[name].append(time.perf_counter() - t)
        ns = {k: min(v) / ITERATIONS / robots * 1e9 for k, v in times.items()}
        team = "evolved team-50 team" if evolved else f"random team of {robots}"
        print(f"{team}, kernel {version}: {rev} {ns['old']:.1f} ns a robot-step, this checkout {ns['new']:.1f}")


if __name__ == "__main__":
    main()
