"""Reusable buffers for a render's temporaries.

A render allocates per-vertex and per-record arrays (screen positions,
fixed-point vertices, outcodes, triangle records, tile bins) that it drops
when it returns: at 1M triangles that is about 85 MB per call. Fresh memory
costs a page fault per page on first touch, and on a virtual machine that
cost is high and variable (a 201 MB fill took 25-28 ms fresh against
13-17 ms warm on this machine, and far more while the host was busy), so
:func:`cgkit.raster.render` keeps those buffers between calls, per thread,
and hands them out again. Only arrays that never leave the call are pooled:
the framebuffer's arrays are always new.

The pool holds at most :func:`scratch_limit` bytes per thread (default
512 MiB; larger buffers are allocated and dropped as before).
:func:`release_scratch` frees the calling thread's pool, and
``set_scratch_limit(0)`` turns pooling off.
"""

from __future__ import annotations

import contextlib
import threading

import numpy as np

from .._validate import as_positive_int

__all__ = ["scratch_limit", "set_scratch_limit", "release_scratch", "scratch_bytes", "session"]

_DEFAULT_LIMIT = 512 * 2**20
_limit = _DEFAULT_LIMIT
_local = threading.local()


def scratch_limit() -> int:
    """Bytes of buffers each thread keeps between renders."""
    return _limit


def set_scratch_limit(nbytes: int) -> None:
    """Set the bytes of buffers each thread keeps between renders (0: none)."""
    global _limit
    _limit = as_positive_int("nbytes", nbytes, allow_zero=True)
    _trim(_free())


def release_scratch() -> None:
    """Free the buffers the calling thread keeps between renders."""
    _free().clear()


def scratch_bytes() -> int:
    """Bytes of buffers the calling thread keeps between renders."""
    return sum(b.nbytes for b in _free())


def _free() -> list:
    free = getattr(_local, "free", None)
    if free is None:
        free = _local.free = []
    return free


def _trim(free):
    """Drop the largest buffers until the pool fits the limit."""
    free.sort(key=lambda b: b.nbytes)
    total = sum(b.nbytes for b in free)
    while free and total > _limit:
        total -= free.pop().nbytes


class Session:
    """Buffers taken from the thread's pool for one render; back to it on :meth:`close`."""

    def __init__(self):
        self._held = []

    def empty(self, shape, dtype=np.float64):
        """An uninitialized array like ``np.empty(shape, dtype)``, from a pooled buffer
        (the smallest one large enough), or new."""
        dtype = np.dtype(dtype)
        shape = (shape,) if np.ndim(shape) == 0 else tuple(shape)
        nbytes = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
        free = _free()
        buf = None
        if nbytes and _limit:
            for i, b in enumerate(free):  # sorted by size
                if b.nbytes >= nbytes:
                    buf = free.pop(i)
                    break
        if buf is None:
            buf = np.empty(max(nbytes, 1), np.uint8)
        self._held.append(buf)
        return buf[:nbytes].view(dtype).reshape(shape)

    def close(self):
        """Return the buffers to the pool (largest dropped first beyond the limit)."""
        free = _free()
        free.extend(self._held)
        self._held = []
        _trim(free)


@contextlib.contextmanager
def session():
    """A :class:`Session` whose buffers go back to the pool when the block exits."""
    s = Session()
    try:
        yield s
    finally:
        s.close()
