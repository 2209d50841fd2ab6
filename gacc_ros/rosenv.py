"""Environment for starting ROS 2 subprocesses (pure Python; does not import rclpy).

    import subprocess, sys
    from gacc_ros.rosenv import ros_env
    proc = subprocess.Popen([sys.executable, "-m", "gacc_ros.nodes.world_node"],
                            env=ros_env(domain_id=42))

`ros_env()` returns a copy of os.environ with the workspace's install/ in place (what
sourcing install/setup.sh gives: PATH, AMENT_PREFIX_PATH, LD_LIBRARY_PATH, PYTHONPATH),
DDS discovery as the user exported it (ROS_AUTOMATIC_DISCOVERY_RANGE; LOCALHOST, this machine
only, where nothing is exported) and, when given, ROS_DOMAIN_ID. A child needs LD_LIBRARY_PATH set before it starts to load gacc_msgs,
which is why this is an environment for a new process, not something to apply in-process.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from pathlib import Path

#: ROS_DOMAIN_IDs that are safe with the default DDS port mapping on Linux.
DOMAIN_ID_RANGE = range(0, 102)


def workspace_install() -> Path | None:
    """The install/ folder `make setup` made for this checkout, or None (e.g. a colcon install).

    $GACC_ROS_WORKSPACE (exported by install/setup.sh) wins; else the checkout this module
    was imported from (editable install).
    """
    roots = [os.environ.get("GACC_ROS_WORKSPACE", ""), str(Path(__file__).resolve().parent.parent)]
    for root in roots:
        if root and (Path(root) / "install" / "setup.sh").is_file():
            return Path(root) / "install"
    return None


def domain_id(text: str, what: str = "ROS_DOMAIN_ID") -> int:
    """A domain id given as text (an exported ROS_DOMAIN_ID), checked: GaccError if it is none."""
    from gacc_ros.errors import ConfigError

    try:
        value = int(str(text).strip())
    except ValueError:
        value = None
    if value not in DOMAIN_ID_RANGE:
        raise ConfigError(f"{what}: {text!r} is not a domain id in 0..{DOMAIN_ID_RANGE.stop - 1}")
    return value


def default_domain_id(pid: int | None = None) -> int:
    """A domain id in 1..100 derived from a PID (this process's by default)."""
    return 1 + (os.getpid() if pid is None else pid) % 100


def _prepend(env: dict[str, str], var: str, *paths: Path | str) -> None:
    parts = [p for p in env.get(var, "").split(os.pathsep) if p]
    for path in reversed([str(p) for p in paths]):
        if path in parts:
            parts.remove(path)
        parts.insert(0, path)
    env[var] = os.pathsep.join(parts)


def ros_env(domain_id: int | None = None, *, base: Mapping[str, str] | None = None,
            localhost: bool = True, install: Path | str | None = None) -> dict[str, str]:
    """A new environment dict for a ROS 2 subprocess.

    domain_id: sets ROS_DOMAIN_ID (0..101); None keeps the one in `base`, if any.
    base: the environment to start from (default os.environ); it is not modified.
    localhost: ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST where base exports no range (an
        exported one, SUBNET for a robot network say, wins); False: leave it as base has it.
    install: the install/ prefix to put in place (default: workspace_install()).
    """
    env = dict(os.environ if base is None else base)
    prefix = Path(install) if install is not None else workspace_install()
    prefixes = [p for p in (prefix, Path(sys.prefix)) if p is not None]
    ament = [p for p in prefixes if (p / "share" / "ament_index").is_dir()]
    if ament:
        _prepend(env, "AMENT_PREFIX_PATH", *ament)
    _prepend(env, "PATH", Path(sys.prefix) / "bin")
    if prefix is not None:
        py = f"python{sys.version_info.major}.{sys.version_info.minor}"
        _prepend(env, "LD_LIBRARY_PATH", prefix / "lib")
        _prepend(env, "PYTHONPATH", prefix / "lib" / py / "site-packages")
        if (prefix / "setup.sh").is_file():
            env["GACC_ROS_WORKSPACE"] = str(prefix.parent)
    if localhost and not env.get("ROS_AUTOMATIC_DISCOVERY_RANGE"):
        env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    if domain_id is not None:
        domain_id = int(domain_id)
        if domain_id not in DOMAIN_ID_RANGE:
            raise ValueError(f"ROS_DOMAIN_ID must be in 0..{DOMAIN_ID_RANGE.stop - 1}, got {domain_id}")
        env["ROS_DOMAIN_ID"] = str(domain_id)
    return env


_PR_SET_PDEATHSIG = 1  # linux/prctl.h


def stopped_with_parent():
    """A preexec_fn for subprocess.Popen: the child gets SIGTERM when the process that started
    it dies, however it dies (Linux's PR_SET_PDEATHSIG), so that a supervisor killed with
    SIGKILL leaves no node running on its own. None (no preexec_fn) elsewhere."""
    if not sys.platform.startswith("linux"):
        return None
    import ctypes
    import signal

    prctl, parent = ctypes.CDLL(None, use_errno=True).prctl, os.getpid()  # looked up before the fork

    def arm() -> None:
        prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM))
        if os.getppid() != parent:  # the parent died before the request took effect
            os.kill(os.getpid(), signal.SIGTERM)

    return arm
