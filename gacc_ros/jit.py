"""How the per-iteration world and network kernels are compiled: numba, without reference
counting, calling libm's exp directly. Each trick is used only where a feature check finds
what it needs; otherwise (or with GACC_PLAIN_NJIT=1) a kernel is plain numba.njit, which gives
the same bits (tests/test_kernels.py compares the two).

numba counts references to every array a compiled function holds. Where an inlined helper
takes an array and uses it across a branch or a loop, its pruning pass leaves a pair of
NRT_incref/NRT_decref calls (each an atomic add) in the caller's loop: the sensing and the
actions paid about 25 such pairs a robot-step, half the batch world's time. The kernels
only read and write arrays their callers own, so they are compiled without reference
counting (numba's private `_nrt` option). That changes no arithmetic (the same float
operations in the same order, no fastmath), only bookkeeping; a kernel cannot allocate an
array (numba refuses to compile one that does) and must not return or keep a view beyond its
call.

Kernel 2 (world/versions.py) takes the logistic's exponential from `lane_exp`, a polynomial
with no call and no branch, so that a loop of them runs in SIMD lanes; `as_float` and `fdiv`
are the two LLVM instructions it needs that numba's own operators wrap.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import math
import os

import numba
import numpy as np

PLAIN = os.environ.get("GACC_PLAIN_NJIT", "") not in ("", "0")  # the fallback, forced (tests, debugging)


def _has_nrt_option() -> bool:
    """Whether this numba takes the private `_nrt` target option."""
    try:
        from numba.core.cpu import CPUTargetOptions
    except ImportError:
        return False
    return hasattr(CPUTargetOptions, "_nrt")


NRT_OPTION = not PLAIN and _has_nrt_option()


def kernel(fn):
    """numba.njit(cache=True) without reference counting (see the module docstring)."""
    return numba.njit(cache=True, _nrt=False)(fn) if NRT_OPTION else numba.njit(cache=True)(fn)


def counted(fn):
    """numba.njit(cache=True) with reference counting even when a kernel calls it (numba
    otherwise compiles a callee as its caller is compiled): for a function that allocates."""
    return numba.njit(cache=True, _nrt=True)(fn) if NRT_OPTION else numba.njit(cache=True)(fn)


def _libm_exp_address() -> int | None:
    """libm's exp, for the kernels to call directly; None where it cannot be found.

    numba's math.exp calls its helper numba_exp, which calls glibc's compatibility wrapper
    exp@GLIBC_2.2.5, which calls __ieee754_exp and checks the result for errno. glibc still
    exports __ieee754_exp itself as __exp_finite (version GLIBC_2.15, for old binaries): the
    same function, so the same bits, at about 7 ns a call instead of 13. Where it is missing,
    libm's exp (a thinner wrapper than numba's path). Binding the symbol by name keeps the
    functions that call it cacheable (numba refuses to cache a ctypes pointer).
    """
    name = ctypes.util.find_library("m")
    if name is None:
        return None
    try:
        libm = ctypes.CDLL(name)
        address = None
        libc_name = ctypes.util.find_library("c")
        libc = ctypes.CDLL(libc_name) if libc_name else None
        if libc is not None and hasattr(libc, "dlvsym"):
            libc.dlvsym.restype = ctypes.c_void_p
            libc.dlvsym.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_char_p]
            address = libc.dlvsym(libm._handle, b"__exp_finite", b"GLIBC_2.15")
        return address or ctypes.cast(libm.exp, ctypes.c_void_p).value
    except (OSError, AttributeError):
        return None


def _direct_exp():
    """The intrinsic that calls libm's exp by the address above, declared as LLVM's own exp is
    (no side effects), so that the optimiser treats its calls as it treats math.exp's; None
    where llvmlite cannot bind the symbol or libm's exp was not found."""
    try:
        from llvmlite import binding as llvm
        from llvmlite import ir
        from numba.core import cgutils, types
        from numba.extending import intrinsic
    except ImportError:
        return None
    address = _libm_exp_address()
    if address is None or not hasattr(llvm, "add_symbol"):
        return None
    llvm.add_symbol("gacc_libm_exp", address)

    @intrinsic
    def exp(typingctx, x):
        if x != types.float64:
            return None

        def codegen(context, builder, signature, args):
            double = ir.DoubleType()
            fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(double, [double]), "gacc_libm_exp")
            fn.attributes.add("nounwind")
            fn.attributes.add("readnone")
            return builder.call(fn, args)

        return types.float64(x), codegen

    return exp


