"""A one-pass fast path for validating large (vertices, faces) arrays.

``cgkit._validate`` checks finiteness with a temporary boolean array and the
index range with separate ``min`` and ``max`` passes; on a 2M-face mesh those
passes move about as much memory as computing the vertex normals. Here the
common well-formed case (float64 vertices, C-contiguous int64 faces) is
checked by two single-pass numba kernels; anything else, and any failure,
goes through the package validators, which raise their usual messages.
"""

from __future__ import annotations

import numpy as np

from .._numba import jit
from .._validate import as_faces, as_points, check_finite


_EXPONENT = np.uint64(0x7FF0000000000000)


@jit
def all_finite_kernel(bits):
    """True when no float64 (given as its uint64 bit patterns) is NaN or infinite.

    A float64 is NaN or infinite exactly when its exponent bits are all ones;
    the branch-free integer test vectorizes (an early-exit loop would not).
    """
    bad = 0
    for i in range(bits.shape[0]):
        bad |= (bits[i] & _EXPONENT) == _EXPONENT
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


def mesh_arrays(vertices, faces):
    """Validated (vertices (N, 3) float64, faces (F, 3) int64 in range), as the validators would."""
    v = as_points("vertices", np.reshape(vertices, (-1, 3)) if np.size(vertices) == 0 else vertices, 3,
                  finite=False)
    if v.size and not all_finite_kernel(v.reshape(-1).view(np.uint64)):
        check_finite("vertices", v)  # raises with the index of the first bad value
    f = faces
    if (isinstance(f, np.ndarray) and f.dtype == np.int64 and f.ndim == 2 and f.shape[1] == 3
            and f.flags.c_contiguous and f.size):
        rng = np.empty(2, np.int64)
        index_range_kernel(f.reshape(-1), rng)
        if 0 <= rng[0] and rng[1] < v.shape[0]:
            return v, f
    return v, as_faces("faces", faces, v.shape[0])
