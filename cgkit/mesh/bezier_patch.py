"""Tensor-product Bezier surface patches: evaluation, derivatives, tessellation.

A patch of degree (m, n) has an (m + 1, n + 1, D) control net ``P[i, j]``,
index ``i`` along ``u`` and ``j`` along ``v``:

    S(u, v) = sum_i sum_j B_i^m(u) B_j^n(v) P_ij,     (u, v) in [0, 1]^2.

The tessellated mesh's faces are counter-clockwise around the normal
``S_u x S_v``: a patch is "outward" when that cross product points out.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_positive_int, check_finite
from .bezier import bernstein, bezier_hodograph
from .mesh import Mesh

__all__ = ["bezier_patch", "bezier_patch_derivatives", "bezier_patch_normals",
           "tessellate_bezier_patch"]


def _net(control_net):
    try:
        P = np.asarray(control_net, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError("`control_net` must be an array of real numbers") from None
    if P.ndim != 3 or P.shape[0] < 1 or P.shape[1] < 1:
        raise ValueError(f"`control_net` must have shape (m + 1, n + 1, D); got {P.shape}")
    check_finite("control_net", P)
    return P


def _uv(u, v):
    uu = np.asarray(u, dtype=np.float64)
    vv = np.asarray(v, dtype=np.float64)
    for name, a in (("u", uu), ("v", vv)):
        check_finite(name, a)
        if a.size and (a.min() < 0.0 or a.max() > 1.0):
            raise ValueError(f"`{name}` must lie in [0, 1]")
    try:
        uu, vv = np.broadcast_arrays(uu, vv)
    except ValueError:
        raise ValueError(f"`u` and `v` must broadcast; got shapes {uu.shape} and {vv.shape}") from None
    return uu, vv


def _eval(P, uu, vv):
    shape = uu.shape
    Bu = bernstein(P.shape[0] - 1, uu.reshape(-1))  # (K, m+1)
    Bv = bernstein(P.shape[1] - 1, vv.reshape(-1))  # (K, n+1)
    out = np.einsum("ki,kj,ijd->kd", Bu, Bv, P)
    return out.reshape(shape + (P.shape[2],))


def bezier_patch(control_net, u, v):
    """Evaluate a Bezier patch.

    Parameters
    ----------
    control_net : (m + 1, n + 1, D) float array_like
        Control points, ``control_net[i, j]`` with i along u.
    u, v : float array_like, broadcastable, values in [0, 1]
        Parameters.

    Returns
    -------
    (..., D) float64 ndarray
        Surface points, shape ``broadcast(u, v).shape + (D,)``.
    """
    P = _net(control_net)
    uu, vv = _uv(u, v)
    return _eval(P, uu, vv)


def _hodo_u(P):
    m = P.shape[0] - 1
    return m * np.diff(P, axis=0) if m > 0 else np.zeros_like(P)


def bezier_patch_derivatives(control_net, u, v):
    """Evaluate a Bezier patch and its first and mixed derivatives.

    Parameters
    ----------
    control_net : (m + 1, n + 1, D) float array_like
    u, v : float array_like, broadcastable, values in [0, 1]

    Returns
    -------
    S, S_u, S_v, S_uv : (..., D) float64 ndarrays
        Position, dS/du, dS/dv and d2S/dudv.

    Notes
    -----
    ``S_u`` is the degree (m - 1, n) patch with control net
    ``m (P_(i+1) j - P_ij)`` (the hodograph applied along u), likewise for v.
    """
    P = _net(control_net)
    uu, vv = _uv(u, v)
    Pu = _hodo_u(P)
    Pv = np.swapaxes(_hodo_u(np.swapaxes(P, 0, 1)), 0, 1)
    Puv = np.swapaxes(_hodo_u(np.swapaxes(Pu, 0, 1)), 0, 1)
    return _eval(P, uu, vv), _eval(Pu, uu, vv), _eval(Pv, uu, vv), _eval(Puv, uu, vv)


def bezier_patch_normals(control_net, u, v, *, eps=1e-12):
    """Unit normals ``S_u x S_v / |S_u x S_v|`` of a 3D Bezier patch.

    Parameters
    ----------
    control_net : (m + 1, n + 1, 3) float array_like
    u, v : float array_like, broadcastable, values in [0, 1]
    eps : float
        Relative threshold under which a tangent counts as zero.

    Returns
    -------
    normals : (..., 3) float64 ndarray
        Unit normals (zero where ``valid`` is False).
    valid : (...) bool ndarray
        False where no normal could be found.

    Notes
    -----
    At a collapsed patch edge (all control points of a row equal, as at the
    Utah teapot's lid knob and bottom centre) one tangent vanishes, e.g.
    ``S_u(u, 0) = 0``. Since ``S_u(u, v) ~ v S_uv(u, 0)`` near it, the limit of
    the normal is along ``S_uv x S_v``, which is used there (and
    ``S_u x S_uv`` when ``S_v`` vanishes).
    """
    P = _net(control_net)
    if P.shape[2] != 3:
        raise ValueError(f"`control_net` must hold 3D points for normals; got D = {P.shape[2]}")
    _, Su, Sv, Suv = bezier_patch_derivatives(P, u, v)
    scale = max(float(np.abs(P).max()), 1.0) * eps
    nu = np.linalg.norm(Su, axis=-1, keepdims=True)
    nv = np.linalg.norm(Sv, axis=-1, keepdims=True)
    Su = np.where(nu <= scale, Suv, Su)
    Sv = np.where(nv <= scale, Suv, Sv)
    n = np.cross(Su, Sv)
    length = np.linalg.norm(n, axis=-1, keepdims=True)
    valid = length[..., 0] > scale * scale
    n = np.divide(n, length, out=np.zeros_like(n), where=valid[..., None])
    return n, valid


def tessellate_bezier_patch(control_net, *, resolution=8, drop_degenerate=True):
    """Tessellate a 3D Bezier patch into a triangle mesh with uv and normals.

    Parameters
    ----------
    control_net : (m + 1, n + 1, 3) float array_like
        Control points, ``control_net[i, j]`` with i along u.
    resolution : int or (int, int)
        Number of quads along u and along v.
    drop_degenerate : bool
        Drop triangles whose doubled area is below 1e-12 times the squared
        bounding-box diagonal (they appear along collapsed patch edges, where
        two corners coincide up to rounding).

    Returns
    -------
    Mesh
        ``(ru + 1) (rv + 1)`` vertices on the uniform (u, v) grid, vertex
        ``i (rv + 1) + j`` at ``(u_i, v_j)``; ``uv`` holds (u, v); ``normals``
        are the analytic unit normals ``S_u x S_v`` (see
        :func:`bezier_patch_normals`; a point where none exists gets the
        normal of a neighbouring grid point). Faces are counter-clockwise
        around that normal.

    Examples
    --------
    >>> P = [[[0., 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 0]]]
    >>> m = tessellate_bezier_patch(P, resolution=2)
    >>> m.n_faces, m.normals[0]
    (8, array([0., 0., 1.]))
    """
    P = _net(control_net)
    if P.shape[2] != 3:
        raise ValueError(f"`control_net` must hold 3D points; got D = {P.shape[2]}")
    if np.ndim(resolution) == 0:
        ru = rv = as_positive_int("resolution", resolution)
    else:
        if len(resolution) != 2:
            raise ValueError(f"`resolution` must be an int or a pair; got {resolution!r}")
        ru = as_positive_int("resolution", resolution[0])
        rv = as_positive_int("resolution", resolution[1])
    us, vs = np.linspace(0.0, 1.0, ru + 1), np.linspace(0.0, 1.0, rv + 1)
    U, V = np.meshgrid(us, vs, indexing="ij")
    S = bezier_patch(P, U, V).reshape(-1, 3)
    N, valid = bezier_patch_normals(P, U, V)
    if not valid.all():
        # Fill from the nearest valid grid point in index space (rare).
        idx = np.argwhere(valid)
        if idx.size:
            for i, j in np.argwhere(~valid):
                k = np.argmin(np.abs(idx - (i, j)).sum(1))
                N[i, j] = N[tuple(idx[k])]
    N = N.reshape(-1, 3)
    g = np.arange((ru + 1) * (rv + 1)).reshape(ru + 1, rv + 1)
    a, b = g[:-1, :-1].ravel(), g[1:, :-1].ravel()
    c, d = g[1:, 1:].ravel(), g[:-1, 1:].ravel()
    F = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    F = F.reshape(2, -1, 3).transpose(1, 0, 2).reshape(-1, 3)  # the two triangles of a quad together
    if drop_degenerate:
        p = S[F]
        area2 = np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
        diag = float(np.linalg.norm(S.max(0) - S.min(0))) if S.size else 0.0
        F = F[area2 > 1e-12 * diag * diag]
    uv = np.stack([U.ravel(), V.ravel()], axis=1)
    return Mesh(S, F, normals=N, uv=uv)
