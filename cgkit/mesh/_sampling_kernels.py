"""Numba kernels for surface sampling (no validation here; see sampling.py)."""

from .._numba import jit


@jit
def greedy_independent_set_kernel(order, indptr, indices, blocked, accepted):
    """Dart throwing on a fixed candidate pool.

    Visits candidates in ``order`` and accepts each one that no earlier
    accepted candidate blocks; accepting blocks its neighbours in the CSR
    graph (``indptr``, ``indices``). ``blocked`` and ``accepted`` (C,) must be
    False on entry.
    """
    for i in range(order.shape[0]):
        p = order[i]
        if blocked[p]:
            continue
        accepted[p] = True
        for k in range(indptr[p], indptr[p + 1]):
            blocked[indices[k]] = True
