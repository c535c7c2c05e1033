"""Point sampling and supersampling (SSAA) of a 2D scene callable, and Halton jitter.

A *scene* is a callable ``scene(x, y)`` of screen positions (pixel units, float64
arrays of one shape) returning that shape (gray) or that shape plus a channel
axis. Pixel ``(x, y)`` covers ``[x, x+1] x [y, y+1]``; point sampling evaluates
its center ``(x + 0.5, y + 0.5)``; supersampling evaluates S positions inside
the pixel and averages them (the course's "sampling multiple locations within a
pixel and averaging their values", a box resolve).
"""

from __future__ import annotations

import numpy as np

from cgkit._validate import as_positive_int, check_choice

__all__ = ["sample_offsets", "point_sample", "supersample", "halton", "halton_2d"]

PATTERNS = ("regular", "rotated", "jittered")
_MAX_POINTS_PER_CALL = 1 << 21


def sample_offsets(pattern, n) -> np.ndarray:
    """Sample positions inside the unit pixel for the fixed patterns.

    Parameters
    ----------
    pattern : {'regular', 'rotated'}
        'regular': the n x n grid ((i + 0.5) / n, (j + 0.5) / n).
        'rotated': an n x n square grid rotated by atan(1 / n) so that all n^2
        samples have distinct x and distinct y (for n = 2 the 4-sample RGSS
        pattern, the standard D3D 4x MSAA positions mirrored in the diagonal).
    n : int
        Samples per side (n^2 samples).

    Returns
    -------
    (n * n, 2) float64 ndarray
        Offsets (dx, dy) in [0, 1)^2 from the pixel's lower-left corner.

    Notes
    -----
    Rotated grid: sample (a, b), a, b in 0..n-1, sits at
    x = (a n + b + 1/2) / n^2, y = (b n + (n - 1 - a) + 1/2) / n^2. Steps in a and
    b are the perpendicular vectors (n, -1) / n^2 and (1, n) / n^2 of equal length,
    i.e. a square grid rotated by atan(1/n); both coordinate lists are
    permutations of (k + 1/2) / n^2, so a near-horizontal or near-vertical edge
    sweeps through n^2 coverage levels instead of n.

    Examples
    --------
    >>> sample_offsets("rotated", 2).tolist()
    [[0.125, 0.375], [0.375, 0.875], [0.625, 0.125], [0.875, 0.625]]
    """
    check_choice("pattern", pattern, ("regular", "rotated"))
    n = as_positive_int("n", n)
    a, b = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    a, b = a.ravel(), b.ravel()
    if pattern == "regular":
        return np.stack([(b + 0.5) / n, (a + 0.5) / n], axis=1)
    nn = n * n
    return np.stack([(a * n + b + 0.5) / nn, (b * n + (n - 1 - a) + 0.5) / nn], axis=1)


def _check_scene(scene):
    if not callable(scene):
        raise TypeError(f"`scene` must be callable; got {type(scene).__name__}")


def _evaluate(scene, px, py):
    vals = np.asarray(scene(px, py), dtype=np.float64)
    if vals.shape[:px.ndim] != px.shape or vals.ndim > px.ndim + 1:
        raise ValueError(f"`scene` must return shape {px.shape} or {px.shape} + (C,); got {vals.shape}")
    if vals.size and not np.isfinite(vals).all():
        raise ValueError("`scene` returned non-finite values")
    return vals


def point_sample(scene, width, height) -> np.ndarray:
    """Sample the scene once per pixel, at the pixel centers.

    Parameters
    ----------
    scene : callable
        ``scene(x, y) -> values``.
    width, height : int
        Image size (0 gives an empty image).

    Returns
    -------
    (height, width) or (height, width, C) float64 ndarray
    """
    return supersample(scene, width, height, pattern="regular", n=1)


