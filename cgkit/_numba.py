"""The one numba configuration of the package.

Kernels are compiled with ``cache=True`` so that the compile cost is paid once
per machine, not once per process. ``jit`` is for serial kernels, ``pjit`` for
kernels that use ``numba.prange``. Both use ``fastmath=False``: cgkit's hard
cases (exact edge functions, iso-level ties) need IEEE semantics.
"""

from __future__ import annotations

import numba

__all__ = ["jit", "pjit", "prange", "num_threads"]

prange = numba.prange

_OPTIONS = dict(cache=True, nogil=True, fastmath=False, error_model="numpy")


def jit(*args, **kwargs):
    """Decorate a serial kernel with the package's numba options."""
    opts = {**_OPTIONS, **kwargs}
    if args and callable(args[0]) and len(args) == 1:
        return numba.njit(**opts)(args[0])
    return numba.njit(*args, **opts)


def pjit(*args, **kwargs):
    """Decorate a ``prange`` kernel with the package's numba options (parallel=True)."""
    opts = {**_OPTIONS, "parallel": True, **kwargs}
    if args and callable(args[0]) and len(args) == 1:
        return numba.njit(**opts)(args[0])
    return numba.njit(*args, **opts)


def num_threads() -> int:
    """Number of threads numba's parallel kernels use."""
    return numba.get_num_threads()
