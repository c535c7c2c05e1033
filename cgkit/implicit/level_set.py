"""Level sets: an implicit function stored on a regular grid (the course's "texture" of values).

``LevelSet`` is an SDF node, so it combines with analytic SDFs in CSG and
evaluates fused. Values are ``values[i, j, k]`` at ``origin + (i, j, k) *
spacing``; between samples the function is the trilinear interpolant, and
outside the grid box it is the value at the nearest box point plus the
distance to the box.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_faces, as_points, as_positive_int, as_scalar, as_vector, check_finite
from ..mesh.mesh import Mesh
from ._level_set_kernels import fast_sweeping_kernel, interface_distance_kernel
from .evaluate import _check_node, evaluate_grid, grid_points
from .marching_cubes import marching_cubes
from .sdf import SDF

__all__ = ["LevelSet", "level_set_from_function", "level_set_from_mesh", "level_set_to_mesh", "reinitialize"]


def _lipschitz_of_samples(v, spacing):
    """A Lipschitz constant of the trilinear interpolant (plus 1 for the outside term).

    Each partial derivative of the interpolant is a weighted mean of the
    finite differences along its axis, so ``|grad| <= sqrt(sum_a m_a^2)`` with
    ``m_a`` the largest ``|dv| / h_a`` along axis a.
    """
    m = [float(np.abs(np.diff(v, axis=a)).max() / spacing[a]) if v.shape[a] > 1 else 0.0 for a in range(3)]
    return float(np.sqrt(sum(x * x for x in m))) + 1.0


class LevelSet(SDF):
    """Signed values on a regular grid, trilinearly interpolated (an SDF node).

    Parameters
    ----------
    values : array_like, shape (nx, ny, nz)
        Samples, negative inside; each n >= 2.
    origin : array_like, shape (3,)
    spacing : float or array_like, shape (3,)
    exact : bool
        Declare the samples a true distance field (the interpolant is still
        only a bound between samples, so the node is never flagged exact).

    Attributes
    ----------
    lipschitz : float
        Computed from the samples (see Notes), so the node is a valid bound.

    Notes
    -----
    Lipschitz constant: ``sqrt(sum_a max|Delta_a v / h_a|^2) + 1``; the ``+ 1``
    covers the distance-to-box term outside the grid.
    """

    def __init__(self, values, origin=(0.0, 0.0, 0.0), spacing=1.0):
        v = np.array(values, dtype=np.float64)
        if v.ndim != 3 or min(v.shape) < 2:
            raise ValueError(f"`values` must have shape (nx, ny, nz) with every n >= 2; got {v.shape}")
        check_finite("values", v)
        o = as_vector("origin", origin)
        sp = np.full(3, as_scalar("spacing", spacing)) if np.ndim(spacing) == 0 else as_vector("spacing", spacing)
        if np.any(sp <= 0):
            raise ValueError(f"`spacing` must be positive; got {sp.tolist()}")
        v.setflags(write=False)
        self.values, self.origin, self.spacing = v, o, sp
        self.upper = o + (np.array(v.shape) - 1) * sp
        # Outside the box f = (boundary value) + distance, so negative boundary
        # values let the solid reach that far beyond the box.
        rim = min(float(v[[0, -1]].min()), float(v[:, [0, -1]].min()), float(v[:, :, [0, -1]].min()))
        m = max(0.0, -rim)
        aabb = (o - m, self.upper + m) if v.min() <= 0 else (o, o)
        super().__init__(exact=False, lipschitz=_lipschitz_of_samples(v, sp), aabb=aabb)

    @property
    def shape(self):
        return self.values.shape

    def _locate(self, p):
        q = np.clip(p, self.origin, self.upper)
        out = np.sqrt(((p - q) ** 2).sum(1))
        u = (q - self.origin) / self.spacing
        n = np.array(self.values.shape)
        i = np.clip(np.floor(u).astype(np.int64), 0, n - 2)
        t = u - i
        return i, t, out

    def _np(self, p):
        i, t, out = self._locate(p)
        v = self.values
        res = np.zeros(p.shape[0])
        for c in range(8):
            o = [(c >> a) & 1 for a in range(3)]
            w = np.prod([t[:, a] if o[a] else 1.0 - t[:, a] for a in range(3)], axis=0)
            res += w * v[i[:, 0] + o[0], i[:, 1] + o[1], i[:, 2] + o[2]]
        return res + out

    def _grad(self, p):
        i, t, out = self._locate(p)
        if np.any(out > 0):
            return None  # outside the grid: use central differences
        v = self.values
        val = np.zeros(p.shape[0])
        g = np.zeros((p.shape[0], 3))
        for c in range(8):
            o = [(c >> a) & 1 for a in range(3)]
            f = [t[:, a] if o[a] else 1.0 - t[:, a] for a in range(3)]
            s = v[i[:, 0] + o[0], i[:, 1] + o[1], i[:, 2] + o[2]]
            val += f[0] * f[1] * f[2] * s
            for a in range(3):
                d = (1.0 if o[a] else -1.0) / self.spacing[a]
                g[:, a] += d * f[(a + 1) % 3] * f[(a + 2) % 3] * s
        return val, g

    def _emit(self, g, x, y, z):
        nx, ny, nz = self.values.shape
        o = g.const(*self.origin)
        h = g.const(*self.spacing)
        hi = g.const(*self.upper)
        base = len(g.consts)
        g.const(*self.values.reshape(-1))
        n = (nx, ny, nz)
        q, e, idx, t = [], [], [], []
        for a, v in enumerate((x, y, z)):
            qa = g.let(f"min(max({v}, {o[a]}), {hi[a]})")
            q.append(qa)
            e.append(g.let(f"{v} - {qa}"))
            u = g.let(f"({qa} - {o[a]}) / {h[a]}")
            ia = g.let(f"min(max(int(math.floor({u})), 0), {n[a] - 2})")
            idx.append(ia)
            t.append(g.let(f"{u} - {ia}"))
        b = g.let(f"{base} + ({idx[0]} * {ny} + {idx[1]}) * {nz} + {idx[2]}")
        terms = []
        for c in range(8):
            off = ((c >> 0) & 1) * ny * nz + ((c >> 1) & 1) * nz + ((c >> 2) & 1)
            w = " * ".join(t[a] if (c >> a) & 1 else f"(1.0 - {t[a]})" for a in range(3))
            terms.append(f"{w} * c[{b} + {off}]")
        val = g.let(" + ".join(terms))
        return g.let(f"{val} + math.sqrt({e[0]} * {e[0]} + {e[1]} * {e[1]} + {e[2]} * {e[2]})")


def level_set_from_function(function, shape, *, origin=(0.0, 0.0, 0.0), spacing=1.0) -> LevelSet:
    """Sample an SDF, algebraic surface or callable ``(N, 3) -> (N,)`` on a grid.

    Parameters
    ----------
    function : SDF or callable
    shape : tuple of 3 int
    origin : array_like, shape (3,)
    spacing : float or array_like, shape (3,)

    Returns
    -------
    LevelSet
    """
    if hasattr(function, "_np"):
        _check_node("function", function)
        v = evaluate_grid(function, shape, origin=origin, spacing=spacing)
    elif callable(function):
        p = grid_points(shape, origin=origin, spacing=spacing)
        v = np.asarray(function(p), dtype=np.float64)
        if v.shape != (p.shape[0],):
            raise ValueError(f"`function` must return shape ({p.shape[0]},); got {v.shape}")
        v = v.reshape(tuple(int(s) for s in shape))
    else:
        raise TypeError("`function` must be an SDF node or a callable (N, 3) -> (N,)")
    return LevelSet(v, origin, spacing)


def level_set_from_mesh(vertices, faces, shape, *, origin=(0.0, 0.0, 0.0), spacing=1.0) -> LevelSet:
    """Signed distance to a closed triangle mesh, sampled on a grid (libigl, winding-number sign).

    Parameters
    ----------
    vertices : array_like, shape (V, 3)
    faces : array_like, shape (F, 3)
    shape, origin, spacing
        The grid.

    Returns
    -------
    LevelSet
        Negative inside (the generalized winding number > 1/2), so open or
        imperfect meshes still get a sensible sign.
    """
    import igl

    v = as_points("vertices", vertices, 3)
    f = as_faces("faces", faces, len(v))
    if len(f) == 0:
        raise ValueError("`faces` must not be empty")
    p = grid_points(shape, origin=origin, spacing=spacing)
    s = igl.signed_distance(p, v, f, sign_type=igl.SIGNED_DISTANCE_TYPE_WINDING_NUMBER)[0]
    return LevelSet(np.asarray(s).reshape(tuple(int(x) for x in shape)), origin, spacing)


def level_set_to_mesh(level_set, *, level=0.0) -> Mesh:
    """Marching-cubes mesh of a level set's ``level`` iso-surface (outward, CCW)."""
    if not isinstance(level_set, LevelSet):
        raise TypeError(f"`level_set` must be a LevelSet; got {type(level_set).__name__}")
    # A writable copy: numba compiles separate kernels for read-only arrays.
    return marching_cubes(np.array(level_set.values), level=level, spacing=level_set.spacing,
                          origin=level_set.origin)


