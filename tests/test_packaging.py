"""gacc_ros as a ROS 2 package: package.xml, setup.py, a colcon-style install, make setup's
install/, gacc_ros.rosenv and setup's one-line errors."""

from __future__ import annotations

import importlib.metadata
import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from catkin_pkg.package import parse_package

import gacc_ros
from gacc_ros.rosenv import ros_env

pytestmark = [pytest.mark.slow, pytest.mark.ros]

ROOT = Path(__file__).resolve().parent.parent
PY = f"python{sys.version_info.major}.{sys.version_info.minor}"
EXECUTABLES = {"gacc", "world_node", "controller_node", "evolution_manager", "robot_controller", "standin_robot"}
ROS_DEPENDS = {"rclpy", "gacc_msgs", "std_msgs", "builtin_interfaces", "rosgraph_msgs", "geometry_msgs",
               "sensor_msgs", "nav_msgs", "visualization_msgs", "tf2_msgs", "rcl_interfaces", "ament_index_python",
               "launch", "launch_ros"}
LAUNCH_ONLY = {"launch", "launch_ros"}  # used by launch/ only, not installed in this workspace
PIP_NAME = {"yaml": "pyyaml", "pil": "pillow"}  # rosdep key stem -> pip distribution, where they differ
# Python modules with a rosdep key (rosdistro's rosdep/python.yaml), and those without one
# llvmlite (jit.py binds libm's exp with it) comes with numba, in pip and rosdep alike: no key of its own
ROSDEP_KEY = {"numpy": "python3-numpy", "numba": "python3-numba", "llvmlite": "python3-numba", "scipy": "python3-scipy",
              "yaml": "python3-yaml", "matplotlib": "python3-matplotlib", "PIL": "python3-pil"}
PIP_ONLY = {"pymunk": "pymunk", "mcap": "mcap", "mcap_ros2": "mcap-ros2-support", "ray": "ray",
            "foxglove": "foxglove-sdk"}


def canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


@pytest.fixture(scope="module")
def package():
    warnings: list[str] = []
    pkg = parse_package(str(ROOT / "package.xml"), warnings=warnings)
    assert warnings == []
    return pkg


@pytest.fixture(scope="module")
def setup_kwargs():
    """setup.py's arguments, as setuptools sees them (setup.py is run, not parsed as text)."""
    from distutils.core import run_setup

    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        dist = run_setup("setup.py", stop_after="init")
    finally:
        os.chdir(cwd)
    return dist


def test_package_xml_is_valid_format_3_ament_python(package):
    package.validate()  # raises on invalid content
    assert package.package_format == 3
    assert package.get_build_type() == "ament_python"
    assert package.name == "gacc_ros"
    depends = {d.name for d in package.exec_depends}
    assert ROS_DEPENDS <= depends
    assert set(ROSDEP_KEY.values()) <= depends
    assert not [d for d in depends if d.endswith("-pip")]  # no such keys in rosdistro


def imported_modules() -> dict[str, str]:
    """Top-level module -> one file importing it, over gacc_ros/ and launch/ (stdlib left out)."""
    import ast

    found: dict[str, str] = {}
    for path in sorted((ROOT / "gacc_ros").rglob("*.py")) + sorted((ROOT / "launch").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module] if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module
                     else [])
            for name in names:
                top = name.split(".")[0]
                if top not in sys.stdlib_module_names and top != "gacc_ros":
                    found.setdefault(top, str(path.relative_to(ROOT)))
    return found


