"""Numba's on-disk cache, keyed by the compiled sources.

numba invalidates a cached function when its own file changes, not when a constant it imports
from another module (the array layout, say) does; a stale cache would then compute with old
field indices. So the cache lives in a folder named after a hash of every source file of the
compiled layers: any change starts a fresh cache.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
_COMPILED = ("core", "world", "control", "task")  # core: the layout constants compiled in
_FILES = ("jit.py",)  # how they are compiled


def configure() -> None:
    if "NUMBA_CACHE_DIR" in os.environ:
        return
    digest = hashlib.sha256()
    paths = [p for folder in _COMPILED for p in sorted((_PACKAGE / folder).glob("*.py"))]
    for path in paths + [_PACKAGE / f for f in _FILES]:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    digest.update(os.environ.get("GACC_PLAIN_NJIT", "").encode())  # the plain kernels are other machine code
    root = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "gacc_ros" / "numba"
    os.environ["NUMBA_CACHE_DIR"] = str(root / digest.hexdigest()[:16])
