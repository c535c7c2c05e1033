"""Single-pass numba kernels for validating large arrays.

``np.isfinite(a).all()`` builds a boolean temporary and reads it again, and an
index range takes a ``min`` and a ``max`` pass; these do each in one pass.
:mod:`cgkit._validate` imports them lazily (only for large arrays), so that
importing the validators does not import numba; :mod:`cgkit.mesh._checks`
uses them directly.
"""

from __future__ import annotations

import numpy as np

from ._numba import jit

#: The float64 exponent bits: all set exactly for NaN and infinity.
EXPONENT_MASK = np.uint64(0x7FF0000000000000)


#: The same for float32 (its uint32 bit patterns).
EXPONENT_MASK32 = np.uint32(0x7F800000)


@jit
def all_finite_kernel(bits, mask=EXPONENT_MASK):
    """True when no float (given as its bit patterns: uint64 for float64, uint32 with
    ``mask=EXPONENT_MASK32`` for float32) is NaN or infinite.

    A float is NaN or infinite exactly when its exponent bits are all ones;
    the branch-free integer test vectorizes (an early-exit loop would not).
    """
    bad = 0
    for i in range(bits.shape[0]):
        bad |= (bits[i] & mask) == mask
    return bad == 0


@jit
def index_range_kernel(indices, out):
    """out[0], out[1] = min, max of a non-empty 1-D integer array, in one pass."""
    lo = indices[0]
    hi = indices[0]
    for i in range(indices.shape[0]):
        x = indices[i]
        lo = min(lo, x)
        hi = max(hi, x)
    out[0] = lo
    out[1] = hi
