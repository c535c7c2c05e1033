"""Boundary modes shared by convolution, reconstruction and resampling.

One small table says what each cgkit mode means and what the same extension
is called in scipy.ndimage and in ``numpy.pad``; ``extend_index`` maps any
integer sample index to an index inside ``[0, n)`` (or -1 for 'zero').

=========  ====================  ==============  ================  =============
cgkit      extension of abcd     scipy.ndimage   numpy.pad         OpenGL
=========  ====================  ==============  ================  =============
'zero'     0000|abcd|0000        'constant', 0   'constant'        CLAMP_TO_BORDER
'clamp'    aaaa|abcd|dddd        'nearest'       'edge'            CLAMP_TO_EDGE
'wrap'     abcd|abcd|abcd        'wrap'          'wrap'            REPEAT
'mirror'   dcba|abcd|dcba        'reflect'       'symmetric'       MIRRORED_REPEAT
=========  ====================  ==============  ================  =============

cgkit's 'mirror' reflects the continuous image about its border: pixel ``i``
covers ``[i, i + 1]``, so the reflection of pixel 0's center (0.5) about x = 0
is -0.5, the center of pixel -1, which therefore equals pixel 0 (the edge
sample is repeated). scipy calls this 'reflect' (half-sample symmetric);
scipy's own 'mirror' (``dcb|abcd|cba``, whole-sample symmetric, the edge
sample not repeated) is numpy.pad's 'reflect' and is not a cgkit mode.
"""

from __future__ import annotations

import numpy as np

MODES = ("zero", "clamp", "wrap", "mirror")

#: cgkit mode -> scipy.ndimage mode name (``cval=0`` for 'constant').
SCIPY_MODE = {"zero": "constant", "clamp": "nearest", "wrap": "wrap", "mirror": "reflect"}

#: cgkit mode -> numpy.pad mode name.
NUMPY_PAD_MODE = {"zero": "constant", "clamp": "edge", "wrap": "wrap", "mirror": "symmetric"}

#: cgkit mode -> small integer code used by the numba kernels.
MODE_CODE = {"zero": 0, "clamp": 1, "wrap": 2, "mirror": 3}


def extend_index(idx, n: int, mode: str) -> np.ndarray:
    """Map integer indices to ``[0, n)`` under ``mode``; -1 means "outside, value 0".

    Parameters
    ----------
    idx : array_like of int
        Any integer indices.
    n : int
        Axis length, ``n >= 1``.
    mode : {'zero', 'clamp', 'wrap', 'mirror'}

    Returns
    -------
    ndarray of int64, same shape as ``idx``
    """
    i = np.asarray(idx, dtype=np.int64)
    if mode == "zero":
        return np.where((i >= 0) & (i < n), i, -1)
    if mode == "clamp":
        return np.clip(i, 0, n - 1)
    if mode == "wrap":
        return np.mod(i, n)
    # mirror: period 2n, the second half reversed (edge sample repeated)
    m = np.mod(i, 2 * n)
    return np.where(m < n, m, 2 * n - 1 - m)
