"""Input files and output paths: checked before any work starts, so a refusal changes nothing.

Inputs must be regular files (a FIFO or /dev/zero would block or never end) of bounded size,
text inputs strict UTF-8 without NUL bytes. An output directory must be creatable: its nearest
existing ancestor is a directory we can create files in (probed with a temp file that is
removed at once); an output file goes into a directory that exists already. Neither is a
directory where a file belongs, or the reverse.
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from pathlib import Path

from gacc_ros.errors import ConfigError, GaccError

MAX_TEXT_BYTES = 64 << 20  # YAML, JSON and CSV inputs; a 1000-robot team file is about 3 MB


def read_bytes(path, what: str = "file", max_bytes: int = MAX_TEXT_BYTES, error=ConfigError) -> bytes:
    """The bytes of a regular file of at most max_bytes; one-line `error` otherwise."""
    path = Path(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise error(f"{path}: no such {what}") from None
    except OSError as exc:
        raise error(f"{path}: cannot read {what} ({exc.strerror})") from None
    if stat.S_ISDIR(st.st_mode):
        raise error(f"{path}: is a directory, not a {what}")
    if not stat.S_ISREG(st.st_mode):
        raise error(f"{path}: is not a regular file (a device, FIFO or socket); expected a {what}")
    if st.st_size > max_bytes:
        raise error(f"{path}: {what} is {st.st_size} bytes, more than the limit of {max_bytes}")
    try:
        with open(path, "rb") as fh:
            data = fh.read(max_bytes + 1)
    except OSError as exc:
        raise error(f"{path}: cannot read {what} ({exc.strerror})") from None
    if len(data) > max_bytes:
        raise error(f"{path}: {what} grew past the limit of {max_bytes} bytes while being read")
    return data


def read_text(path, what: str = "file", max_bytes: int = MAX_TEXT_BYTES, error=ConfigError) -> str:
    """A regular file's text: strict UTF-8 (a BOM is allowed), no NUL bytes."""
    data = read_bytes(path, what, max_bytes, error)
    if b"\x00" in data:
        raise error(f"{Path(path)}: {what} holds NUL bytes (binary data, not text)")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise error(f"{Path(path)}: {what} is not UTF-8 text (bad byte at offset {exc.start})") from None


def _creatable_dir(path: Path, flag: str, shown: Path) -> None:
    """path (a directory, existing or not) can be created and written into; messages name shown."""
    probe = path
    while not probe.exists():
        if probe.is_symlink():
            raise GaccError(f"{flag} {shown}: {probe} is {_broken_link(probe)}")
        if probe.parent == probe:
            break
        probe = probe.parent
    if not probe.is_dir():
        raise GaccError(f"{flag} {shown}: {probe} is {'a file' if probe.is_file() else 'not a directory'}, "
                        "not a directory")
    try:
        with tempfile.TemporaryFile(dir=probe, prefix=".gacc-probe-"):
            pass
    except OSError as exc:
        raise GaccError(f"{flag} {shown}: cannot create files in {probe} ({exc.strerror})") from None


def _broken_link(path: Path) -> str:
    """What a symbolic link that leads nowhere is: a loop (ELOOP) or dangling."""
    try:
        os.stat(path)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            return "a loop of symbolic links (it never reaches a file or folder)"
    return "a dangling symbolic link"


def check_out_dir(path, flag: str = "--out") -> Path:
    """An output directory: absent (created later) or an existing, writable directory."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise GaccError(f"{flag} {path}: is a file, not a directory")
    _creatable_dir(path, flag, path)
    return path


def check_out_file(path, flag: str = "--out", suffixes: tuple[str, ...] = ()) -> Path:
    """An output file: not a directory, the right suffix, in a writable directory; a missing
    directory is created when the file is written, as a missing --out DIR is (one rule)."""
    path = Path(path)
    if path.is_dir():
        raise GaccError(f"{flag} {path}: is a directory, not a file")
    if path.is_symlink() and not path.exists() and "loop" in _broken_link(path):
        raise GaccError(f"{flag} {path}: is {_broken_link(path)}")  # a dangling one is replaced by the file
    if suffixes and path.suffix.lower() not in suffixes:
        raise GaccError(f"{flag} {path}: must end in {' or '.join(suffixes)}")
    if path.exists() and not os.access(path, os.W_OK):
        raise GaccError(f"{flag} {path}: file is not writable")
    _creatable_dir(path.parent, flag, path)
    return path