def test_every_import_is_a_declared_dependency(package, setup_kwargs):
    depends = {d.name for d in package.exec_depends}
    pins = dict(line.split("==") for line in (ROOT / "requirements.lock").read_text().splitlines()
                if "==" in line and not line.startswith("#"))
    pip_line = next(line.strip().removesuffix("-->").strip() for line in (ROOT / "package.xml").read_text().splitlines()
                    if line.strip().startswith("pip install "))
    imports = imported_modules()
    assert {"numpy", "rclpy", "nav_msgs", "tf2_msgs", "rcl_interfaces", "launch_ros", "pymunk"} <= set(imports)
    for module, where in sorted(imports.items()):
        if module in PIP_ONLY:  # no rosdep key: the documented pip line installs the locked pin
            assert f"{PIP_ONLY[module]}=={pins[PIP_ONLY[module]]}" in pip_line.split(), (module, where)
        else:
            assert ROSDEP_KEY.get(module, module) in depends, (module, where)
    readme = (ROOT / "README.md").read_text()
    assert pip_line in readme


def test_interface_package_xml_is_valid_format_3():
    warnings: list[str] = []
    pkg = parse_package(str(ROOT / "msg_defs" / "gacc_msgs" / "package.xml"), warnings=warnings)
    pkg.validate()
    assert warnings == []
    assert pkg.package_format == 3 and pkg.get_build_type() == "ament_cmake"
    assert [g.name for g in pkg.member_of_groups] == ["rosidl_interface_packages"]
    assert "rosidl_default_generators" in {d.name for d in pkg.buildtool_depends}


def test_setup_py_agrees_with_package_xml(package, setup_kwargs):
    d = setup_kwargs
    assert d.get_name() == package.name == (ROOT / "resource" / package.name).name
    assert d.get_version() == package.version == gacc_ros.__version__
    assert d.get_license() == package.licenses[0]
    assert d.get_maintainer_email() == package.maintainers[0].email
    # python3-* dependencies of package.xml are setup.py's install_requires, by pip name
    xml_py = set()
    for dep in package.exec_depends:
        if dep.name.startswith("python3-"):
            stem = dep.name.removeprefix("python3-").removesuffix("-pip")
            xml_py.add(canonical(PIP_NAME.get(stem, stem)))
    setup_py = {canonical(re.split(r"[<>=!~ ;\[]", r, maxsplit=1)[0]) for r in d.install_requires} - {"setuptools"}
    assert xml_py | {canonical(n) for n in PIP_ONLY.values()} == setup_py
    # the ROS side: every ROS dependency is installed in this workspace (ament index)
    from ament_index_python.packages import get_package_prefix

    ros = {dep.name for dep in package.exec_depends if not dep.name.startswith("python3-")} - LAUNCH_ONLY
    for name in sorted(ros):
        assert Path(get_package_prefix(name)).is_dir(), name
    for name in sorted(setup_py):
        assert importlib.metadata.version(name)
    # what ament_python needs installed into share/
    data = {dest: list(files) for dest, files in d.data_files}
    assert data["share/ament_index/resource_index/packages"] == ["resource/gacc_ros"]
    assert "package.xml" in data["share/gacc_ros"]
    scripts = {ep.split("=")[0].strip() for ep in d.entry_points["console_scripts"]}
    assert EXECUTABLES <= scripts



def _workspace(tmp_path) -> Path:
    """This repository as ws/src/gacc_ros (its tracked and unignored files), and the workspace
    defaults file linked into ws/ as docs/graph.md says."""
    src = tmp_path / "ws" / "src" / "gacc_ros"
    files = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"], cwd=ROOT,
                           stdout=subprocess.PIPE, text=True, check=True).stdout.split()
    for name in files:
        if (ROOT / name).is_file():
            (src / name).parent.mkdir(parents=True, exist_ok=True)
            (src / name).write_bytes((ROOT / name).read_bytes())
    return tmp_path / "ws"


def _colcon(ws: Path, *args, env=None, timeout=120) -> subprocess.CompletedProcess:
    colcon = Path(sys.prefix) / "bin" / "colcon"
    env = dict(os.environ if env is None else env, COLCON_HOME=str(ws / ".colcon_home"))  # no user defaults
    return subprocess.run([str(colcon), *args], cwd=ws, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=timeout, env=env)


def _listed(ws: Path, *args) -> set:
    out = _colcon(ws, "list", *args)
    assert out.returncode == 0, out.stdout[-2000:]
    return {tuple(line.split("\t")[::2]) for line in out.stdout.splitlines()}


