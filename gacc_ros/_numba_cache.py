"""Numba's on-disk cache, keyed by the compiled sources, shared by every clone on a machine.

numba invalidates a cached function when its own file changes, not when a constant it imports
from another module (the array layout, say) does; a stale cache would then compute with old
field indices. So the cache lives in a folder named after a hash of every source file of the
compiled layers: any change starts a fresh cache.

numba files each function's cache under a hash of its source file's absolute path, so a second
clone of the same sources would compile everything again. PackageLocator (named to numba by
NUMBA_CACHE_LOCATOR_CLASSES) files them under their path inside gacc_ros instead; numba's own
check that a cached function is fresh (a hash of its file's content, and of its bytecode) is
kept. Compiling takes a minute or more, so the first evaluation that compiles says so first
(`compiling`).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import os
import sys
import time
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
_COMPILED = ("core", "world", "control", "task")  # core: the layout constants compiled in
_FILES = ("jit.py",)  # how they are compiled
# numba's own locators (names it resolves itself), for functions outside gacc_ros
_NUMBA_LOCATORS = ("UserProvidedCacheLocator", "InTreeCacheLocator", "UserWideCacheLocator",
                   "IPythonCacheLocator", "ZipCacheLocator")
_MARK = ".gacc-compiled-{}.json"  # in the cache folder once a first evaluation has compiled
GUESS_S = 40  # a cold compile of the batch world on two idle cores (37 s measured), when none was timed here


def configure() -> None:
    if "NUMBA_CACHE_DIR" in os.environ:
        return
    digest = hashlib.sha256()
    paths = [p for folder in _COMPILED for p in sorted((_PACKAGE / folder).glob("*.py"))]
    for path in paths + [_PACKAGE / f for f in _FILES]:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    digest.update(os.environ.get("GACC_PLAIN_NJIT", "").encode())  # the plain kernels are other machine code
    os.environ["NUMBA_CACHE_DIR"] = str(_root() / digest.hexdigest()[:16])
    os.environ.setdefault("NUMBA_CACHE_LOCATOR_CLASSES", ",".join((f"{__name__}.PackageLocator",) + _NUMBA_LOCATORS))


def _root() -> Path:
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "gacc_ros" / "numba"


class PackageLocator:
    """A numba cache locator (numba.core.caching._CacheLocator's interface) for gacc_ros's own
    functions: NUMBA_CACHE_DIR/<folder inside gacc_ros>, whatever the clone's path."""

    def __init__(self, py_func, py_file: str, inside: Path):
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        self._cache_path = os.path.join(os.environ["NUMBA_CACHE_DIR"], *inside.parent.parts)

    @classmethod
    def from_function(cls, py_func, py_file):
        if not os.environ.get("NUMBA_CACHE_DIR"):
            return None
        try:
            inside = Path(py_file).resolve().relative_to(_PACKAGE)
        except (ValueError, OSError):
            return None  # not ours: numba's next locator
        self = cls(py_func, py_file, inside)
        try:
            self.ensure_cache_path()
        except OSError:
            return None
        return self

    def ensure_cache_path(self) -> None:
        import tempfile

        os.makedirs(self._cache_path, exist_ok=True)
        tempfile.TemporaryFile(dir=self._cache_path).close()

    def get_cache_path(self) -> str:
        return self._cache_path

    def get_source_stamp(self) -> str:
        """The file's content hash (not its path or mtime)."""
        return _content_hash(self._py_file)

    def get_disambiguator(self) -> str:
        return str(self._lineno)


@functools.lru_cache(maxsize=None)
def _content_hash(path: str) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _marks(what: str) -> list[Path]:
    return sorted(_root().glob(f"*/{_MARK.format(what)}"), key=lambda p: p.stat().st_mtime)


def compiled(what: str) -> bool:
    """Has this cache compiled `what` already (a first evaluation finished)?"""
    folder = os.environ.get("NUMBA_CACHE_DIR")
    return bool(folder) and (Path(folder) / _MARK.format(what)).exists()


@contextlib.contextmanager
def compiling(what: str, label: str):
    """Around the first evaluation of `what` in a process: if this cache has not compiled it
    yet, say so on stderr (with the last cold compile this machine timed), and time it."""
    folder = os.environ.get("NUMBA_CACHE_DIR")
    if not folder or compiled(what):
        yield
        return
    mark = Path(folder) / _MARK.format(what)
    timed = []
    for path in reversed(_marks(what)):
        with contextlib.suppress(OSError, ValueError, KeyError, TypeError):
            timed.append(float(json.loads(path.read_text())["seconds"]))
            break
    guess = (f"took {timed[0]:.0f} s last time on this machine" if timed
             else f"about {GUESS_S} s on two idle cores, minutes under load")
    print(f"gacc: compiling {label} (numba; once per machine and source version: {guess}); "
          f"cached in {folder}", file=sys.stderr, flush=True)
    t0 = time.monotonic()
    yield
    seconds = time.monotonic() - t0
    with contextlib.suppress(OSError):
        mark.write_text(json.dumps({"seconds": round(seconds, 1)}) + "\n")
    print(f"gacc: compiled {label} and ran the first evaluation in {seconds:.0f} s", file=sys.stderr, flush=True)
