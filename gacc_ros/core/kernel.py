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
from llvmlite import ir
from numba.core import cgutils, types
from numba.extending import intrinsic


def kernel(fn):
    """numba.njit(cache=True) without reference counting (see the module docstring)."""
    return numba.njit(cache=True, _nrt=False)(fn)


def counted(fn):
    """numba.njit(cache=True) with reference counting even when a kernel calls it (numba
    otherwise compiles a callee as its caller is compiled): for a function that allocates."""
    return numba.njit(cache=True, _nrt=True)(fn)


def _libm_exp_address() -> int:
    """libm's exp, called directly by the kernels (issue 17).

    numba's math.exp calls its helper numba_exp, which calls glibc's compatibility wrapper
    exp@GLIBC_2.2.5, which calls __ieee754_exp and checks the result for errno. glibc still
    exports __ieee754_exp itself as __exp_finite (version GLIBC_2.15, for old binaries): the
    same function, so the same bits, at about 7 ns a call instead of 13. Where it is missing,
    libm's exp (a thinner wrapper than numba's path). Binding the symbol by name keeps the
    functions that call it cacheable (numba refuses to cache a ctypes pointer).
    tests/test_network_lanes.py checks that it gives math.exp's bits.
    """
    libm = ctypes.CDLL(ctypes.util.find_library("m"))
    address = None
    libc = ctypes.CDLL(ctypes.util.find_library("c"))
    if hasattr(libc, "dlvsym"):
        libc.dlvsym.restype = ctypes.c_void_p
        libc.dlvsym.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_char_p]
        address = libc.dlvsym(libm._handle, b"__exp_finite", b"GLIBC_2.15")
    if not address:
        address = ctypes.cast(libm.exp, ctypes.c_void_p).value
    return address


llvm.add_symbol("gacc_libm_exp", _libm_exp_address())


@intrinsic
def exp(typingctx, x):
    """exp(x) by the function _libm_exp_address finds, declared as LLVM's own exp is (no side
    effects), so that the optimiser treats its calls as it treats math.exp's."""
    if x != types.float64:
        return None

    def codegen(context, builder, signature, args):
        double = ir.DoubleType()
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(double, [double]), "gacc_libm_exp")
        fn.attributes.add("nounwind")
        fn.attributes.add("readnone")
        return builder.call(fn, args)

    return types.float64(x), codegen