BOTH = {("gacc_ros", "(ros.ament_python)"), ("gacc_msgs", "(ros.ament_cmake)")}


def test_colcon_list_finds_both_packages_in_a_workspace(tmp_path):
    """Real colcon (colcon-common-extensions from PyPI) crawling ws/src."""
    ws = _workspace(tmp_path)
    # colcon stops descending at the repository's own package.xml: without the defaults file
    # only gacc_ros is found (the reason the file exists)
    assert _listed(ws) == {("gacc_ros", "(ros.ament_python)")}
    (ws / "colcon_defaults.yaml").symlink_to("src/gacc_ros/workspace/colcon_defaults.yaml")
    assert _listed(ws) == BOTH  # a plain `colcon list`, as a user runs it
    assert _listed(ws, "--base-paths", "src", "src/gacc_ros/msg_defs") == BOTH  # the same by hand
    assert "tf2_msgs" not in {name for name, _ in _listed(ws)}  # the fallback stays out (COLCON_IGNORE)


def test_colcon_build_builds_both_and_world_node_runs(tmp_path, ros_workspace):
    """A plain `colcon build` in the workspace: gacc_msgs (ament_cmake, rosidl) and gacc_ros
    (ament_python); then the built lib/gacc_ros/world_node, with gacc_msgs from the colcon
    install, runs one free-running epoch and exits 0."""
    ws = _workspace(tmp_path)
    (ws / "colcon_defaults.yaml").symlink_to("src/gacc_ros/workspace/colcon_defaults.yaml")
    venv = Path(sys.prefix)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "CMAKE_PREFIX_PATH", "COLCON_PREFIX_PATH")}
    # what the ROS wheels need in place of /opt/ros/<distro>/setup.sh: the underlay is .venv,
    # plus make setup's install/ for tf2_msgs (no wheel; msg_defs/fallback)
    env["AMENT_PREFIX_PATH"] = f"{ros_workspace}:{venv}"
    env["CMAKE_PREFIX_PATH"] = f"{ros_workspace}:{venv}"
    env["PATH"] = f"{venv / 'bin'}:{env.get('PATH', '')}"
    out = _colcon(ws, "build", "--cmake-args", f"-DPython3_EXECUTABLE={venv / 'bin' / 'python'}",
                  "-DBUILD_TESTING=OFF", env=env, timeout=1800)
    assert out.returncode == 0, out.stdout[-4000:]
    # colcon-core's console_start_end handler prints one "Finished <<< pkg" per package built
    # (the "Summary:" line needs colcon-output, which the pinned colcon set leaves out)
    for pkg in ("gacc_msgs", "gacc_ros"):
        assert f"Finished <<< {pkg}" in out.stdout, out.stdout[-2000:]
    assert "Failed <<<" not in out.stdout and "Aborted" not in out.stdout, out.stdout[-2000:]
    install = ws / "install"
    assert (install / "gacc_msgs" / "share" / "gacc_msgs" / "msg" / "WorldState.msg").is_file()
    site = install / "gacc_msgs" / "lib" / PY / "site-packages"
    assert (site / "gacc_msgs" / "msg" / "_world_state.py").is_file()
    exe = install / "gacc_ros" / "lib" / "gacc_ros" / "world_node"
    assert exe.is_file() and os.access(exe, os.X_OK)
    # run the built executable against the built interfaces (install/gacc_msgs first in every path)
    run_env = dict(env, AMENT_PREFIX_PATH=f"{install / 'gacc_ros'}:{install / 'gacc_msgs'}:{env['AMENT_PREFIX_PATH']}",
                   # the underlay's libraries after the built ones, as a ROS setup.sh keeps
                   # /opt/ros/<distro>/lib: the ROS wheels' bootstrapper adds .venv/lib and the
                   # wheels' *.libs folders once per process tree (it marks the environment
                   # done), so the child keeps this process's LD_LIBRARY_PATH behind them
                   LD_LIBRARY_PATH=f"{install / 'gacc_msgs' / 'lib'}:{ros_workspace / 'lib'}:"
                                   f"{os.environ.get('LD_LIBRARY_PATH', '')}",
                   PYTHONPATH=f"{install / 'gacc_ros' / 'lib' / PY / 'site-packages'}:{site}:"
                              f"{ros_workspace / 'lib' / PY / 'site-packages'}")
    code = ("import gacc_msgs.msg, gacc_ros, sys; print(gacc_msgs.msg.__file__); print(gacc_ros.__file__)")
    where = subprocess.run([sys.executable, "-c", code], env=run_env, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, timeout=120)
    assert where.returncode == 0, where.stdout[-2000:]
    msgs_file, gacc_file = where.stdout.split()[-2:]
    assert msgs_file.startswith(str(install / "gacc_msgs")), msgs_file
    params = tmp_path / "world.yaml"
    params.write_text("world_node:\n  ros__parameters:\n    env: '1'\n    robots: 3\n    iterations: 5\n"
                      "    autostart: true\n    exit_when_done: true\n    mode: free\n    rate_hz: 100.0\n"
                      "    start_timeout: 0.0\n")
    run = subprocess.run([str(exe), "--ros-args", "--params-file", str(params)], env=ros_env(base=run_env),
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-3000:]
    assert "epoch 0 of seed 0 done" in run.stdout, run.stdout[-3000:]


