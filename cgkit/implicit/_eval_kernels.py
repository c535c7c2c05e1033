"""Validation kernel of SDF evaluation: counting non-finite inputs without temporaries."""

from __future__ import annotations

import numpy as np

from .._numba import pjit, prange


@pjit
def nonfinite_count_kernel(flat):
    """Number of NaN or infinite entries of a 1D float array."""
    n = 0
    for i in prange(flat.shape[0]):
        if not np.isfinite(flat[i]):
            n += 1
    return n
