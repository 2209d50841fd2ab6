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

import numba


def kernel(fn):
    """numba.njit(cache=True) without reference counting (see the module docstring)."""
    return numba.njit(cache=True, _nrt=False)(fn)


def counted(fn):
    """numba.njit(cache=True) with reference counting even when a kernel calls it (numba
    otherwise compiles a callee as its caller is compiled): for a function that allocates."""
    return numba.njit(cache=True, _nrt=True)(fn)
