"""Single-pass numba helpers of :mod:`cgkit._validate` for large arrays.

``np.isfinite(a).all()`` builds a boolean temporary and reads it again, and an
index range takes a ``min`` and a ``max`` pass; these do each in one pass.
"""

from __future__ import annotations

import numpy as np

from ._numba import jit

#: Arrays smaller than this stay on the numpy path (no compile on first use for small inputs).
MIN_SIZE = 1 << 16


@jit
def count_nonfinite(flat):
    """Number of NaN or infinite values of a 1-D float64 array (``x - x`` is 0 only when finite)."""
    bad = 0
    for i in range(flat.shape[0]):
        x = flat[i]
        bad += (x - x) != 0.0
    return bad


@jit
def index_range(flat):
    """``(min, max)`` of a non-empty 1-D int64 array."""
    lo = flat[0]
    hi = flat[0]
    for i in range(flat.shape[0]):
        v = flat[i]
        lo = min(lo, v)
        hi = max(hi, v)
    return lo, hi


def all_finite(a: np.ndarray) -> bool:
    """True if the float array ``a`` holds no NaN or infinity."""
    if a.size >= MIN_SIZE and a.dtype == np.float64 and a.flags.c_contiguous:
        return count_nonfinite(a.reshape(-1)) == 0
    return bool(np.isfinite(a).all())


def int_range(a: np.ndarray) -> tuple[int, int]:
    """``(min, max)`` of a non-empty integer array."""
    if a.size >= MIN_SIZE and a.dtype == np.int64 and a.flags.c_contiguous:
        lo, hi = index_range(a.reshape(-1))
        return int(lo), int(hi)
    return int(a.min()), int(a.max())