def reinitialize(level_set, *, max_rounds=10, tol=1e-10) -> LevelSet:
    """Re-initialize a level set to a signed distance with the same zero set (fast sweeping).

    Parameters
    ----------
    level_set : LevelSet
    max_rounds : int
        Upper limit of rounds of 8 Gauss-Seidel sweeps.
    tol : float
        Stop when a round changes no value by more than this.

    Returns
    -------
    LevelSet
        Signs kept, magnitudes the distance to the zero crossing.

    Notes
    -----
    Nodes next to a sign change keep the distance to the plane through the
    linearly interpolated crossings (frozen); the rest solve the Godunov upwind
    discretization of ``|grad d| = 1``,
    ``sum_a ((d - a_a)^+ / h_a)^2 = 1`` with ``a_a`` the smaller neighbour along
    axis a, by Gauss-Seidel sweeps in the 8 axis orderings (Zhao 2005). Exact
    for planes; first-order accurate for curved fronts.
    """
    if not isinstance(level_set, LevelSet):
        raise TypeError(f"`level_set` must be a LevelSet; got {type(level_set).__name__}")
    rounds = as_positive_int("max_rounds", max_rounds)
    tol = as_scalar("tol", tol, lo=0.0)
    phi = np.ascontiguousarray(level_set.values)
    dist = np.empty_like(phi)
    frozen = np.empty(phi.shape, dtype=np.bool_)
    interface_distance_kernel(phi, level_set.spacing, dist, frozen)
    if not frozen.any():
        raise ValueError("`level_set` has no zero crossing to measure distances from")
    fast_sweeping_kernel(dist, frozen, level_set.spacing, rounds, tol)
    return LevelSet(np.where(phi > 0, dist, -dist), level_set.origin, level_set.spacing)