def colcon_style_install(prefix: Path, work: Path) -> subprocess.CompletedProcess:
    """What colcon's ament_python build runs for a package (without --symlink-install)."""
    work.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "setup.py", "egg_info", "--egg-base", str(work),
           "build", "--build-base", str(work / "build"),
           "install", "--prefix", str(prefix), "--record", str(work / "install.log"),
           "--single-version-externally-managed"]
    return subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def test_colcon_style_install_puts_executables_where_ros2_run_looks(tmp_path, monkeypatch):
    prefix = tmp_path / "install" / "gacc_ros"
    out = colcon_style_install(prefix, tmp_path / "build")
    assert out.returncode == 0, out.stdout[-3000:]

    from ament_index_python.packages import get_package_prefix, get_package_share_directory

    monkeypatch.setenv("AMENT_PREFIX_PATH", str(prefix))
    assert Path(get_package_prefix("gacc_ros")) == prefix
    share = Path(get_package_share_directory("gacc_ros"))
    assert (share / "package.xml").read_text() == (ROOT / "package.xml").read_text()
    for config in (ROOT / "config").glob("*.yaml"):
        assert (share / "config" / config.name).is_file()
    for name in sorted(EXECUTABLES):  # `ros2 run gacc_ros <name>` runs <prefix>/lib/gacc_ros/<name>
        exe = prefix / "lib" / "gacc_ros" / name
        assert exe.is_file() and os.access(exe, os.X_OK), exe
    assert not (prefix / "bin" / "gacc").exists()
    site = prefix / "lib" / PY / "site-packages"
    assert (site / "gacc_ros" / "rosenv.py").is_file()

    env = dict(os.environ, PYTHONPATH=str(site), AMENT_PREFIX_PATH=str(prefix))
    run = subprocess.run([str(prefix / "lib" / "gacc_ros" / "gacc"), "--version"], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    assert run.returncode == 0, run.stdout[-3000:]
    assert run.stdout.strip() == f"gacc_ros {gacc_ros.__version__}"


def test_the_launch_file_shuts_the_graph_down_when_any_process_exits():
    """launch and launch_ros have no wheels here, so the launch file is read, not run: in the
    loop that makes a Node per section of the params file, every Node gets an OnProcessExit ->
    Shutdown handler, under no condition (world, controllers and manager alike)."""
    import ast

    tree = ast.parse((ROOT / "launch" / "gacc_graph.launch.py").read_text())
    (loop,) = [n for n in ast.walk(tree) if isinstance(n, ast.For) and "processes" in ast.unparse(n.iter)]
    called = lambda stmt, name: isinstance(stmt, ast.Expr) and name in ast.unparse(stmt)  # noqa: E731
    assert any(called(stmt, "Node(") or "Node(" in ast.unparse(stmt) for stmt in loop.body)
    handlers = [stmt for stmt in loop.body if called(stmt, "RegisterEventHandler(")]
    assert len(handlers) == 1, ast.unparse(loop)
    text = ast.unparse(handlers[0])
    assert "OnProcessExit(target_action=node" in text and "Shutdown(" in text, text
    args = {ast.literal_eval(c.args[0]) for c in ast.walk(tree) if isinstance(c, ast.Call)
            and ast.unparse(c.func) == "DeclareLaunchArgument"}
    assert args == {"params_file", "namespace", "use_sim_time"}


def test_the_docs_tell_colcon_users_how_to_run_gacc():
    """Under colcon the `gacc` command is in lib/gacc_ros, off PATH (the test above): the pages a
    ROS user reads first say `ros2 run gacc_ros gacc`."""
    for page in ("README.md", "docs/graph.md"):
        assert "ros2 run gacc_ros gacc " in (ROOT / page).read_text(), page


def test_make_setup_lays_out_install_like_colcon(ros_workspace):
    from ament_index_python.packages import get_package_share_directory

    assert Path(get_package_share_directory("gacc_ros")) == ros_workspace / "share" / "gacc_ros"
    assert Path(get_package_share_directory("gacc_msgs")) == ros_workspace / "share" / "gacc_msgs"
    for name in sorted(EXECUTABLES):
        exe = ros_workspace / "lib" / "gacc_ros" / name
        assert exe.is_file() and os.access(exe, os.X_OK), exe
    text = (ros_workspace / "setup.sh").read_text()
    for var in ("PATH", "AMENT_PREFIX_PATH", "LD_LIBRARY_PATH", "PYTHONPATH"):
        assert f"_gacc_prepend {var} " in text


def test_setup_sh_puts_the_workspace_in_place(ros_workspace):
    env = {k: v for k, v in os.environ.items()
           if k not in ("AMENT_PREFIX_PATH", "PYTHONPATH", "LD_LIBRARY_PATH", "ROS_AUTOMATIC_DISCOVERY_RANGE")}
    env["PATH"] = "/usr/bin:/bin"
    script = (f". {ros_workspace}/setup.sh && . {ros_workspace}/setup.sh && "
              "python -c 'import os, gacc_msgs.msg, gacc_ros; "
              "print(os.environ[\"AMENT_PREFIX_PATH\"]); print(os.environ[\"ROS_AUTOMATIC_DISCOVERY_RANGE\"])'")
    out = subprocess.run(["sh", "-c", script], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stdout[-2000:]
    ament, discovery = out.stdout.split()[-2:]
    assert ament.split(":")[0] == str(ros_workspace)
    assert len(ament.split(":")) == len(set(ament.split(":")))  # sourcing twice adds nothing
    assert discovery == "LOCALHOST"


def test_ros_env_for_subprocesses(ros_workspace):
    env = ros_env(domain_id=42, base={"PATH": "/usr/bin"})
    assert env["ROS_DOMAIN_ID"] == "42"
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"  # none exported: this machine only
    exported = ros_env(domain_id=42, base={"PATH": "/usr/bin", "ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"})
    assert exported["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"  # what the user exported wins
    assert env["LD_LIBRARY_PATH"].split(":")[0] == str(ros_workspace / "lib")
    assert env["AMENT_PREFIX_PATH"].split(":")[0] == str(ros_workspace)
    assert env["PYTHONPATH"].split(":")[0] == str(ros_workspace / "lib" / PY / "site-packages")
    assert env["PATH"].endswith(":/usr/bin")
    keep = ros_env(base={"ROS_DOMAIN_ID": "9", "ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}, localhost=False)
    assert keep["ROS_DOMAIN_ID"] == "9" and keep["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"
    with pytest.raises(ValueError):
        ros_env(domain_id=233)


def load_setup_script():
    spec = importlib.util.spec_from_file_location("setup_workspace", ROOT / "scripts" / "setup_workspace.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_setup_stops_with_one_line_when_cmake_is_missing(tmp_path):
    tools = tmp_path / "bin"
    tools.mkdir()
    for tool in ("cc", "c++", "make", "sh"):  # everything setup checks for, except cmake
        found = subprocess.run(["sh", "-c", f"command -v {tool}"], stdout=subprocess.PIPE, text=True).stdout.strip()
        (tools / tool).symlink_to(found)
    out = subprocess.run([sys.executable, str(ROOT / "scripts" / "setup_workspace.py")],
                         env=dict(os.environ, PATH=str(tools)), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, timeout=60)
    assert out.returncode == 2
    assert out.stderr.strip().splitlines() == [out.stderr.strip()]
    assert out.stderr.startswith("setup: error: cmake not found")


def test_setup_stops_with_one_line_when_the_registry_is_unreachable(tmp_path, monkeypatch):
    setup = load_setup_script()
    for var, value in (("PIP_CONFIG_FILE", os.devnull), ("PIP_INDEX_URL", "http://127.0.0.1:9/simple"),
                       ("PIP_EXTRA_INDEX_URL", ""), ("PIP_FIND_LINKS", ""), ("PIP_NO_INDEX", "")):
        monkeypatch.setenv(var, value)
    with pytest.raises(setup.SetupError, match="cannot download ros-kilted-std-msgs==5.5.1 from the package registry"):
        setup.fill_wheelhouse(tmp_path, [("ros-kilted-std-msgs", "5.5.1")], Path(sys.prefix) / "bin" / "pip")
    assert list(tmp_path.iterdir()) == []


def _viewer_topics() -> dict[str, set[str]]:
    """The topics the shipped RViz config and Foxglove layout name."""
    import json

    import yaml

    rviz, found = yaml.safe_load((ROOT / "config" / "gacc_ros.rviz").read_text()), set()

    def walk(node):
        if isinstance(node, dict):
            if isinstance(node.get("Topic"), dict):
                found.add(node["Topic"]["Value"])
            for value in node.values():
                walk(value)
        elif isinstance(node, list):
            for value in node:
                walk(value)

    walk(rviz)
    layout = json.loads((ROOT / "config" / "foxglove_layout.json").read_text())
    fox = set()
    for panel in layout["configById"].values():
        fox |= set(panel.get("topics", {}))
        fox |= {p["value"].split(".")[0] for p in panel.get("paths", [])}
        if "topicPath" in panel:
            fox.add(panel["topicPath"].split(".")[0])
    assert rviz["Visualization Manager"]["Global Options"]["Fixed Frame"] == "world"
    assert layout["configById"]["3D!arena"]["followTf"] == "world"
    return {"rviz": found, "foxglove": fox}


def test_rviz_config_and_foxglove_layout_name_topics_that_exist(tmp_path):
    """Each topic they show is one the nodes publish (gacc_ros.interface.topics / tf), and both
    files are installed into share/gacc_ros/config."""
    from gacc_ros.interface import tf, topics

    published = set(topics.TYPES) | {tf.TF} | {topics.sensors_topic(0)}
    shown = _viewer_topics()
    assert shown["rviz"] == {topics.MARKERS}
    assert {topics.MARKERS, tf.TF, topics.STATE, topics.SUMMARY, topics.LIFETIME} <= shown["foxglove"]
    assert shown["foxglove"] <= published, shown["foxglove"] - published
    prefix = tmp_path / "install" / "gacc_ros"
    out = colcon_style_install(prefix, tmp_path / "build")
    assert out.returncode == 0, out.stdout[-3000:]
    for name in ("gacc_ros.rviz", "foxglove_layout.json"):
        installed = prefix / "share" / "gacc_ros" / "config" / name
        assert installed.read_bytes() == (ROOT / "config" / name).read_bytes()
