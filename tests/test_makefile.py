"""`make demo` and `make test` keep DDS local in a domain: an exported ROS_DOMAIN_ID wins, then
GACC_DOMAIN_ID, then one derived from make's PID. Read from the commands make would run (-n)."""

from __future__ import annotations

import os
import re
import subprocess

import pytest

from tests.generated_msgs import ROOT

pytestmark = [pytest.mark.fast]


def _domains(target: str, **env: str) -> set[str]:
    base = {k: v for k, v in os.environ.items() if k not in ("ROS_DOMAIN_ID", "GACC_DOMAIN_ID", "MAKEFLAGS")}
    out = subprocess.run(["make", "-n", target], capture_output=True, text=True, check=True, cwd=ROOT,
                         env={**base, **env})
    return set(re.findall(r"export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST ROS_DOMAIN_ID=(\S*)", out.stdout))


@pytest.mark.parametrize("target", ["demo", "test", "bench"])
def test_an_exported_ros_domain_id_wins(target):
    assert _domains(target, ROS_DOMAIN_ID="42") == {"42"}
    assert _domains(target, ROS_DOMAIN_ID="42", GACC_DOMAIN_ID="7") == {"42"}


def test_gacc_domain_id_then_the_pid():
    assert _domains("demo", GACC_DOMAIN_ID="7") == {"7"}
    assert _domains("demo", ROS_DOMAIN_ID="", GACC_DOMAIN_ID="7") == {"7"}  # an empty export is no choice
    (pid,) = _domains("demo")
    assert 1 <= int(pid) <= 100
