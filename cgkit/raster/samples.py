"""Sample patterns inside a pixel: regular grid, rotated grid, jittered (stratified).

Offsets are fractions of a pixel in ``[0, 1)^2`` measured from the pixel's
bottom-left corner (y up), quantized to the rasterizer's 1/256-pixel
fixed-point grid so that coverage, depth and shading all use the very same
sample positions.
"""

from __future__ import annotations

import math

import numpy as np

from .._validate import as_positive_int, check_choice
from ._setup_kernels import SUBPIXEL

__all__ = ["PATTERNS", "JITTER_SEED", "sample_pattern"]

#: The documented sample pattern names.
PATTERNS = ("regular", "rotated", "jittered")
#: The fixed seed of the jittered pattern (the same pattern on every call).
JITTER_SEED = 20260101


def sample_pattern(samples, pattern="rotated"):
    """Sample offsets within a pixel.

    Parameters
    ----------
    samples : int
        Samples per pixel, a perfect square (1, 4, 9, 16, ...), at most 64.
    pattern : {'regular', 'rotated', 'jittered'}
        ``'regular'``: the k x k grid of cell centers. ``'rotated'``: the
        rotated grid (n-rooks: one sample per row and per column of the
        n x n grid, the standard 4x RGSS pattern for n = 4). ``'jittered'``:
        one uniformly random point per cell of the k x k grid, drawn with the
        fixed seed :data:`JITTER_SEED`.

    Returns
    -------
    ndarray, shape (samples, 2), float64
        ``(dx, dy)`` offsets in ``[0, 1)``, multiples of 1/256. With ``samples=1``
        the single sample is the pixel center (0.5, 0.5) for every pattern.

    Raises
    ------
    ValueError
        If ``samples`` is not a perfect square in [1, 64] or ``pattern`` is unknown.

    Notes
    -----
    Rotated grid for n = k^2 samples: sample j sits in row j and column
    ``k (j mod k) + (k - 1 - floor(j / k))`` of the n x n grid, which for
    n = 4 gives x = (3, 7, 1, 5) / 8 at y = (1, 3, 5, 7) / 8.

    Examples
    --------
    >>> sample_pattern(4, "rotated")
    array([[0.375, 0.125],
           [0.875, 0.375],
           [0.125, 0.625],
           [0.625, 0.875]])
    """
    n = as_positive_int("samples", samples)
    check_choice("pattern", pattern, PATTERNS)
    k = math.isqrt(n)
    if k * k != n or n > 64:
        raise ValueError(f"`samples` must be a perfect square in [1, 64] (1, 4, 9, 16, ...); got {n}")
    if n == 1:
        return np.array([[0.5, 0.5]])
    j = np.arange(n)
    if pattern == "regular":
        off = np.stack([(j % k + 0.5) / k, (j // k + 0.5) / k], axis=1)
    elif pattern == "rotated":
        col = k * (j % k) + (k - 1 - j // k)
        off = np.stack([(col + 0.5) / n, (j + 0.5) / n], axis=1)
    else:
        rng = np.random.default_rng(JITTER_SEED)
        u = rng.random((n, 2))
        off = np.stack([(j % k + u[:, 0]) / k, (j // k + u[:, 1]) / k], axis=1)
    q = np.clip(np.floor(off * SUBPIXEL + 0.5), 0, SUBPIXEL - 1)
    return q / SUBPIXEL
