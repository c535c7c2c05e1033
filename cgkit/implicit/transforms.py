"""Rigid and affine placement of SDFs: translate, rotate, scale, general affine transform.

A solid moved by the 4x4 matrix M has the SDF ``f(M^-1 p)``. For rigid motions
this is exact. For a linear part A with singular values ``s_min <= ... <= s_max``
the composite ``f(A^-1 p)`` has Lipschitz constant ``L / s_min``; cgkit
multiplies it by ``s_min`` so the result keeps the child's Lipschitz constant
(and, for a uniform scale s, equals the exact ``s f(p / s)``).
"""

from __future__ import annotations

import numpy as np

from .._validate import as_matrix, as_scalar, as_vector, check_finite
from ..transform import is_rotation
from .sdf import SDF, check_sdf

__all__ = ["translate", "rotate", "scale", "transform"]


class Translate(SDF):
    def __init__(self, child, offset):
        self.offset = offset
        aabb = None if child.aabb is None else (child.aabb[0] + offset, child.aabb[1] + offset)
        super().__init__((child,), exact=child.exact, lipschitz=child.lipschitz, aabb=aabb,
                         exterior_exact=child.exterior_exact)

    def _np(self, p):
        return self.children[0]._np(p - self.offset)

    def _grad(self, p):
        return self.children[0]._grad(p - self.offset)

    def _emit(self, g, x, y, z):
        ox, oy, oz = g.const(*self.offset)
        return self.children[0]._emit(g, g.let(f"{x} - {ox}"), g.let(f"{y} - {oy}"), g.let(f"{z} - {oz}"))


def translate(shape, offset) -> SDF:
    """Move ``shape`` by ``offset``: ``f(p - t)`` (exactness preserved).

    Parameters
    ----------
    shape : SDF
    offset : array_like, shape (3,)
    """
    return Translate(check_sdf("shape", shape), as_vector("offset", offset))


class Affine(SDF):
    def __init__(self, child, matrix):
        a = matrix[:3, :3]
        sv = np.linalg.svd(a, compute_uv=False)
        self.inv = np.linalg.inv(matrix)[:3, :]  # 3x4: p -> A^-1 p + b
        self.mult = float(sv.min())
        similarity = bool(sv.max() - sv.min() <= 1e-12 * sv.max())
        aabb = None
        if child.aabb is not None:
            lo, hi = child.aabb
            corners = np.array([[(lo, hi)[i >> k & 1][k] for k in range(3)] for i in range(8)])
            moved = corners @ a.T + matrix[:3, 3]
            aabb = (moved.min(0), moved.max(0))
        super().__init__((child,), exact=child.exact and similarity, lipschitz=child.lipschitz, aabb=aabb,
                         exterior_exact=child.exterior_exact and similarity)

    def _np(self, p):
        q = p @ self.inv[:, :3].T + self.inv[:, 3]
        return self.mult * self.children[0]._np(q)

    def _grad(self, p):
        q = p @ self.inv[:, :3].T + self.inv[:, 3]
        r = self.children[0]._grad(q)
        if r is None:
            return None
        v, gr = r
        return self.mult * v, self.mult * (gr @ self.inv[:, :3])

    def _emit(self, g, x, y, z):
        m = g.const(*self.inv.reshape(-1))
        q = [g.let(f"{m[4 * r]} * {x} + {m[4 * r + 1]} * {y} + {m[4 * r + 2]} * {z} + {m[4 * r + 3]}")
             for r in range(3)]
        s = g.const(self.mult)
        return g.let(f"{s} * {self.children[0]._emit(g, *q)}")


def _as_affine(name, matrix):
    m = np.asarray(matrix, dtype=np.float64)
    if m.shape == (3, 3):
        check_finite(name, m)
        m4 = np.eye(4)
        m4[:3, :3] = m
        return m4
    m = as_matrix(name, m, (4, 4))
    if not np.array_equal(m[3], [0.0, 0.0, 0.0, 1.0]):
        raise ValueError(f"`{name}` must be affine (last row 0, 0, 0, 1); got {m[3].tolist()}")
    return m


def transform(shape, matrix) -> SDF:
    """Apply any invertible affine ``matrix`` (3x3 linear or 4x4 affine) to ``shape``.

    Parameters
    ----------
    shape : SDF
    matrix : array_like, shape (3, 3) or (4, 4)
        E.g. a composition of :mod:`cgkit.transform` matrices (``T @ R @ S``).

    Returns
    -------
    SDF
        ``s_min f(M^-1 p)`` with ``s_min`` the smallest singular value of the
        linear part: exact for similarities (rotation, uniform scale,
        translation, reflection) of exact shapes, otherwise a bound with the
        child's Lipschitz constant.

    Raises
    ------
    ValueError
        If the matrix is projective or singular.
    """
    check_sdf("shape", shape)
    m = _as_affine("matrix", matrix)
    if abs(np.linalg.det(m[:3, :3])) <= 1e-300 or np.linalg.svd(m[:3, :3], compute_uv=False).min() <= 1e-12 * \
            max(1.0, np.abs(m[:3, :3]).max()):
        raise ValueError("`matrix` must be invertible")
    return Affine(shape, m)


def rotate(shape, matrix) -> SDF:
    """Rotate ``shape`` by a rotation ``matrix`` (3x3, or 4x4 possibly with translation); exact.

    Any rotation from :mod:`cgkit.transform` (``rotate_x``, ``axis_angle_to_matrix``,
    ``quaternion_to_matrix`` ...) is accepted.

    Raises
    ------
    ValueError
        If the linear part is not a rotation to within 1e-9.
    """
    check_sdf("shape", shape)
    m = _as_affine("matrix", matrix)
    if not is_rotation(m, tol=1e-9):
        raise ValueError("`matrix` is not a rotation (orthonormal, determinant +1) to within 1e-9")
    return Affine(shape, m)


def scale(shape, factor) -> SDF:
    """Scale ``shape`` about the origin by a scalar (exact) or per-axis factors (a bound).

    Notes
    -----
    Uniform: ``s f(p / s)``. Non-uniform ``s = (sx, sy, sz)``:
    ``min(s) f(p / s)``, Lipschitz preserved, not exact.
    """
    check_sdf("shape", shape)
    s = np.full(3, as_scalar("factor", factor)) if np.ndim(factor) == 0 else as_vector("factor", factor)
    if np.any(s <= 0):
        raise ValueError(f"`factor` must be positive; got {s.tolist()}")
    return Affine(shape, np.diag([*s, 1.0]))
