"""Image buffers and files: the one place where row order and sRGB are handled.

Buffers are indexed ``[y, x]`` with y up (row 0 is the bottom row, per the
course's screen space). Image files and image libraries want the top row
first: :func:`buffer_to_image` is the one function that flips. Buffers hold
linear light in [0, 1]; 8-bit files are sRGB-encoded on save and decoded on
load unless ``srgb=False`` (use that for normal maps and other data).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from ._validate import as_image

__all__ = ["buffer_to_image", "image_to_buffer", "linear_to_srgb", "srgb_to_linear", "save_image", "load_image"]


def buffer_to_image(buffer):
    """Top-row-first view of a y-up buffer (``buffer[::-1]``).

    Parameters
    ----------
    buffer : array_like, shape (H, W, ...)
        Indexed ``[y, x]`` with y up (row 0 at the bottom); trailing axes
        (channels, samples) are kept.

    Returns
    -------
    ndarray, shape (H, W, ...)
        The same data with the top row first (a view, not a copy).

    Examples
    --------
    >>> buffer_to_image([[0, 0], [1, 1]])
    array([[1, 1],
           [0, 0]])
    """
    a = np.asarray(buffer)
    if a.ndim < 2:
        raise ValueError(f"`buffer` must have at least 2 dimensions (H, W, ...); got shape {a.shape}")
    return a[::-1]


def image_to_buffer(image):
    """Inverse of :func:`buffer_to_image`: a top-row-first image as a y-up buffer."""
    return buffer_to_image(image)


def linear_to_srgb(x):
    """The sRGB transfer function (IEC 61966-2-1), linear [0, 1] to encoded [0, 1]."""
    x = np.clip(np.asarray(x, dtype=np.float64), 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def srgb_to_linear(x):
    """Inverse sRGB transfer function, encoded [0, 1] to linear [0, 1]."""
    x = np.clip(np.asarray(x, dtype=np.float64), 0.0, 1.0)
    return np.where(x <= 0.04045, x / 12.92, np.power((x + 0.055) / 1.055, 2.4))


def save_image(path, buffer, *, srgb: bool = True) -> Path:
    """Write a y-up linear buffer to an 8-bit image file (PNG, JPEG, ...).

    Parameters
    ----------
    path : str or Path
        Destination; the format follows the suffix.
    buffer : array_like, shape (H, W), (H, W, 3) or (H, W, 4)
        Linear values in [0, 1] (clipped), y up.
    srgb : bool
        Apply the sRGB transfer function (default). Pass False for data
        (normal maps, masks).

    Returns
    -------
    Path
        ``path``. The file is written to a temporary name and renamed, so a
        failed save leaves nothing behind.
    """
    import imageio.v3 as iio

    a = as_image("buffer", buffer)
    if a.ndim == 3 and a.shape[2] not in (1, 3, 4):
        raise ValueError(f"`buffer` must have 1, 3 or 4 channels; got {a.shape[2]}")
    enc = linear_to_srgb(a) if srgb else np.clip(a, 0.0, 1.0)
    if enc.ndim == 3 and enc.shape[2] == 4:
        enc[..., 3] = np.clip(a[..., 3], 0.0, 1.0)  # alpha is never gamma-encoded
    out = np.round(buffer_to_image(enc) * 255.0).astype(np.uint8)
    if out.ndim == 3 and out.shape[2] == 1:
        out = out[..., 0]
    path = Path(path)
    fd, tmp = tempfile.mkstemp(suffix=path.suffix, dir=path.parent if str(path.parent) else ".")
    os.close(fd)
    try:
        iio.imwrite(tmp, out)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def load_image(path, *, srgb: bool = True) -> np.ndarray:
    """Read an image file into a y-up linear float64 buffer in [0, 1].

    Raises
    ------
    FileNotFoundError
        If ``path`` does not exist.
    """
    import imageio.v3 as iio

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"`path` does not exist: {path}")
    raw = np.asarray(iio.imread(path))
    scale = float(np.iinfo(raw.dtype).max) if raw.dtype.kind in "ui" else 1.0
    a = raw.astype(np.float64) / scale
    if srgb:
        if a.ndim == 3 and a.shape[2] == 4:
            a = np.concatenate([srgb_to_linear(a[..., :3]), a[..., 3:]], axis=2)
        else:
            a = srgb_to_linear(a)
    return np.ascontiguousarray(image_to_buffer(a))
