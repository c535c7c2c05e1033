"""Mesh primitives with texture coordinates and analytic normals.

Every generator returns a :class:`Mesh` with per-vertex ``uv`` and unit
``normals`` taken from the analytic surface (not averaged from faces), faces
counter-clockwise seen from outside. The world is y-up: round shapes have
their axis along +y.

Seams are split: where the uv parametrisation (or the normal) jumps, the
vertex is duplicated, so the raw mesh is open along uv seams, at the poles and
along sharp edges (cube edges, cylinder rims). Positions on both sides of a
split are bit-identical, so merging exactly equal positions gives the
watertight surface for the closed shapes (cube, spheres, torus, capped
cylinder and cone). Triangles that collapse at a pole or apex are dropped.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_faces, as_points, as_positive_int, as_scalar, check_choice
from .mesh import Mesh
from .subdivision import midpoint_subdivision

__all__ = ["plane_grid", "cube", "uv_sphere", "icosphere", "torus", "cylinder", "cone",
           "spherical_uv"]


def _clean(x):
    # sin/cos of multiples of pi/2 are off by ~1e-16; snap them so seams and
    # poles coincide bit for bit.
    x = np.asarray(x, dtype=np.float64)
    return np.where(np.abs(x) < 1e-15, 0.0, x)


def _sincos(angle):
    return _clean(np.sin(angle)), _clean(np.cos(angle))


def _unit(n):
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def _grid(surface, nu, nv, *, u_range=(0.0, 1.0), v_range=(0.0, 1.0)):
    """Tessellate a parametric surface given as ``surface(U, V) -> (P, N)`` on
    an (nu + 1) x (nv + 1) grid; faces are CCW in the (u, v) plane, i.e.
    around dP/du x dP/dv, with collapsed triangles dropped."""
    us = np.linspace(*u_range, nu + 1)
    vs = np.linspace(*v_range, nv + 1)
    U, V = np.meshgrid(us, vs, indexing="ij")
    P, N = surface(U, V)
    P, N = P.reshape(-1, 3), N.reshape(-1, 3)
    g = np.arange((nu + 1) * (nv + 1)).reshape(nu + 1, nv + 1)
    a, b = g[:-1, :-1].ravel(), g[1:, :-1].ravel()
    c, d = g[1:, 1:].ravel(), g[:-1, 1:].ravel()
    F = np.stack([np.stack([a, b, c], 1), np.stack([a, c, d], 1)], axis=1).reshape(-1, 3)
    p = P[F]
    keep = ~((p[:, 0] == p[:, 1]).all(1) | (p[:, 1] == p[:, 2]).all(1) | (p[:, 2] == p[:, 0]).all(1))
    uv = np.stack([(U.ravel() - u_range[0]) / (u_range[1] - u_range[0]),
                   (V.ravel() - v_range[0]) / (v_range[1] - v_range[0])], axis=1)
    return P, F[keep], N, uv


def _concat(parts):
    V, F, N, UV, off = [], [], [], [], 0
    for P, f, n, uv in parts:
        V.append(P), F.append(f + off), N.append(n), UV.append(uv)
        off += P.shape[0]
    return Mesh(np.concatenate(V), np.concatenate(F), normals=np.concatenate(N), uv=np.concatenate(UV))


_AXES = {"x": (0, 1, 2), "y": (2, 0, 1), "z": (1, 2, 0)}


def _plane_part(size_u, size_v, nu, nv, axis, offset=0.0, sign=1.0):
    # u along axis a, v along axis b, normal +/- n with a x b = n.
    n_ax = "xyz".index(axis)
    a_ax, b_ax = {0: (1, 2), 1: (2, 0), 2: (0, 1)}[n_ax]

    def coord(t, n, size):
        # From the integer grid index, so that c(n - i) == -c(i) bit for bit and
        # cube faces meeting at an edge produce identical positions there.
        i = np.rint(t * n)
        return (2.0 * i - n) * size / (2.0 * n)

    def surface(U, V):
        P = np.zeros(U.shape + (3,))
        # Mirror u on the negative side so that u x v still turns around the normal.
        P[..., a_ax] = coord(U, nu, size_u) if sign > 0 else -coord(U, nu, size_u)
        P[..., b_ax] = coord(V, nv, size_v)
        P[..., n_ax] = offset
        N = np.zeros_like(P)
        N[..., n_ax] = sign
        return P, N
    return _grid(surface, nu, nv)


def plane_grid(width=2.0, height=2.0, *, nx=1, ny=1, axis="y"):
    """A flat rectangular grid centred at the origin.

    Parameters
    ----------
    width, height : float
        Extent along the u and v directions (> 0).
    nx, ny : int
        Number of quads along u and v (each split in two triangles).
    axis : {'x', 'y', 'z'}
        The plane's normal is +axis ('y' gives a ground plane). The uv axes
        are 'x': u = +y, v = +z; 'y': u = +z, v = +x; 'z': u = +x, v = +y
        (always u x v = +axis).

    Returns
    -------
    Mesh
        ``(nx + 1)(ny + 1)`` vertices, ``2 nx ny`` faces, uv in [0, 1]^2,
        normals all equal to +axis.
    """
    w = as_scalar("width", width, lo=0.0, lo_open=True)
    h = as_scalar("height", height, lo=0.0, lo_open=True)
    nu, nv = as_positive_int("nx", nx), as_positive_int("ny", ny)
    check_choice("axis", axis, ("x", "y", "z"))
    return _concat([_plane_part(w, h, nu, nv, axis)])


def cube(size=2.0, *, resolution=1):
    """An axis-aligned cube centred at the origin.

    Parameters
    ----------
    size : float
        Edge length (> 0).
    resolution : int
        Quads per face edge.

    Returns
    -------
    Mesh
        Six separate faces (vertices split along the cube's edges, so each
        face has its own flat normal and a full [0, 1]^2 uv square).
    """
    s = as_scalar("size", size, lo=0.0, lo_open=True)
    r = as_positive_int("resolution", resolution)
    parts = [_plane_part(s, s, r, r, ax, sign * s / 2, sign) for ax in "xyz" for sign in (1.0, -1.0)]
    return _concat(parts)


def uv_sphere(radius=1.0, *, n_lon=32, n_lat=16):
    """A latitude-longitude sphere.

    Parameters
    ----------
    radius : float
        Radius (> 0).
    n_lon, n_lat : int
        Segments around the +y axis (>= 3) and from pole to pole (>= 2).

    Returns
    -------
    Mesh
        ``p = r (sin(theta) cos(phi), cos(theta), -sin(theta) sin(phi))`` with
        ``u = phi / (2 pi)``, ``v = 1 - theta / pi`` (v = 1 at the north pole
        +y). The seam column u = 0 / u = 1 and the pole vertices (one per
        column) are split.

    Examples
    --------
    >>> m = uv_sphere(n_lon=8, n_lat=4)
    >>> m.n_vertices, m.n_faces
    (45, 48)
    """
    r = as_scalar("radius", radius, lo=0.0, lo_open=True)
    nu, nv = as_positive_int("n_lon", n_lon), as_positive_int("n_lat", n_lat)
    if nu < 3 or nv < 2:
        raise ValueError(f"`n_lon` must be >= 3 and `n_lat` >= 2; got {nu}, {nv}")

    def surface(U, V):
        sp, cp = _sincos(2 * np.pi * U)
        st, ct = _sincos(np.pi * (1.0 - V))
        N = np.stack([st * cp, ct, -st * sp], axis=-1)
        return r * N, N
    return _concat([_grid(surface, nu, nv)])


_PHI = (1.0 + 5.0 ** 0.5) / 2.0
_ICO_V = np.array([[-1, _PHI, 0], [1, _PHI, 0], [-1, -_PHI, 0], [1, -_PHI, 0],
                   [0, -1, _PHI], [0, 1, _PHI], [0, -1, -_PHI], [0, 1, -_PHI],
                   [_PHI, 0, -1], [_PHI, 0, 1], [-_PHI, 0, -1], [-_PHI, 0, 1]])
_ICO_F = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
                   [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
                   [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
                   [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]])


def spherical_uv(vertices, faces, *, center=(0.0, 0.0, 0.0)):
    """Spherical texture coordinates with the seam and the poles split.

    Parameters
    ----------
    vertices : (N, 3) float array_like
        Positions.
    faces : (F, 3) int array_like
        Triangles.
    center : (3,) float array_like
        Centre of the spherical projection.

    Returns
    -------
    vertex_index : (K,) int64 ndarray
        For each output vertex, the input vertex it copies (gather positions
        and other attributes with it).
    faces : (F, 3) int64 ndarray
        Faces re-indexed into the K output vertices.
    uv : (K, 2) float64 ndarray
        ``u = atan2(-z, x) / (2 pi) mod 1``, ``v = 1 - acos(y / |p|) / pi``
        (the :func:`uv_sphere` mapping).

    Notes
    -----
    A face whose corners straddle the seam (u-span > 1/2) gets 1 added to its
    corners with u < 1/2; a corner on the y axis (a pole, where u is
    undefined) takes the mean u of the face's other corners. Corners that end
    up with different uv on the same vertex become separate vertices.
    """
    V = as_points("vertices", vertices, 3)
    F = as_faces("faces", faces, V.shape[0])
    c = as_points("center", np.reshape(center, (1, 3)), 3)[0]
    d = V - c
    rho = np.linalg.norm(d, axis=1)
    u = np.mod(np.arctan2(-d[:, 2], d[:, 0]) / (2 * np.pi), 1.0)
    v = 1.0 - np.arccos(np.clip(np.divide(d[:, 1], rho, out=np.zeros_like(rho), where=rho > 0),
                                -1.0, 1.0)) / np.pi
    pole = np.hypot(d[:, 0], d[:, 2]) <= 1e-12 * np.maximum(rho, 1e-300)
    uc, vc, pc = u[F], v[F], pole[F]
    if F.shape[0]:
        with np.errstate(invalid="ignore"):
            masked = np.where(pc, np.nan, uc)
            span = np.nanmax(np.where(np.isnan(masked).all(1, keepdims=True), 0.0, masked), 1) - \
                np.nanmin(np.where(np.isnan(masked).all(1, keepdims=True), 0.0, masked), 1)
        wrap = (span > 0.5)[:, None] & (uc < 0.5) & ~pc
        uc = uc + wrap
        others = np.where(pc, 0.0, uc).sum(1) / np.maximum((~pc).sum(1), 1)
        uc = np.where(pc, others[:, None], uc)
    keys = np.stack([F.ravel().astype(np.float64), uc.ravel(), vc.ravel()], axis=1)
    uniq, inverse = np.unique(keys, axis=0, return_inverse=True)
    return (uniq[:, 0].astype(np.int64), inverse.reshape(-1).reshape(F.shape).astype(np.int64),
            np.ascontiguousarray(uniq[:, 1:]))


def icosphere(radius=1.0, *, level=2):
    """A geodesic sphere: an icosahedron subdivided ``level`` times.

    Parameters
    ----------
    radius : float
        Radius (> 0).
    level : int
        Subdivision level (0: the icosahedron; 20 * 4**level faces).

    Returns
    -------
    Mesh
        Vertices on the sphere (each midpoint step is followed by a
        projection onto the sphere); normals ``p / r``; uv from
        :func:`spherical_uv`, so vertices on the u seam and at the poles are
        split, and faces next to the seam have u slightly above 1 (sample
        the texture with wrap-around in u).

    Examples
    --------
    >>> icosphere(level=1).n_faces
    80
    """
    r = as_scalar("radius", radius, lo=0.0, lo_open=True)
    lv = as_positive_int("level", level, allow_zero=True)
    V, F = _unit(_ICO_V), _ICO_F.copy()
    for _ in range(lv):
        V, F = midpoint_subdivision(V, F)
        V = _unit(V)
    idx, F2, uv = spherical_uv(V, F)
    N = V[idx]
    return Mesh(r * N, F2, normals=N, uv=uv)


def torus(major_radius=1.0, minor_radius=0.25, *, n_major=32, n_minor=16):
    """A torus around the +y axis.

    Parameters
    ----------
    major_radius, minor_radius : float
        Distance from the axis to the tube centre, and tube radius
        (0 < minor < major).
    n_major, n_minor : int
        Segments around the axis and around the tube (>= 3).

    Returns
    -------
    Mesh
        ``p = ((R + r cos t) cos f, r sin t, -(R + r cos t) sin f)`` with
        ``u = f / (2 pi)``, ``v = t / (2 pi)``; both seams split.
    """
    R = as_scalar("major_radius", major_radius, lo=0.0, lo_open=True)
    rr = as_scalar("minor_radius", minor_radius, lo=0.0, lo_open=True)
    if rr >= R:
        raise ValueError(f"`minor_radius` must be < major_radius ({R}); got {rr}")
    nu, nv = as_positive_int("n_major", n_major), as_positive_int("n_minor", n_minor)
    if nu < 3 or nv < 3:
        raise ValueError(f"`n_major` and `n_minor` must be >= 3; got {nu}, {nv}")

    def surface(U, V):
        sf, cf = _sincos(2 * np.pi * U)
        st, ct = _sincos(2 * np.pi * V)
        N = np.stack([ct * cf, st, -ct * sf], axis=-1)
        ring = np.stack([R * cf, np.zeros_like(cf), -R * sf], axis=-1)
        return ring + rr * N, N
    return _concat([_grid(surface, nu, nv)])


def _disk(radius, y, n_segments, up):
    # Fan around a centre vertex; planar uv; normal +y (up) or -y.
    phi = 2 * np.pi * np.linspace(0.0, 1.0, n_segments + 1)[:-1]  # the side's exact angles
    s, c = _sincos(phi)
    rim = np.stack([radius * c, np.full_like(c, y), -radius * s], axis=1)
    P = np.concatenate([[[0.0, y, 0.0]], rim])
    N = np.tile([0.0, 1.0 if up else -1.0, 0.0], (n_segments + 1, 1))
    uv = np.stack([0.5 + P[:, 0] / (2 * radius), 0.5 + (-P[:, 2] if up else P[:, 2]) / (2 * radius)], axis=1)
    j = np.arange(n_segments)
    F = np.stack([np.zeros(n_segments, np.int64), 1 + j, 1 + (j + 1) % n_segments], axis=1)
    if not up:
        F = F[:, ::-1]
    return P, F, N, uv


def _check_round(radius, height, n_segments, n_stacks):
    r = as_scalar("radius", radius, lo=0.0, lo_open=True)
    h = as_scalar("height", height, lo=0.0, lo_open=True)
    ns, nt = as_positive_int("n_segments", n_segments), as_positive_int("n_stacks", n_stacks)
    if ns < 3:
        raise ValueError(f"`n_segments` must be >= 3; got {ns}")
    return r, h, ns, nt


def cylinder(radius=1.0, height=2.0, *, n_segments=32, n_stacks=1, caps=True):
    """A cylinder around the +y axis, centred at the origin.

    Parameters
    ----------
    radius, height : float
        Radius and height (> 0).
    n_segments, n_stacks : int
        Segments around the axis (>= 3) and along it.
    caps : bool
        Close the ends with flat disks (then the welded mesh is watertight).

    Returns
    -------
    Mesh
        Side ``p = (r cos f, y, -r sin f)``, ``u = f / (2 pi)``,
        ``v = (y + h/2) / h``, normals ``(cos f, 0, -sin f)``; caps with
        planar uv and normals +y / -y (rims split from the side).
    """
    r, h, ns, nt = _check_round(radius, height, n_segments, n_stacks)

    def surface(U, V):
        s, c = _sincos(2 * np.pi * U)
        N = np.stack([c, np.zeros_like(c), -s], axis=-1)
        P = r * N
        P[..., 1] = (V - 0.5) * h
        return P, N
    parts = [_grid(surface, ns, nt)]
    if caps:
        parts += [_disk(r, h / 2, ns, True), _disk(r, -h / 2, ns, False)]
    return _concat(parts)


def cone(radius=1.0, height=2.0, *, n_segments=32, n_stacks=1, cap=True):
    """A cone around the +y axis: base at y = -height/2, apex at +height/2.

    Parameters
    ----------
    radius, height : float
        Base radius and height (> 0).
    n_segments, n_stacks : int
        Segments around the axis (>= 3) and from base to apex.
    cap : bool
        Close the base with a disk.

    Returns
    -------
    Mesh
        Side ``p = ((1 - v) r cos f, -h/2 + v h, -(1 - v) r sin f)``,
        ``u = f / (2 pi)``; analytic normals ``(h cos f, r, -h sin f) / sqrt(h^2 + r^2)``,
        constant along each generator, so the apex is split into one vertex
        per segment column (each with its column's normal).
    """
    r, h, ns, nt = _check_round(radius, height, n_segments, n_stacks)
    k = 1.0 / np.hypot(h, r)

    def surface(U, V):
        s, c = _sincos(2 * np.pi * U)
        P = np.stack([(1 - V) * r * c, -h / 2 + V * h, -(1 - V) * r * s], axis=-1)
        P = np.where(V[..., None] == 1.0, np.array([0.0, h / 2, 0.0]), P)
        N = np.stack([h * c * k, np.full_like(c, r * k), -h * s * k], axis=-1)
        return P, N
    parts = [_grid(surface, ns, nt)]
    if cap:
        parts.append(_disk(r, -h / 2, ns, False))
    return _concat(parts)
