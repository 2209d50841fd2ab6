"""Keeping a recording process's freed memory for its next lifetime (glibc's malloc).

A recorded lifetime's buffers (its encoded batches and its chunk: about 16 MB for 20 robots
x 400 iterations) are freed at its end. glibc hands the top of its heap back to the OS once
more than M_TRIM_THRESHOLD is free there, and maps blocks above M_MMAP_THRESHOLD afresh, so
the next lifetime page-faults all of it in again: a third of the recorder's time
(benchmarks/bench_bag.py). Fixed thresholds keep that memory in the process; another C
library (musl, macOS) is left as it is.
"""

from __future__ import annotations

import ctypes
import sys

M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # glibc's malloc.h
TRIM_AT = 64 << 20  # free bytes at the heap's top that glibc keeps: a few lifetimes' worth
MMAP_AT = 32 << 20  # the largest threshold glibc accepts on 64-bit (HEAP_MAX_SIZE / 2)
_kept: bool | None = None


def keep_freed_memory() -> bool:
    """Set both thresholds once per process; True where the C library is glibc and took them."""
    global _kept
    if _kept is None:
        _kept = False
        if sys.platform.startswith("linux"):
            try:
                libc = ctypes.CDLL(None)
                libc.gnu_get_libc_version  # glibc only
                _kept = bool(libc.mallopt(M_MMAP_THRESHOLD, MMAP_AT)) and bool(libc.mallopt(M_TRIM_THRESHOLD, TRIM_AT))
            except (OSError, AttributeError):
                pass
    return _kept
