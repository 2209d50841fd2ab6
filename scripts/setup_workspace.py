"""`make setup`: the virtual environment, the interface package and gacc_ros, idempotently.

Run with the machine's Python 3.11 (stdlib only):  python3.11 scripts/setup_workspace.py

1. .venv with exactly requirements.lock (pip --no-deps, from a local wheel cache);
2. msg_defs/gacc_msgs built with plain CMake and installed into install/, and before it
   msg_defs/fallback/tf2_msgs where .venv has no tf2_msgs (no wheel of it exists);
3. gacc_ros installed editable into .venv;
4. install/setup.sh, which puts all of it in place when sourced, like colcon's, plus the
   colcon-like layout of gacc_ros in install/ (ament index marker, share/gacc_ros, the
   console scripts in lib/gacc_ros).

Each step keeps a stamp (a hash of its inputs); a step whose stamp matches is skipped, so a
second run does nothing and takes about a second.

Downloaded wheels and built interface trees are cached in $GACC_CACHE_DIR (default
~/.cache/gacc_ros), so another clone on the same machine sets up without the network and
without compiling. GACC_CACHE_DIR=none disables the cache.

Failures print one line, `setup: error: ...`, and exit 2.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VENV = ROOT / ".venv"
LOCK = ROOT / "requirements.lock"
MSG_SRC = ROOT / "msg_defs" / "gacc_msgs"
FALLBACK_SRC = ROOT / "msg_defs" / "fallback"  # interface packages the ROS wheels lack
BUILD = ROOT / "build"
INSTALL = ROOT / "install"
PY = f"python{sys.version_info.major}.{sys.version_info.minor}"
SCHEME = "3"  # bump to invalidate every stamp when this script changes what it produces

STAMP_VENV = VENV / ".gacc-venv.stamp"
STAMP_GACC_ROS = VENV / ".gacc-ros.stamp"
STAMP_INSTALL = INSTALL / ".gacc-install.stamp"


class SetupError(Exception):
    pass


def log(msg: str) -> None:
    print(f"setup: {msg}", flush=True)


def sha256(*parts: bytes | str) -> str:
    h = hashlib.sha256()
    for part in parts:
        h.update(part.encode() if isinstance(part, str) else part)
        h.update(b"\0")
    return h.hexdigest()[:24]


def tree_hash(root: Path) -> str:
    parts: list[bytes | str] = []
    for path in sorted(p for p in root.rglob("*") if p.is_file()):
        parts += [str(path.relative_to(root)), path.read_bytes()]
    return sha256(*parts)


def read(path: Path) -> str:
    try:
        return path.read_text().strip()
    except OSError:
        return ""


def canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def cache_dir() -> Path | None:
    value = os.environ.get("GACC_CACHE_DIR", "")
    if value.lower() in ("none", "off", "0"):
        return None
    if value:
        return Path(value)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "gacc_ros"


def run(cmd: list[str], what: str, logfile: Path | None = None, env: dict | None = None,
        cwd: Path | None = None) -> None:
    """Run cmd; on failure raise SetupError(what) after showing the tail of its output."""
    if logfile is not None:
        logfile.parent.mkdir(parents=True, exist_ok=True)
        with open(logfile, "w") as out:
            rc = subprocess.call(cmd, stdout=out, stderr=subprocess.STDOUT, env=env, cwd=cwd)
    else:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              env=env, cwd=cwd)
        rc = proc.returncode
    if rc != 0:
        if logfile is not None:
            tail = logfile.read_text(errors="replace").splitlines()[-15:]
            where = f" (full log: {logfile.relative_to(ROOT) if logfile.is_relative_to(ROOT) else logfile})"
        else:
            tail = proc.stdout.splitlines()[-15:]
            where = ""
        tail = [line for line in tail if "is ignored: it is neither a file nor a directory" not in line]
        sys.stderr.write("".join(f"    {line}\n" for line in tail))
        raise SetupError(f"{what} failed (exit {rc}){where}")


# -- preflight ------------------------------------------------------------------------

def preflight() -> None:
    if sys.version_info[:2] != (3, 11):
        raise SetupError(f"needs Python 3.11 (the ROS 2 wheels are cp311); this is {sys.version.split()[0]}"
                         " - run with PYTHON=python3.11")
    if shutil.which("cmake") is None:
        raise SetupError("cmake not found on PATH; install it (e.g. apt-get install cmake)")
    for tools, what in ((("cc", "gcc", "clang"), "C compiler"), (("c++", "g++", "clang++"), "C++ compiler")):
        if not any(shutil.which(t) for t in tools):
            raise SetupError(f"no {what} found on PATH ({', '.join(tools)}); install one "
                             "(e.g. apt-get install build-essential)")
    if shutil.which("make") is None:
        raise SetupError("make not found on PATH; install it (e.g. apt-get install make)")
    try:
        import venv  # noqa: F401
        import ensurepip  # noqa: F401
    except ImportError:
        raise SetupError(f"{PY} lacks venv/ensurepip; install it (e.g. apt-get install {PY}-venv)") from None


# -- 1. the virtual environment ---------------------------------------------------------

def lock_pins() -> list[tuple[str, str]]:
    pins = []
    for line in LOCK.read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        name, sep, version = line.partition("==")
        if not sep:
            raise SetupError(f"requirements.lock: '{line}' is not pinned with ==")
        pins.append((name.strip(), version.strip()))
    return pins


def wheel_key(filename: str) -> tuple[str, str] | None:
    if not filename.endswith(".whl"):
        return None
    parts = filename[:-4].split("-")
    if len(parts) < 5:
        return None
    return canonical(parts[0]), parts[1]


def fill_wheelhouse(wheels: Path, pins: list[tuple[str, str]], pip: Path) -> None:
    have = {wheel_key(p.name) for p in wheels.glob("*.whl")}
    missing = [f"{n}=={v}" for n, v in pins if (canonical(n), v) not in have]
    if not missing:
        return
    log(f"downloading {len(missing)} pinned packages into {wheels}")
    with tempfile.TemporaryDirectory() as tmp:
        # A quick probe first, so an unreachable registry gives one clear line, not retries.
        probe = subprocess.run(
            [str(pip), "download", "--no-deps", "--no-cache-dir", "--timeout", "15", "--retries", "0",
             "-d", tmp, missing[0]],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if probe.returncode != 0:
            lines = [l for l in probe.stdout.splitlines() if l.startswith("ERROR") or "Error" in l]
            why = lines[-1].strip() if lines else "no output"
            raise SetupError(f"cannot download {missing[0]} from the package registry "
                             f"(network down or index unreachable? pip said: {why})")
        reqs = Path(tmp) / "missing.txt"
        reqs.write_text("\n".join(missing) + "\n")
        # `pip wheel` downloads wheels as they are and builds the few sdists (empy) into wheels.
        run([str(pip), "wheel", "--no-deps", "-w", str(wheels), "-r", str(reqs)],
            "downloading the pinned packages (pip wheel)", logfile=BUILD / "logs" / "pip-wheel.log")
    have = {wheel_key(p.name) for p in wheels.glob("*.whl")}
    still = [f"{n}=={v}" for n, v in pins if (canonical(n), v) not in have]
    if still:
        raise SetupError(f"the package registry did not provide wheels for: {', '.join(still[:5])}")


def venv_python_ok() -> bool:
    py = VENV / "bin" / "python"
    if not py.exists():
        return False
    out = subprocess.run([str(py), "-c", "import sys; print(sys.version_info[:2] == (3, 11))"],
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    return out.returncode == 0 and out.stdout.strip() == "True"


def setup_venv() -> bool:
    key = sha256(SCHEME, LOCK.read_bytes(), sys.version)
    if read(STAMP_VENV) == key and venv_python_ok():
        return False
    t0 = time.monotonic()
    pins = lock_pins()
    if not venv_python_ok():
        if VENV.exists():
            log(".venv is not a working Python 3.11 environment; recreating it")
            shutil.rmtree(VENV)
        log("creating .venv")
        run([sys.executable, "-m", "venv", str(VENV)], "creating .venv (python -m venv)")
    pip = VENV / "bin" / "pip"
    cache = cache_dir()
    with contextlib.ExitStack() as stack:
        if cache is None:
            wheels = Path(stack.enter_context(tempfile.TemporaryDirectory()))
        else:
            wheels = cache / "wheels"
            wheels.mkdir(parents=True, exist_ok=True)
        fill_wheelhouse(wheels, pins, pip)
        log(f"installing requirements.lock into .venv ({len(pins)} packages)")
        run([str(pip), "install", "--no-deps", "--no-index", "--find-links", str(wheels), "--no-compile",
             "-r", str(LOCK)], "installing requirements.lock", logfile=BUILD / "logs" / "pip-install.log")
    check = subprocess.run([str(VENV / "bin" / "python"), "-c", "import rclpy, numpy, pymunk, catkin_pkg"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if check.returncode != 0:
        raise SetupError("the installed .venv cannot import rclpy/numpy/pymunk: "
                         + (check.stdout.strip().splitlines() or ["?"])[-1])
    extras = venv_extras(pins)
    if extras:
        log(f"note: .venv also has packages not in requirements.lock: {', '.join(extras)} "
            "(add them with scripts/freeze_lock.py, or fresh clones will lack them)")
    STAMP_VENV.write_text(key + "\n")
    STAMP_GACC_ROS.unlink(missing_ok=True)
    log(f".venv ready ({time.monotonic() - t0:.0f} s)")
    return True


def venv_extras(pins: list[tuple[str, str]]) -> list[str]:
    code = ("import importlib.metadata as m\n"
            "for d in m.distributions():\n"
            "    if d.read_text('RECORD') is not None: print(d.metadata['Name'])\n")
    out = subprocess.run([str(VENV / "bin" / "python"), "-c", code], stdout=subprocess.PIPE, text=True)
    locked = {canonical(n) for n, _ in pins} | {"gacc-ros"}
    return sorted({n for n in out.stdout.split() if canonical(n) not in locked})


# -- 2. the interface package -------------------------------------------------------------

def interface_sources() -> list[Path]:
    """The interface packages to build, in dependency order: the fallbacks .venv lacks, then gacc_msgs."""
    missing = [src for src in sorted(FALLBACK_SRC.iterdir()) if (src / "package.xml").is_file()
               and not (VENV / "share" / src.name / "package.xml").exists()] if FALLBACK_SRC.is_dir() else []
    return [*missing, MSG_SRC]


def msgs_key() -> str:
    shared = tree_hash(MSG_SRC / "cmake") if (MSG_SRC / "cmake").is_dir() else ""
    return sha256(SCHEME, *[src.name + tree_hash(src) for src in interface_sources()], shared, read(STAMP_VENV), PY)


def build_msgs(key: str) -> Path:
    """Return a directory holding the installed interface trees for key (built or cached)."""
    cache = cache_dir()
    cached = cache / "gacc_msgs" / key if cache is not None else None
    if cached is not None and (cached / "share" / "gacc_msgs" / "package.xml").exists():
        log(f"gacc_msgs: using the cached build {cached}")
        return cached
    stage = BUILD / "gacc_msgs-install"
    shutil.rmtree(stage, ignore_errors=True)
    for src in interface_sources():
        build_interface(src, stage)
    if cached is None:
        return stage
    try:
        tmp = cached.with_name(cached.name + f".tmp{os.getpid()}")
        shutil.copytree(stage, tmp, symlinks=True)
        os.replace(tmp, cached)
        prune(cached.parent, keep=6)
        return cached
    except OSError as exc:
        log(f"note: could not cache the gacc_msgs build ({exc}); continuing")
        return stage


def build_interface(src: Path, stage: Path) -> None:
    """Configure, build and install one interface package into stage (plain CMake)."""
    name = src.name
    t0 = time.monotonic()
    build = BUILD / name
    if read(build / ".source") != str(src):
        shutil.rmtree(build, ignore_errors=True)
    build.mkdir(parents=True, exist_ok=True)
    (build / ".source").write_text(str(src) + "\n")
    env = dict(os.environ)
    env["AMENT_PREFIX_PATH"] = f"{stage}{os.pathsep}{VENV}"  # a fallback built first is found there
    env["PATH"] = f"{VENV / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    for var in ("PYTHONPATH", "CMAKE_PREFIX_PATH", "COLCON_PREFIX_PATH"):
        env.pop(var, None)
    log(f"{name}: building with cmake (first time on a machine: about a minute)")
    jobs = str(os.cpu_count() or 2)

    def configure_and_build(unity: str) -> None:
        run(["cmake", "-S", str(src), "-B", str(build),
             f"-DCMAKE_PREFIX_PATH={stage};{VENV}", f"-DCMAKE_INSTALL_PREFIX={stage}",
             f"-DPython3_EXECUTABLE={VENV / 'bin' / 'python'}",
             "-DBUILD_TESTING=OFF", f"-DGACC_MSGS_UNITY_BUILD={unity}"],
            f"configuring {name} (cmake)", logfile=BUILD / "logs" / f"{name}-cmake.log", env=env)
        run(["cmake", "--build", str(build), "--parallel", jobs],
            f"building {name}", logfile=BUILD / "logs" / f"{name}-build.log", env=env)

    try:
        configure_and_build("ON")
    except SetupError:
        # The unity build only saves time; if some generated code does not combine, build plainly.
        log(f"{name}: the unity build failed; building file by file instead")
        configure_and_build("OFF")
    run(["cmake", "--install", str(build)],
        f"installing {name}", logfile=BUILD / "logs" / f"{name}-install.log", env=env)
    log(f"{name}: built ({time.monotonic() - t0:.0f} s)")


def prune(folder: Path, keep: int) -> None:
    entries = sorted((p for p in folder.iterdir() if p.is_dir()), key=lambda p: p.stat().st_mtime, reverse=True)
    for old in entries[keep:]:
        shutil.rmtree(old, ignore_errors=True)


# -- 3. gacc_ros, editable -----------------------------------------------------------------

def setup_gacc_ros() -> None:
    inputs = [ROOT / name for name in ("setup.py", "setup.cfg", "package.xml")]
    key = sha256(SCHEME, str(ROOT), read(STAMP_VENV), *[p.read_bytes() for p in inputs if p.exists()])
    if read(STAMP_GACC_ROS) == key:
        return
    log("installing gacc_ros editable into .venv")
    run([str(VENV / "bin" / "pip"), "install", "--no-deps", "--no-build-isolation", "--no-index",
         "-e", str(ROOT)], "pip install -e . (gacc_ros)", logfile=BUILD / "logs" / "pip-gacc_ros.log")
    STAMP_GACC_ROS.write_text(key + "\n")


def console_scripts() -> list[str]:
    """The console-script names setup.py declares, read from the editable install."""
    code = ("import importlib.metadata as m\n"
            "print('\\n'.join(e.name for e in m.distribution('gacc_ros').entry_points "
            "if e.group == 'console_scripts'))\n")
    out = subprocess.run([str(VENV / "bin" / "python"), "-c", code], stdout=subprocess.PIPE, text=True)
    if out.returncode != 0:
        raise SetupError("cannot read gacc_ros's console scripts from .venv")
    return sorted(out.stdout.split())


# -- 4. install/ ----------------------------------------------------------------------------

SETUP_SH = """\
# generated by scripts/setup_workspace.py (make setup); source it from sh, bash or zsh:
#   . {install}/setup.sh
# Puts the workspace in place like colcon's install/setup.sh: the .venv (rclpy and the
# ROS 2 wheels), the gacc_msgs interfaces and gacc_ros. DDS stays on this machine unless
# ROS_AUTOMATIC_DISCOVERY_RANGE was already set (a real robot network sets SUBNET).
_gacc_prepend() {{
  # _gacc_prepend VAR DIR: put DIR first in the path-list variable VAR, once.
  eval "_gacc_value=\\${{$1:-}}"
  case ":$_gacc_value:" in
    *":$2:"*) ;;
    *) if [ -n "$_gacc_value" ]; then eval "export $1=\\"$2:\\$$1\\""; else eval "export $1=\\"$2\\""; fi ;;
  esac
  unset _gacc_value
}}
_gacc_prepend PATH "{venv}/bin"
_gacc_prepend AMENT_PREFIX_PATH "{venv}"
_gacc_prepend AMENT_PREFIX_PATH "{install}"
_gacc_prepend CMAKE_PREFIX_PATH "{install}"
_gacc_prepend LD_LIBRARY_PATH "{install}/lib"
_gacc_prepend PYTHONPATH "{install}/lib/{py}/site-packages"
unset -f _gacc_prepend
export VIRTUAL_ENV="{venv}"
export GACC_ROS_WORKSPACE="{root}"
export ROS_AUTOMATIC_DISCOVERY_RANGE="${{ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}}"
"""


def setup_install(msgs: str) -> None:
    scripts = console_scripts()
    key = sha256(SCHEME, msgs, str(ROOT), *scripts)
    if read(STAMP_INSTALL) == key and (INSTALL / "setup.sh").exists():
        return
    tree = build_msgs(msgs)
    new = ROOT / f"install.new{os.getpid()}"
    shutil.rmtree(new, ignore_errors=True)
    shutil.copytree(tree, new, symlinks=True)
    # gacc_ros laid out as `colcon build --symlink-install` would: the ament index marker,
    # share/gacc_ros (package.xml, config, launch) and the executables in lib/gacc_ros.
    index = new / "share" / "ament_index" / "resource_index" / "packages"
    index.mkdir(parents=True, exist_ok=True)
    (index / "gacc_ros").symlink_to(ROOT / "resource" / "gacc_ros")
    share = new / "share" / "gacc_ros"
    share.mkdir(parents=True, exist_ok=True)
    for name in ("package.xml", "config", "launch"):
        if (ROOT / name).exists():
            (share / name).symlink_to(ROOT / name)
    libexec = new / "lib" / "gacc_ros"
    libexec.mkdir(parents=True, exist_ok=True)
    for name in scripts:
        (libexec / name).symlink_to(VENV / "bin" / name)
    (new / "setup.sh").write_text(SETUP_SH.format(install=INSTALL, venv=VENV, root=ROOT, py=PY))
    (new / "COLCON_IGNORE").write_text("")
    (new / ".gacc-install.stamp").write_text(key + "\n")
    # Swap in the new tree with two renames, so a test running meanwhile barely notices.
    old = ROOT / f"install.old{os.getpid()}"
    if INSTALL.exists():
        os.replace(INSTALL, old)
    os.replace(new, INSTALL)
    shutil.rmtree(old, ignore_errors=True)
    log("install/ ready: source install/setup.sh")


def main() -> int:
    t0 = time.monotonic()
    try:
        preflight()
        BUILD.mkdir(exist_ok=True)
        with open(BUILD / ".setup.lock", "w") as lockfile:
            fcntl.flock(lockfile, fcntl.LOCK_EX)  # one setup at a time in this tree
            setup_venv()
            setup_gacc_ros()
            setup_install(msgs_key())
    except SetupError as exc:
        print(f"setup: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("setup: interrupted", file=sys.stderr)
        return 130
    log(f"up to date ({time.monotonic() - t0:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
