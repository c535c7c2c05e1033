"""Homogeneous coordinates and the course's point/vector algebra.

A point is ``(x, y, z, 1)``, a vector (direction) ``(x, y, z, 0)``. The algebra
the course allows:

* vector + vector = vector, point - point = vector, point + vector = point;
* point + point is not a point: :func:`add_homogeneous` rejects it, and the
  midpoint is only available through :func:`midpoint`.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_points

__all__ = [
    "to_point", "to_vector", "dehomogenize", "add_homogeneous", "subtract_homogeneous",
    "midpoint", "is_point", "is_vector",
]


def _cart(name, x):
    return as_points(name, x, (2, 3), allow_single=True)


def to_point(p):
    """Homogeneous point(s) ``(p, 1)``.

    Parameters
    ----------
    p : array_like, shape (D,) or (N, D), D in {2, 3}

    Returns
    -------
    ndarray, shape (D+1,) or (N, D+1)

    Examples
    --------
    >>> to_point([1.0, 2.0, 3.0])
    array([1., 2., 3., 1.])
    """
    a = _cart("p", p)
    return np.concatenate([a, np.ones(a.shape[:-1] + (1,))], axis=-1)


def to_vector(v):
    """Homogeneous vector(s) (directions) ``(v, 0)``."""
    a = _cart("v", v)
    return np.concatenate([a, np.zeros(a.shape[:-1] + (1,))], axis=-1)


def _homog(name, h):
    return as_points(name, h, (3, 4), allow_single=True)


def dehomogenize(h, *, eps: float = 0.0):
    """Cartesian coordinates of homogeneous point(s): ``(x/w, y/w, z/w)``.

    Parameters
    ----------
    h : array_like, shape (D+1,) or (N, D+1)
    eps : float
        ``|w| <= eps`` is rejected (default: only ``w == 0``).

    Raises
    ------
    ValueError
        If a ``w`` is zero: that is a direction (or a point at infinity), which
        has no cartesian position.

    Examples
    --------
    >>> dehomogenize([2.0, 4.0, 6.0, 2.0])
    array([1., 2., 3.])
    """
    a = _homog("h", h)
    w = a[..., -1]
    bad = np.abs(w) <= eps
    if np.any(bad):
        raise ValueError("`h` has w = 0 (a direction or a point at infinity); it cannot be dehomogenized")
    return a[..., :-1] / w[..., None]


def is_point(h) -> np.ndarray:
    """True where ``w != 0``."""
    return _homog("h", h)[..., -1] != 0


def is_vector(h) -> np.ndarray:
    """True where ``w == 0``."""
    return _homog("h", h)[..., -1] == 0


def _normalized_w(name, a):
    w = a[..., -1:]
    return np.where(w != 0, a / np.where(w != 0, w, 1.0), a)


def add_homogeneous(a, b):
    """``a + b`` under the course's rules: vector + vector, point + vector.

    Points are first scaled to ``w = 1``.

    Raises
    ------
    ValueError
        For point + point (a result with ``w = 2`` is not a point; use
        :func:`midpoint` for the average of two points).
    """
    a, b = _homog("a", a), _homog("b", b)
    a, b = _normalized_w("a", a), _normalized_w("b", b)
    if np.any((a[..., -1] != 0) & (b[..., -1] != 0)):
        raise ValueError("`a` and `b` are both points: point + point is not defined (use `midpoint`)")
    return a + b


def subtract_homogeneous(a, b):
    """``a - b``: point - point = vector, point - vector = point, vector - vector = vector.

    Raises
    ------
    ValueError
        For vector - point, which is not defined.
    """
    a, b = _homog("a", a), _homog("b", b)
    a, b = _normalized_w("a", a), _normalized_w("b", b)
    if np.any((a[..., -1] == 0) & (b[..., -1] != 0)):
        raise ValueError("`a` is a vector and `b` a point: vector - point is not defined")
    return a - b


def midpoint(p, q):
    """The midpoint of two homogeneous points, ``((p + q) / 2)`` with ``w = 1``.

    This is the course's "point + point = midpoint", made explicit.

    Raises
    ------
    ValueError
        If either argument is a vector (``w = 0``).
    """
    p, q = _homog("p", p), _homog("q", q)
    if np.any(p[..., -1] == 0):
        raise ValueError("`p` must be a point (w != 0)")
    if np.any(q[..., -1] == 0):
        raise ValueError("`q` must be a point (w != 0)")
    return 0.5 * (_normalized_w("p", p) + _normalized_w("q", q))
