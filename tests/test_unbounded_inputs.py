"""The inputs that once ran without bound (huge teams, worker counts, lifetimes, grids, a
checkpoint claiming 10^9 iterations) end with a one-line refusal, under a 2 GiB address-space
limit, each within 5 s of wall time (a hang watchdog, not a speed goal).

One subprocess runs them all through gacc_ros.cli.main, so the limit applies to the whole
process and its start-up is paid once.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

pytestmark = [pytest.mark.fast]

CHILD = r'''
import io, json, resource, sys, time, contextlib
from pathlib import Path
import numpy as np
resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))
from gacc_ros.cli import main

root = Path(sys.argv[1])
run = root / "run"
with contextlib.redirect_stdout(io.StringIO()):
    assert main(["evolve", "--method", "cone", "--env", "shape-1", "--team", "2", "--generations", "1", "--epochs", "1",
                 "--iterations", "10", "--population", "4", "--out", str(run), "--quiet", "--no-bag"]) == 0
with np.load(run / "checkpoint.npz") as data:
    ck = {k: data[k] for k in data.files}
info = json.loads(str(ck["run"]))
info["params"]["iterations"] = 10**9
ck["run"] = np.array(json.dumps(info))
np.savez(run / "checkpoint.npz", **ck)
(root / "runs.yaml").write_text("methods: [cone]\nenvs: [1]\nteams: [2]\nruns: 1000000000000\n")
(root / "teams.yaml").write_text("methods: [cone]\nenvs: [1]\nteams: [100000]\nruns: 1\n")
cases = {
    "evolve --team 100000": ["evolve", "--method", "cone", "--env", "1", "--team", "100000", "--out", str(root / "a")],
    "simulate --team 100000": ["simulate", "--env", "1", "--team", "100000"],
    "evolve --workers 1000": ["evolve", "--method", "cone", "--env", "1", "--team", "2", "--workers", "1000",
                              "--out", str(root / "b")],
    "simulate --lifetimes 1e9": ["simulate", "--env", "1", "--team", "2", "--lifetimes", "1000000000"],
    "test-phase --lifetimes 1e9": ["test-phase", str(run), "--lifetimes", "1000000000"],
    "resume, checkpoint with 1e9 iterations": ["evolve", "--resume", str(run)],
    "experiment runs 1e12": ["experiment", "--config", str(root / "runs.yaml"), "--out", str(root / "c")],
    "experiment teams [100000]": ["experiment", "--config", str(root / "teams.yaml"), "--out", str(root / "d")],
}
out = {}
for name, argv in cases.items():
    err = io.StringIO()
    t0 = time.monotonic()
    with contextlib.redirect_stderr(err):
        rc = main(argv)
    out[name] = {"rc": rc, "seconds": time.monotonic() - t0, "stderr": err.getvalue()}
out["maxrss_kib"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps(out))
'''


def test_unbounded_cases_are_refused_quickly_within_bounded_memory(tmp_path, ros_subprocess_env):
    proc = subprocess.run([sys.executable, "-c", CHILD, str(tmp_path)], capture_output=True, text=True, timeout=300,
                          env={**ros_subprocess_env, "GACC_LOG_DIR": str(tmp_path / "logs")})
    assert proc.returncode == 0, proc.stderr[-3000:]
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    rss = result.pop("maxrss_kib")
    assert len(result) == 8
    for name, r in result.items():
        lines = r["stderr"].strip().splitlines()
        assert r["rc"] == 2 and len(lines) == 1 and "Traceback" not in r["stderr"], (name, r)
        assert r["seconds"] < 5.0, (name, r)
    assert rss < 1_500_000, f"peak resident memory {rss} KiB"
