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
  instead of compiling; a test in COMPILING_FILES gets it first without asking. On a machine that
  has not compiled them yet this takes a minute or more, once.

Markers (setup.cfg registers them), assigned here so that a new test needs no decorator:
- ros: the test uses one of the fixtures above, or its file starts ROS itself (ROS_FILES);
- slow: its file is in SLOW_FILES, or its name starts with an entry of SLOW_TESTS for its file.
  `make test-fast` runs the rest (every package is in it); `make test` runs everything.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from gacc_ros.rosenv import default_domain_id, ros_env, workspace_install


ROS_FIXTURES = {"ros_workspace", "ros_subprocess_env", "ros_domain_id"}
# files whose tests start rclpy or ROS processes without those fixtures
ROS_FILES = {"test_bag.py", "test_deploy.py", "test_frames.py", "test_graph.py", "test_graph_faults.py",
             "test_graph_params.py", "test_graph_trust.py", "test_hostile_controller.py", "test_msgs_exchange.py", "test_packaging.py",
             "test_ros_package.py", "test_view.py"}
# whole files of slow tests: ROS graphs and processes, colcon builds, Ray, kill-and-resume loops
SLOW_FILES = {"test_cluster.py", "test_deploy.py", "test_graph.py", "test_graph_faults.py", "test_graph_params.py",
              "test_graph_trust.py",
              "test_hostile_controller.py", "test_hostile_grid.py", "test_hostile_inputs.py", "test_hostile_kept.py",
              "test_hostile_nodes.py", "test_hostile_resume.py",
              "test_hostile_surfaces.py", "test_kill_resume.py", "test_packaging.py", "test_ros_package.py"}
# files whose tests start processes that evaluate (ROS nodes, Ray workers, forked sessions) and
# wait on them with a deadline: a process that compiled the kernels first would miss it
COMPILING_FILES = {"test_bag.py", "test_cluster.py", "test_deploy.py", "test_frames.py", "test_graph.py",
                   "test_graph_faults.py", "test_graph_params.py", "test_grid.py", "test_hostile_controller.py",
                   "test_hostile_grid.py", "test_kill_resume.py", "test_msgs_exchange.py", "test_render.py",
                   "test_resume.py", "test_ros_package.py", "test_view.py"}
# single slow tests: file -> name prefixes (a parametrized test's id starts with its name)
SLOW_TESTS = {
    "test_bag.py": ("test_bad_bags_give_one_line_and_exit_2", "test_killed_recorder_leaves_a_readable_partial_bag"),
    "test_budget.py": ("test_budget_flag",),
    "test_frames.py": ("test_world_node_broadcasts_world_to_robot_frames",),
    "test_grid.py": ("test_killed_grid_resumes_without_redoing_finished_runs", "test_tiny_grid_on_local_ray",
                     "test_kept_results_resume_a_grid_on_a_fresh_clone"),
    "test_numba_cache.py": ("test_a_second_clone_loads_what_the_first_compiled",
                            "test_gacc_compile_leaves_nothing_to_compile"),
    "test_render.py": ("test_render_draws_the_fittest_recorded_lifetime_unless_asked",),
    "test_kernels.py": ("test_the_plain_njit_fallback_gives_the_same_bits",),
    "test_resume.py": ("test_kill9_then_resume_is_bit_identical",),
    "test_sim2sim.py": ("test_batch_and_pymunk_distributions_agree",),
    "test_view.py": ("test_a_running_evolution_streams_its_fittest_teams_lifetimes",
                     "test_a_viewer_that_unsubscribes_and_disconnects_leaves_no_errors"),
}


def pytest_collection_modifyitems(config: pytest.Config, items: list) -> None:
    for item in items:
        name = item.path.name
        if name in ROS_FILES or ROS_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.ros)
        if name in COMPILING_FILES and "compiled_kernels" not in item.fixturenames:
            item.fixturenames.insert(0, "compiled_kernels")  # first: before the module's own fixtures
        if name in SLOW_FILES or item.name.startswith(SLOW_TESTS.get(name, ("\0",))):
            item.add_marker(pytest.mark.slow)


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


@pytest.fixture(scope="session")
def compiled_kernels() -> None:
    from gacc_ros.cli import main

    assert main(["compile", "--quiet"]) == 0
