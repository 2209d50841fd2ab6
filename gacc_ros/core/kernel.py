"""How the per-iteration world and network kernels are compiled (issue 17).

numba counts references to every array a compiled function holds. Where an inlined helper
takes an array and uses it across a branch or a loop, its pruning pass leaves a pair of
NRT_incref/NRT_decref calls (each an atomic add) in the caller's loop: the sensing and the
actions paid about 25 such pairs a robot-step, half the batch world's time. The kernels below
only read and write arrays their callers own, so they are compiled without reference
counting. That changes no arithmetic (the same float operations in the same order, no
fastmath), only bookkeeping; a kernel cannot allocate an array (numba refuses to compile one
that does) and must not return or keep a view beyond its call.
"""

from __future__ import annotations

import ctypes
import ctypes.util

import numba
from llvmlite import binding as llvm
from numba.core import types


def kernel(fn):
    """numba.njit(cache=True) without reference counting (see the module docstring)."""
    return numba.njit(cache=True, _nrt=False)(fn)


def counted(fn):
    """numba.njit(cache=True) with reference counting even when a kernel calls it (numba
    otherwise compiles a callee as its caller is compiled): for a function that allocates."""
    return numba.njit(cache=True, _nrt=True)(fn)


def _libm_exp() -> types.ExternalFunction:
    """libm's exp, called directly by the kernels (issue 17).

    numba's math.exp calls its helper numba_exp, which calls the exp its helper library was
    linked against, glibc's compatibility wrapper exp@GLIBC_2.2.5, which calls the same
    __ieee754_exp that exp (exp@@GLIBC_2.29 and later) is: two extra calls and an error check
    that cost about 1.5 ns of 7 per call. Binding the symbol by name keeps the functions that
    call it cacheable (numba refuses to cache a ctypes pointer). tests/test_network_lanes.py
    checks that it gives math.exp's bits.
    """
    libm = ctypes.CDLL(ctypes.util.find_library("m"))
    llvm.add_symbol("gacc_libm_exp", ctypes.cast(libm.exp, ctypes.c_void_p).value)
    return types.ExternalFunction("gacc_libm_exp", types.float64(types.float64))


exp = _libm_exp()
