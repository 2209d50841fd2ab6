"""Atomic file writes: a killed process leaves either the old file or the new one, whole.

The temp file is `.NAME.<random>.tmp` beside the target; a kill can leave one behind, so
`remove_stale_temps` clears them when a run (re)starts in that folder. The file gets the mode
a plain open() would give it (0666 less the umask), not mkstemp's 0600.

An OS fault while writing (a full disk, a file-size limit, a read-only or forbidden folder) is
a WriteError naming the target file; the temp file is removed and the target keeps what it
held, so a later resume never reads half a file. `writing(path)` gives the same one-line
error for files written in place (an appended log, a bag).
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import tempfile
from pathlib import Path
from typing import Callable, IO, Iterator

from gacc_ros.errors import WriteError

_TEMP = re.compile(r"^\..+\.[A-Za-z0-9_]{8}\.tmp$")  # mkstemp's 8 random characters


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_atomic(path: str | os.PathLike, content: str | bytes | Callable[[IO], None]) -> Path:
    """Write text, bytes, or whatever `content(fh)` writes to a binary file handle, to a temp
    file beside `path`, fsync it, then rename it over `path`."""
    path = Path(path)
    with writing(path):
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as fh:
            if callable(content):
                content(fh)
            else:
                fh.write(content.encode() if isinstance(content, str) else content)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, OSError) and exc.errno in FAULTS:
            raise write_error(path, exc) from None
        raise
    return path


# what the OS says when it will not take a file: no space, a size limit, a quota, read-only, no permission
FAULTS = frozenset({errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM})


def write_error(path, exc: OSError) -> WriteError:
    """The one-line error of an OS fault `exc` while writing `path`."""
    name = {errno.ENOSPC: "ENOSPC", errno.EFBIG: "EFBIG", errno.EDQUOT: "EDQUOT", errno.EROFS: "EROFS",
            errno.EACCES: "EACCES", errno.EPERM: "EPERM"}.get(exc.errno, str(exc.errno))
    return WriteError(f"{path}: cannot write: {exc.strerror} ({name})")


@contextlib.contextmanager
def writing(path) -> Iterator[None]:
    """Turn an OS fault (FAULTS) raised inside the block into a WriteError naming `path`."""
    try:
        yield
    except OSError as exc:
        if exc.errno not in FAULTS:
            raise
        raise write_error(path, exc) from None


def remove_stale_temps(folder: str | os.PathLike) -> list[Path]:
    """Delete the temp files killed write_atomic calls left in `folder`; returns them."""
    removed = []
    for p in Path(folder).glob(".*.tmp"):
        if _TEMP.match(p.name) and p.is_file():
            p.unlink(missing_ok=True)
            removed.append(p)
    return removed
