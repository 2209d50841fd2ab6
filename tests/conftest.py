"""Shared test setup.

Every ROS 2 participant the tests create, in this process or in a subprocess, stays on this
machine (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) and in a DDS domain of its own: `make test`
picks ROS_DOMAIN_ID per run; run directly, this file picks one from the PID.

Fixtures:
- ros_domain_id: this session's ROS_DOMAIN_ID (int).
- ros_workspace: the install/ prefix made by `make setup`; fails with a clear message when
  this process cannot load gacc_msgs (install/setup.sh not sourced). Use it in any test that
  imports gacc_msgs or starts nodes in-process.
- ros_subprocess_env: an environment dict for ROS subprocesses (gacc_ros.rosenv.ros_env with
  this session's domain); pass it as `env=` to subprocess.Popen.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from gacc_ros.rosenv import default_domain_id, ros_env, workspace_install


def pytest_configure(config: pytest.Config) -> None:
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.setdefault("ROS_DOMAIN_ID", str(default_domain_id()))


@pytest.fixture(scope="session")
def ros_domain_id() -> int:
    return int(os.environ["ROS_DOMAIN_ID"])


@pytest.fixture(scope="session")
def ros_workspace() -> Path:
    install = workspace_install()
    if install is None:
        pytest.fail("no install/setup.sh: run `make setup` (or `make test`) first", pytrace=False)
    lib = str(install / "lib")
    if lib not in os.environ.get("LD_LIBRARY_PATH", "").split(os.pathsep):
        pytest.fail(f"this process cannot load gacc_msgs: run the tests with `make test`, or "
                    f"`. {install}/setup.sh` before pytest", pytrace=False)
    return install


@pytest.fixture(scope="session")
def ros_subprocess_env(ros_domain_id: int) -> dict[str, str]:
    return ros_env(domain_id=ros_domain_id)