@numba.njit(cache=True, inline="always")
def _math_exp(x):
    return math.exp(x)


DIRECT_EXP = None if PLAIN else _direct_exp()
exp = _math_exp if DIRECT_EXP is None else DIRECT_EXP  # exp(x) of a float64 in compiled code


def _bit_intrinsics():
    """LLVM's bitcast of an int64 to a float64 and its plain fdiv: numba guards every `/` with a
    zero check that raises, which keeps a loop of divisions out of SIMD lanes."""
    from llvmlite import ir
    from numba.core import types
    from numba.extending import intrinsic

    @intrinsic
    def as_float(typingctx, i):
        if not isinstance(i, types.Integer):
            return None
        return types.float64(types.int64), lambda context, builder, sig, args: builder.bitcast(args[0], ir.DoubleType())

    @intrinsic
    def fdiv(typingctx, a, b):
        if a != types.float64 or b != types.float64:
            return None
        return types.float64(types.float64, types.float64), lambda context, builder, sig, args: builder.fdiv(*args)

    return as_float, fdiv


as_float, fdiv = _bit_intrinsics()


def _copy_intrinsic():
    """memcpy of count bytes between two contiguous uint8 arrays, from src[src_at] to
    dst[dst_at], checking no bounds (its caller does): numba copies a slice byte by byte, about
    ten times slower. The bag writer lays its chunk records with it."""
    from numba.core import cgutils, types
    from numba.extending import intrinsic

    @intrinsic
    def copy_bytes(typingctx, dst, dst_at, src, src_at, count):
        if not all(isinstance(a, types.Array) and a.dtype == types.uint8 and a.layout == "C" and a.ndim == 1
                   for a in (dst, src)):
            return None

        def codegen(context, builder, signature, args):
            d, d_at, s, s_at, n = args
            to = builder.gep(context.make_array(signature.args[0])(context, builder, d).data, [d_at])
            frm = builder.gep(context.make_array(signature.args[2])(context, builder, s).data, [s_at])
            cgutils.raw_memcpy(builder, to, frm, n, 1)
            return context.get_dummy_value()

        return types.void(dst, dst_at, src, src_at, count), codegen

    return copy_bytes


copy_bytes = _copy_intrinsic()
_LOG2E = 1.4426950408889634
_LN2_HI, _LN2_LO = 6.93147180369123816490e-01, 1.90821492927058770002e-10  # ln 2 = HI + LO, HI with 32 bits
_TAYLOR = tuple(1.0 / math.factorial(k) for k in range(13, -1, -1))  # 1/13!, ..., 1/1!, 1/0!


@numba.njit(cache=True, inline="always")
def lane_exp(y):
    """exp(y) within an ulp of libm's for y in [-708, 709] (clamped there), with no call and no
    branch, so that a loop of them runs in SIMD lanes (kernel 2's logistic, world/versions.py):
    y = k ln 2 + r with |r| <= ln 2 / 2, e^r by its Taylor series to r^13 (the rest below
    1e-17 of it), times 2^k built from its bits."""
    y = min(max(y, -708.0), 709.0)
    k = np.floor(y * _LOG2E + 0.5)
    r = (y - k * _LN2_HI) - k * _LN2_LO
    p = 0.0
    for c in _TAYLOR:  # Horner's rule; a loop of constant length, unrolled by the compiler
        p = p * r + c
    return p * as_float((np.int64(k) + 1023) * 4503599627370496)  # 2^k: the exponent field k + 1023
