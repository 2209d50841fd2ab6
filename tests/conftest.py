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
- compiled_kernels: the simulation kernels compiled into this session's numba cache (`gacc
  compile`, in this process, with no deadline), so that processes a test starts load them
  instead of compiling. A file whose tests start processes that evaluate and wait on them with a
  deadline (ROS nodes, Ray workers, forked sessions) asks for it in its `pytestmark` with
  `pytest.mark.usefixtures("compiled_kernels")`; it is set up first. On a machine that has not
  compiled them yet this takes a minute or more, once.

Markers (setup.cfg registers them) are declared in each test file, so they move with it:
- fast or slow, the tier: every test file declares exactly one in its module-level `pytestmark`
  (tests/test_markers.py checks). A single slow test in a fast file carries `@pytest.mark.slow`:
  the test's own tier wins over its file's, and each test ends up with exactly one tier marker,
  so `-m fast` and `-m "not slow"` select the same tests. `make test-fast` runs the tests not
  marked slow (every package is in it); `make test` runs everything.
- ros: the test uses one of the fixtures above (added here), or its file starts ROS itself
  (`pytest.mark.ros` in its `pytestmark`).

`make test` runs two test processes (pytest-xdist, `--dist loadgroup`; `make test
TEST_WORKERS=0` runs one). The tests of the files in RAY_FILES, which start Ray instances, form
one group, and the other tests that start ROS processes (the ros marker) another; a group runs
on one worker, one test at a time; the rest are shared out. Each worker has a DDS domain of its
own, so a ROS test of the one group and of the other never hear each other.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from gacc_ros.rosenv import default_domain_id, ros_env, workspace_install


ROS_FIXTURES = {"ros_workspace", "ros_subprocess_env", "ros_domain_id"}
# test files that run a grid (`gacc experiment`), which starts a Ray instance of its own
RAY_FILES = {"test_cli_forgiving.py", "test_cluster.py", "test_grid.py", "test_hostile_grid.py",
             "test_hostile_inputs.py", "test_kernel_version.py", "test_unbounded_inputs.py"}
TIERS = ("fast", "slow")


def _tiers(node) -> set[str]:
    return {mark.name for mark in node.own_markers if mark.name in TIERS}


def _tier(item: pytest.Item) -> str:
    """The tier of the nearest node that declares one: the test's own marker wins over its file's."""
    for node in reversed(item.listchain()):
        declared = _tiers(node)
        if len(declared) > 1:
            raise pytest.UsageError(f"{item.nodeid}: marked both fast and slow; keep one")
        if declared:
            return declared.pop()
    raise pytest.UsageError(f"{item.path.name} declares no tier: add `pytestmark = [pytest.mark.fast]` "
                            f"(or slow) below its imports")


@pytest.hookimpl(tryfirst=True)  # before `-m` deselects by these markers
def pytest_collection_modifyitems(config: pytest.Config, items: list) -> None:
    tiers = [_tier(item) for item in items]
    for item, tier in zip(items, tiers):
        for node in item.listchain():  # each test ends up with exactly one tier marker: its own
            node.own_markers[:] = [mark for mark in node.own_markers if mark.name not in TIERS]
        item.add_marker(tier)
        if ROS_FIXTURES & set(item.fixturenames):
            item.add_marker(pytest.mark.ros)
        if item.path.name in RAY_FILES:  # one at a time on one worker: one Ray instance at a time
            item.add_marker(pytest.mark.xdist_group("ray"))
        elif item.get_closest_marker("ros"):  # likewise: the ROS graphs do not share the cores
            item.add_marker(pytest.mark.xdist_group("ros"))
        if "compiled_kernels" in item.fixturenames:  # first: before the module's own fixtures
            item.fixturenames.remove("compiled_kernels")
            item.fixturenames.insert(0, "compiled_kernels")


def pytest_configure(config: pytest.Config) -> None:
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.setdefault("ROS_DOMAIN_ID", str(default_domain_id()))
    worker = os.environ.get("PYTEST_XDIST_WORKER", "gw0")  # pytest-xdist's gw0, gw1, ...
    if worker != "gw0":  # another worker, another domain: 50 further on, in 1..100
        k = int(worker.removeprefix("gw"))
        os.environ["ROS_DOMAIN_ID"] = str((int(os.environ["ROS_DOMAIN_ID"]) - 1 + 50 * k) % 100 + 1)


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


@pytest.fixture(scope="session")
def compiled_kernels() -> None:
    from gacc_ros.cli import main

    assert main(["compile", "--quiet"]) == 0
