"""Start-up of small commands: `gacc --help`, `gacc evolve --help` and one-line bad-input
errors, each a fresh `gacc` process (the installed entry point), timed REPEATS times.

Building the parser imports no numba (tests/test_cli_forgiving.py checks that), so these pay
Python, numpy and the parser only. Records: the median and the slowest of the runs, seconds,
with the machine's load (the machine is shared; an idle one is the target: 1.5 s).
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

from common import conditions

REPEATS = 7
ROOT = Path(__file__).resolve().parents[1]
COMMANDS = {
    "help": ["--help"],
    "evolve_help": ["evolve", "--help"],
    "mistyped_flag": ["evolve", "--generatons", "5"],
    "unknown_env": ["simulate", "--env", "99", "--team-size", "2", "--controller", "heuristic"],
    "missing_bag": ["info", "/nonexistent/bag"],
    "evolve_unknown_env": ["evolve", "--method", "cone", "--env", "99", "--team-size", "2", "--out", "/tmp/gacc-bench-none"],
    # under a file, so that no user (root included, for whom a missing folder is made) can write it
    "bad_out_dir": ["simulate", "--env", "1", "--team-size", "2", "--controller", "heuristic", "--png", "README.md/a.png"],
}


def _gacc() -> list[str]:
    found = shutil.which("gacc") or str(Path(sys.executable).parent / "gacc")
    return [found] if Path(found).exists() else [sys.executable, "-c", "import sys; from gacc_ros.cli import main; sys.exit(main())"]


def run() -> list[dict]:
    records = []
    for name, argv in COMMANDS.items():
        times = []
        for _ in range(REPEATS):
            t0 = time.perf_counter()
            done = subprocess.run(_gacc() + argv, capture_output=True, text=True, cwd=ROOT, env=dict(os.environ))
            times.append(time.perf_counter() - t0)
            expected = 0 if name.endswith("help") else 2
            if done.returncode != expected or (expected == 2 and len(done.stderr.strip().splitlines()) != 1):
                raise RuntimeError(f"gacc {' '.join(argv)}: exit {done.returncode}, stderr {done.stderr[-300:]!r}")
        for stat, value in (("median", statistics.median(times)), ("max", max(times))):
            records.append({"name": f"startup_{name}_{stat}", "value": round(value, 3), "unit": "s",
                            "command": "gacc " + " ".join(argv), "repeats": REPEATS, **conditions()})
    return records