def supersample(scene, width, height, *, pattern="regular", n=4, seed=0, offsets=None) -> np.ndarray:
    """Supersample the scene: average S point samples per pixel.

    Parameters
    ----------
    scene : callable
        ``scene(x, y) -> values`` (see the module docstring).
    width, height : int
        Image size (0 gives an empty image).
    pattern : {'regular', 'rotated', 'jittered'}
        Fixed grids (see :func:`sample_offsets`) or 'jittered': stratified n x n,
        one uniform random sample in each stratum, drawn independently per pixel.
    n : int
        Samples per side; S = n^2.
    seed : int
        Seed of the jitter (jittered only); pixel row y uses the generator
        seeded with (seed, y), so the image does not depend on batching.
    offsets : (S, 2) array_like, optional
        Custom offsets in [0, 1)^2 from the pixel corner, used for every pixel;
        overrides ``pattern`` and ``n``.

    Returns
    -------
    (height, width) or (height, width, C) float64 ndarray
        The mean of the S samples of each pixel.

    Raises
    ------
    ValueError
        If the scene returns the wrong shape or non-finite values, or offsets
        leave the pixel.
    """
    _check_scene(scene)
    w = as_positive_int("width", width, allow_zero=True)
    h = as_positive_int("height", height, allow_zero=True)
    if offsets is not None:
        off = np.asarray(offsets, dtype=np.float64)
        if off.ndim != 2 or off.shape[1] != 2 or off.shape[0] == 0:
            raise ValueError(f"`offsets` must have shape (S, 2) with S >= 1; got {off.shape}")
        if not np.isfinite(off).all() or off.min() < 0 or off.max() > 1:
            raise ValueError("`offsets` must lie in [0, 1]^2")
        jitter = False
    else:
        check_choice("pattern", pattern, PATTERNS)
        n = as_positive_int("n", n)
        jitter = pattern == "jittered"
        off = sample_offsets("regular" if jitter else pattern, n)
    seed = as_positive_int("seed", seed, allow_zero=True)
    s = off.shape[0]
    if w == 0 or h == 0:
        probe = _evaluate(scene, np.full((1, 1), 0.5), np.full((1, 1), 0.5))
        return np.zeros((h, w) + probe.shape[2:])
    rows = max(1, _MAX_POINTS_PER_CALL // (s * w))
    out = None
    for j0 in range(0, h, rows):
        j1 = min(h, j0 + rows)
        jj, ii = np.meshgrid(np.arange(j0, j1, dtype=np.float64), np.arange(w, dtype=np.float64),
                             indexing="ij")
        px = ii[..., None] + off[:, 0]
        py = jj[..., None] + off[:, 1]
        if jitter:
            # Move each regular-grid sample uniformly within its 1/n stratum.
            u = np.empty((j1 - j0, 2, w, s))
            for r, j in enumerate(range(j0, j1)):
                np.random.default_rng((seed, j)).random(out=u[r])
            px += (u[:, 0] - 0.5) / n
            py += (u[:, 1] - 0.5) / n
        vals = _evaluate(scene, px, py)
        block = vals.mean(axis=2)
        if out is None:
            out = np.empty((h, w) + block.shape[2:])
        out[j0:j1] = block
    return out


def halton(n, base, *, start=0) -> np.ndarray:
    """The Halton (van der Corput) sequence in one base: radical inverses of indices.

    Parameters
    ----------
    n : int
        Number of values (0 gives an empty array).
    base : int
        Base b >= 2 (use distinct primes for the axes of a multi-dimensional sequence).
    start : int
        Index of the first value.

    Returns
    -------
    (n,) float64 ndarray
        phi_b(i) for i = start, ..., start + n - 1, in [0, 1).

    Notes
    -----
    phi_b(i) = sum_k d_k b^(-k-1) for i = sum_k d_k b^k: mirror the base-b digits
    of i about the radix point. phi_b(0) = 0.

    Examples
    --------
    >>> halton(4, 2, start=1).tolist()
    [0.5, 0.25, 0.75, 0.125]
    """
    n = as_positive_int("n", n, allow_zero=True)
    b = as_positive_int("base", base)
    if b < 2:
        raise ValueError(f"`base` must be >= 2; got {b}")
    start = as_positive_int("start", start, allow_zero=True)
    idx = np.arange(start, start + n, dtype=np.int64)
    out = np.zeros(n)
    scale = 1.0 / b
    while np.any(idx > 0):
        idx, digit = np.divmod(idx, b)
        out += digit * scale
        scale /= b
    return out


def halton_2d(n, *, start=1) -> np.ndarray:
    """The 2D Halton sequence in bases (2, 3): TAA's sub-pixel jitter pattern.

    Parameters
    ----------
    n : int
        Number of points.
    start : int
        First index; 1 by default so that the first point is (1/2, 1/3), not the
        pixel corner (0, 0).

    Returns
    -------
    (n, 2) float64 ndarray
        Points in [0, 1)^2.
    """
    return np.stack([halton(n, 2, start=start), halton(n, 3, start=start)], axis=1)
