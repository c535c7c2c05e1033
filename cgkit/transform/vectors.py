"""Vectors: normalization, dot and cross products, the dual matrix, orthonormal frames.

All functions accept a single vector of shape (3,) or a batch of shape (N, 3)
and return float64 arrays of the matching shape.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_points, as_scalar

__all__ = ["normalize", "dot", "cross", "dual_matrix", "orthonormal_frame", "project_onto_frame"]


def _vecs(name, v, dim=(2, 3)):
    return as_points(name, v, dim, allow_single=True)


def normalize(v, *, fallback=None, eps: float = 0.0):
    """Return ``v / |v|``.

    Parameters
    ----------
    v : array_like, shape (D,) or (N, D)
        Vector(s) to normalize.
    fallback : array_like of shape (D,), optional
        Returned (for each such row) where ``|v| <= eps``. Without it, a
        zero-length vector raises.
    eps : float
        Length at or below which a vector counts as zero (default 0: only an
        exactly zero vector, or one whose squared length underflows).

    Returns
    -------
    ndarray, shape like ``v``
        Unit vectors.

    Raises
    ------
    ValueError
        If a vector has zero length and no ``fallback`` is given.

    Notes
    -----
    The length is computed as ``max|v_i| * |v / max|v_i||`` so vectors with
    components near the float64 over- or underflow limits still normalize.

    Examples
    --------
    >>> normalize([3.0, 0.0, 4.0])
    array([0.6, 0. , 0.8])
    """
    a = _vecs("v", v)
    eps = as_scalar("eps", eps, lo=0.0)
    single = a.ndim == 1
    a2 = np.atleast_2d(a)
    scale = np.max(np.abs(a2), axis=1)
    safe = np.where(scale > 0, scale, 1.0)
    scaled = a2 / safe[:, None]
    length = scale * np.sqrt(np.einsum("ij,ij->i", scaled, scaled))
    zero = length <= eps
    out = np.divide(scaled, (length / safe)[:, None], out=np.zeros_like(a2), where=~zero[:, None])
    if zero.any():
        if fallback is None:
            idx = int(np.flatnonzero(zero)[0])
            where = "" if single else f" (row {idx})"
            raise ValueError(f"`v` has zero length{where}; pass `fallback=` to choose a result")
        out[zero] = as_points("fallback", fallback, a2.shape[1], allow_single=True).reshape(-1)
    return out[0] if single else out


def dot(a, b):
    """Dot product ``a . b = a^T b``, row by row for batches.

    Parameters
    ----------
    a, b : array_like, shape (D,) or (N, D)
        Broadcast against each other.

    Returns
    -------
    float or ndarray, shape (N,)
    """
    a, b = _vecs("a", a), _vecs("b", b)
    if a.shape[-1] != b.shape[-1]:
        raise ValueError(f"`a` and `b` must have the same dimension; got {a.shape[-1]} and {b.shape[-1]}")
    r = np.sum(a * b, axis=-1)
    return float(r) if r.ndim == 0 else r


def cross(a, b):
    """Cross product ``a x b`` (right-handed: x cross y = z).

    Parameters
    ----------
    a, b : array_like, shape (3,) or (N, 3)

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
    """
    a, b = _vecs("a", a, 3), _vecs("b", b, 3)
    return np.cross(a, b)


def dual_matrix(a):
    """The dual (cross-product) matrix ``A*`` of ``a``, with ``A* b = a x b``.

    Parameters
    ----------
    a : array_like, shape (3,)

    Returns
    -------
    ndarray, shape (3, 3)

    Notes
    -----
    The course's form::

        A* = [[  0, -z,  y],
              [  z,  0, -x],
              [ -y,  x,  0]]

    Examples
    --------
    >>> dual_matrix([1.0, 0.0, 0.0]) @ [0.0, 1.0, 0.0]
    array([0., 0., 1.])
    """
    x, y, z = as_points("a", a, 3, allow_single=True).reshape(3)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def orthonormal_frame(w, up=None):
    """A right-handed orthonormal frame (u, v, w) whose third axis is along ``w``.

    Parameters
    ----------
    w : array_like, shape (3,)
        Direction of the third axis (normalized here).
    up : array_like, shape (3,), optional
        A hint for the second axis ``v``: ``v`` is ``up`` made orthogonal to
        ``w``. Without it, the world axis least aligned with ``w`` is used.

    Returns
    -------
    ndarray, shape (3, 3)
        Rows ``u, v, w`` with ``u x v = w``.

    Raises
    ------
    ValueError
        If ``w`` has zero length or ``up`` is parallel to ``w``.
    """
    w = normalize(as_points("w", w, 3, allow_single=True).reshape(3))
    if up is None:
        up = np.eye(3)[int(np.argmin(np.abs(w)))]
    up = as_points("up", up, 3, allow_single=True).reshape(3)
    v = up - np.dot(up, w) * w
    vn = np.linalg.norm(v)
    if vn <= 1e-12 * max(np.linalg.norm(up), np.finfo(float).tiny):
        raise ValueError("`up` is parallel to `w`; a frame needs a second, independent direction")
    v = v / vn
    u = np.cross(v, w)
    return np.stack([u, v, w])


def project_onto_frame(p, frame):
    """Coordinates of ``p`` in an orthonormal frame: ``(p . u, p . v, p . w)``.

    Parameters
    ----------
    p : array_like, shape (3,) or (N, 3)
    frame : array_like, shape (3, 3)
        Orthonormal rows (as returned by :func:`orthonormal_frame`).

    Returns
    -------
    ndarray, shape like ``p``
        ``p = c_0 u + c_1 v + c_2 w`` (the course's decomposition).
    """
    p = _vecs("p", p, 3)
    f = np.asarray(frame, dtype=np.float64)
    if f.shape != (3, 3):
        raise ValueError(f"`frame` must have shape (3, 3); got {f.shape}")
    if not np.allclose(f @ f.T, np.eye(3), atol=1e-9):
        raise ValueError("`frame` must have orthonormal rows")
    return p @ f.T
