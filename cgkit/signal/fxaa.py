"""FXAA: fast approximate antialiasing as a post-process on a final color image.

FXAA (Lottes, NVIDIA, version 3.11 "quality") finds edges from the luma
contrast of each pixel's neighbourhood, decides whether the edge runs
horizontally or vertically, searches along it for both ends of the edge span,
and blends the pixel with its neighbour across the edge by an amount that
depends on where the pixel sits on the span (the classic staircase-to-ramp
reconstruction); a separate sub-pixel term softens features thinner than a
pixel.

It works on *final color* only. Never apply it to attribute buffers (normals,
depth, positions, ids, motion vectors): the blend mixes values from the two
sides of a geometric edge, producing normals that are not unit length, depths
of no surface, and meaningless ids. Antialias those buffers by supersampling
(or resolve them with a filter that knows what they mean) instead.
"""

from __future__ import annotations

import numpy as np

from cgkit._validate import as_image, as_scalar
from cgkit.signal import _fxaa_kernels as _k

__all__ = ["FXAA_PRESETS", "fxaa", "fxaa_luma"]

#: Search step lengths P0..P(PS-1) of FXAA 3.11's quality presets, by preset number.
#: 10-15: medium dither (10 fastest), 20-29: less dither, 39: extreme quality.
FXAA_PRESETS: dict[int, tuple[float, ...]] = {
    10: (1.5, 3.0, 12.0),
    11: (1.0, 1.5, 3.0, 12.0),
    12: (1.0, 1.5, 2.0, 4.0, 12.0),
    13: (1.0, 1.5, 2.0, 2.0, 4.0, 12.0),
    14: (1.0, 1.5, 2.0, 2.0, 2.0, 4.0, 12.0),
    15: (1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 4.0, 12.0),
    20: (1.5, 2.0, 8.0),
    21: (1.0, 1.5, 2.0, 8.0),
    22: (1.0, 1.5, 2.0, 2.0, 8.0),
    23: (1.0, 1.5, 2.0, 2.0, 2.0, 8.0),
    24: (1.0, 1.5, 2.0, 2.0, 2.0, 3.0, 8.0),
    25: (1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0),
    26: (1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0),
    27: (1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0),
    28: (1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0),
    29: (1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0),
    39: (1.0, 1.0, 1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0),
}
_NAMED = {"low": 10, "medium": 12, "high": 29, "extreme": 39}

# Rec. 709 luminance weights of linear RGB.
_REC709 = np.array([0.2126, 0.7152, 0.0722])


def fxaa_luma(image) -> np.ndarray:
    """The perceptual luma FXAA detects edges on.

    Parameters
    ----------
    image : (H, W) or (H, W, C) array_like
        Linear-light color; C = 1 (gray), 3 (RGB) or 4 (RGBA, alpha ignored).

    Returns
    -------
    (H, W) float64 ndarray
        sqrt(max(Y, 0)) with Y the Rec. 709 luminance (the value itself for gray).

    Notes
    -----
    FXAA's thresholds are tuned for gamma-encoded luma; sqrt approximates the sRGB
    encoding (gamma 2), so the edge test behaves the same on cgkit's linear images.
    """
    a = as_image("image", image, allow_empty=True)
    return _luma(a)


def _luma(a):
    if a.ndim == 2:
        y = a
    elif a.shape[2] == 1:
        y = a[..., 0]
    elif a.shape[2] in (3, 4):
        y = a[..., :3] @ _REC709
    else:
        raise ValueError(f"`image` must have 1, 3 or 4 channels; got {a.shape[2]}")
    return np.sqrt(np.maximum(y, 0.0))


def fxaa(image, *, preset=12, subpix=0.75, edge_threshold=0.166, edge_threshold_min=0.0833) -> np.ndarray:
    """Apply FXAA to a final color image.

    Parameters
    ----------
    image : (H, W) or (H, W, C) array_like
        Final linear-light color (C = 1, 3 or 4), finite. Not an attribute buffer
        (see the module docstring).
    preset : int or {'low', 'medium', 'high', 'extreme'}
        Quality preset (a key of :data:`FXAA_PRESETS`; the names map to 10, 12,
        29, 39). More search steps find longer edge spans.
    subpix : float
        Amount of sub-pixel aliasing removal in [0, 1] (0 off, 0.75 default, 1 soft).
    edge_threshold : float
        Minimum local contrast relative to the local maximum luma (0.166 default;
        0.063 is "overkill", 0.333 "too little").
    edge_threshold_min : float
        Absolute contrast below which dark areas are skipped (0.0833 default).

    Returns
    -------
    ndarray
        Same shape as ``image``, float64. Pixels without an edge are copied
        exactly; every other pixel is a convex blend of itself and one 4-neighbour.

    Raises
    ------
    ValueError
        For non-finite values, a bad channel count, an unknown preset or an
        out-of-range parameter.

    Notes
    -----
    Per pixel M with luma neighbours N, S, W, E and corners: skip when
    max - min < max(edge_threshold_min, edge_threshold * max). The edge is
    horizontal when |NW + SW - 2W| + 2|N + S - 2M| + |NE + SE - 2E| is at least
    the transposed sum. The span search walks both ways along the half-pixel line
    towards the steeper neighbour until the mean luma of the two rows leaves the
    local average by a quarter of the gradient; the blend offset is
    0.5 - d / span for a pixel at distance d from the nearer end (if that end is
    the one where the edge ends on the correct side), and at least
    subpix * (3 c^2 - 2 c^3)^2 with c = |mean3x3 - M| / range (the sub-pixel term).
    Image borders are clamp-to-edge. Empty images are returned as empty copies.

    Examples
    --------
    >>> import numpy as np
    >>> line = np.zeros((5, 6)); line[2] = 1.0
    >>> out = fxaa(line)
    >>> round(float(out[2, 3]), 4), round(float(out[1, 3]), 4)  # the line softens into its neighbours
    (0.5885, 0.0504)
    >>> bool(np.array_equal(fxaa(np.full((4, 4, 3), 0.5)), np.full((4, 4, 3), 0.5)))
    True
    """
    a = as_image("image", image, allow_empty=True)
    if a.ndim == 3 and a.shape[2] not in (1, 3, 4):
        raise ValueError(f"`image` must have 1, 3 or 4 channels; got {a.shape[2]}")
    if isinstance(preset, str):
        if preset not in _NAMED:
            raise ValueError(f"`preset` must be one of {sorted(_NAMED)} or {sorted(FXAA_PRESETS)}; got {preset!r}")
        preset = _NAMED[preset]
    if isinstance(preset, bool) or preset not in FXAA_PRESETS:
        raise ValueError(f"`preset` must be one of {sorted(FXAA_PRESETS)} or {sorted(_NAMED)}; got {preset!r}")
    subpix = as_scalar("subpix", subpix, lo=0.0, hi=1.0)
    thr = as_scalar("edge_threshold", edge_threshold, lo=0.0)
    thr_min = as_scalar("edge_threshold_min", edge_threshold_min, lo=0.0)
    if a.size == 0:
        return a.copy()
    color = np.ascontiguousarray(a if a.ndim == 3 else a[..., None])
    luma = np.ascontiguousarray(_luma(a))
    out = np.empty_like(color)
    _k.fxaa_kernel(color, luma, np.asarray(FXAA_PRESETS[preset], dtype=np.float64), subpix, thr, thr_min, out)
    return out if a.ndim == 3 else out[..., 0]
