"""3D SDF primitives: sphere, box, rounded box, torus, capsule, capped cylinder,
capped cone, plane, slab, ellipsoid, octahedron.

Each factory returns an :class:`~cgkit.implicit.sdf.SDF` node. All are exact
signed distances (``exact=True``, Lipschitz 1) except the ellipsoid, which is a
Lipschitz-1 bound. Axis-symmetric primitives have their axis along z. Formulas
follow Inigo Quilez's distance-function notes, re-derived here.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_scalar, as_vector
from .sdf import SDF

__all__ = ["sphere", "box", "rounded_box", "torus", "capsule", "capped_cylinder", "capped_cone",
           "plane", "slab", "ellipsoid", "octahedron"]

_INV_SQRT3 = 0.57735026918962576


def _norm(p):
    return np.sqrt(p[:, 0] * p[:, 0] + p[:, 1] * p[:, 1] + p[:, 2] * p[:, 2])


class Sphere(SDF):
    def __init__(self, radius, center):
        self.radius, self.center = radius, center
        super().__init__(exact=True, lipschitz=1.0, aabb=(center - radius, center + radius))

    def _np(self, p):
        return _norm(p - self.center) - self.radius

    def _grad(self, p):
        d = p - self.center
        n = _norm(d)
        safe = np.where(n > 0, n, 1.0)
        g = d / safe[:, None]
        g[n == 0] = (0.0, 0.0, 1.0)  # the centre: any unit vector; documented fallback
        return n - self.radius, g

    def _emit(self, g, x, y, z):
        cx, cy, cz, r = g.const(*self.center, self.radius)
        return g.let(f"math.sqrt(({x} - {cx}) * ({x} - {cx}) + ({y} - {cy}) * ({y} - {cy})"
                     f" + ({z} - {cz}) * ({z} - {cz})) - {r}")


def sphere(radius=1.0, center=(0.0, 0.0, 0.0)) -> SDF:
    """Sphere of ``radius`` about ``center``: ``|p - c| - r`` (exact).

    Parameters
    ----------
    radius : float
        Positive radius.
    center : array_like, shape (3,)

    Returns
    -------
    SDF
        Exact; analytic gradient ``(p - c) / |p - c|``.

    Examples
    --------
    >>> from cgkit.implicit import sphere
    >>> float(sphere(2.0)([[3.0, 0.0, 0.0]])[0])
    1.0
    """
    return Sphere(as_scalar("radius", radius, lo=0.0, lo_open=True), as_vector("center", center))


def _box_np(q):
    """Distance formula of an origin-centred box given q = |p| - b."""
    m = np.maximum(q, 0.0)
    return _norm(m) + np.minimum(np.maximum(np.maximum(q[:, 0], q[:, 1]), q[:, 2]), 0.0)


def _box_emit(g, qx, qy, qz):
    mx, my, mz = (g.let(f"max({q}, 0.0)") for q in (qx, qy, qz))
    return g.let(f"math.sqrt({mx} * {mx} + {my} * {my} + {mz} * {mz})"
                 f" + min(max(max({qx}, {qy}), {qz}), 0.0)")


class Box(SDF):
    def __init__(self, half_size, center, radius=0.0):
        self.half_size, self.center, self.radius = half_size, center, radius
        super().__init__(exact=True, lipschitz=1.0, aabb=(center - half_size, center + half_size))

    def _np(self, p):
        q = np.abs(p - self.center) - self.half_size + self.radius
        return _box_np(q) - self.radius

    def _emit(self, g, x, y, z):
        b = g.const(*self.half_size)
        c = g.const(*self.center)
        r = g.const(self.radius)
        q = [g.let(f"abs({v} - {cc}) - {bb} + {r}") for v, cc, bb in zip((x, y, z), c, b)]
        return g.let(f"{_box_emit(g, *q)} - {r}")


def box(half_size=(1.0, 1.0, 1.0), center=(0.0, 0.0, 0.0)) -> SDF:
    """Axis-aligned box with half extents ``half_size`` about ``center`` (exact).

    Parameters
    ----------
    half_size : float or array_like, shape (3,)
        Positive half extents (a scalar gives a cube).
    center : array_like, shape (3,)

    Notes
    -----
    With ``q = |p - c| - b``: ``f = |max(q, 0)| + min(max(q_x, q_y, q_z), 0)``.
    """
    b = np.full(3, as_scalar("half_size", half_size)) if np.ndim(half_size) == 0 \
        else as_vector("half_size", half_size)
    if np.any(b <= 0):
        raise ValueError(f"`half_size` must be positive; got {b.tolist()}")
    return Box(b, as_vector("center", center))


def rounded_box(half_size=(1.0, 1.0, 1.0), radius=0.1, center=(0.0, 0.0, 0.0)) -> SDF:
    """Box with edges and corners rounded by ``radius`` (exact), same outer extents.

    Parameters
    ----------
    half_size : float or array_like, shape (3,)
        Half extents of the rounded box (including the rounding).
    radius : float
        Rounding radius, ``0 <= radius <= min(half_size)``.
    center : array_like, shape (3,)

    Notes
    -----
    The box with half extents ``b - r`` offset outward by ``r``.
    """
    b = box(half_size).half_size
    r = as_scalar("radius", radius, lo=0.0)
    if r > b.min():
        raise ValueError(f"`radius` must be <= min(half_size) = {b.min()}; got {r}")
    return Box(b, as_vector("center", center), r)


class Torus(SDF):
    def __init__(self, major, minor):
        self.major, self.minor = major, minor
        e = major + minor
        super().__init__(exact=minor <= major, lipschitz=1.0,
                         aabb=((-e, -e, -minor), (e, e, minor)), exterior_exact=True)

    def _np(self, p):
        qx = np.sqrt(p[:, 0] * p[:, 0] + p[:, 1] * p[:, 1]) - self.major
        return np.sqrt(qx * qx + p[:, 2] * p[:, 2]) - self.minor

    def _emit(self, g, x, y, z):
        big, r = g.const(self.major, self.minor)
        qx = g.let(f"math.sqrt({x} * {x} + {y} * {y}) - {big}")
        return g.let(f"math.sqrt({qx} * {qx} + {z} * {z}) - {r}")


def torus(major_radius=1.0, minor_radius=0.25) -> SDF:
    """Torus about the z axis: tube of ``minor_radius`` around a circle of ``major_radius``.

    Notes
    -----
    ``f = |(sqrt(x^2 + y^2) - R, z)| - r``; exact for ``r <= R`` (a ring torus).
    A spindle torus (``r > R``) is exact outside only (``exact=False``).
    """
    return Torus(as_scalar("major_radius", major_radius, lo=0.0, lo_open=True),
                 as_scalar("minor_radius", minor_radius, lo=0.0, lo_open=True))


class Capsule(SDF):
    def __init__(self, a, b, radius):
        self.a, self.b, self.radius = a, b, radius
        ba = b - a
        bb = float(ba @ ba)
        self.inv_bb = 1.0 / bb if bb > 0 else 0.0  # a == b: a sphere (h = 0)
        super().__init__(exact=True, lipschitz=1.0,
                         aabb=(np.minimum(a, b) - radius, np.maximum(a, b) + radius))

    def _np(self, p):
        pa = p - self.a
        ba = self.b - self.a
        h = np.clip((pa @ ba) * self.inv_bb, 0.0, 1.0)
        return _norm(pa - h[:, None] * ba) - self.radius

    def _emit(self, g, x, y, z):
        ax, ay, az = g.const(*self.a)
        bx, by, bz = g.const(*(self.b - self.a))
        ib, r = g.const(self.inv_bb, self.radius)
        px, py, pz = g.let(f"{x} - {ax}"), g.let(f"{y} - {ay}"), g.let(f"{z} - {az}")
        h = g.let(f"min(max(({px} * {bx} + {py} * {by} + {pz} * {bz}) * {ib}, 0.0), 1.0)")
        dx, dy, dz = g.let(f"{px} - {h} * {bx}"), g.let(f"{py} - {h} * {by}"), g.let(f"{pz} - {h} * {bz}")
        return g.let(f"math.sqrt({dx} * {dx} + {dy} * {dy} + {dz} * {dz}) - {r}")


def capsule(a=(0.0, 0.0, -1.0), b=(0.0, 0.0, 1.0), radius=0.5) -> SDF:
    """Capsule: all points within ``radius`` of the segment ``a``-``b`` (exact).

    Notes
    -----
    ``h = clamp((p - a).(b - a) / |b - a|^2, 0, 1)``, ``f = |p - a - h (b - a)| - r``.
    ``a == b`` is allowed and gives a sphere (h = 0).
    """
    return Capsule(as_vector("a", a), as_vector("b", b), as_scalar("radius", radius, lo=0.0, lo_open=True))


class CappedCylinder(SDF):
    def __init__(self, radius, half_height):
        self.radius, self.half_height = radius, half_height
        super().__init__(exact=True, lipschitz=1.0,
                         aabb=((-radius, -radius, -half_height), (radius, radius, half_height)))

    def _np(self, p):
        dx = np.sqrt(p[:, 0] * p[:, 0] + p[:, 1] * p[:, 1]) - self.radius
        dy = np.abs(p[:, 2]) - self.half_height
        mx, my = np.maximum(dx, 0.0), np.maximum(dy, 0.0)
        return np.minimum(np.maximum(dx, dy), 0.0) + np.sqrt(mx * mx + my * my)

    def _emit(self, g, x, y, z):
        r, h = g.const(self.radius, self.half_height)
        dx = g.let(f"math.sqrt({x} * {x} + {y} * {y}) - {r}")
        dy = g.let(f"abs({z}) - {h}")
        mx, my = g.let(f"max({dx}, 0.0)"), g.let(f"max({dy}, 0.0)")
        return g.let(f"min(max({dx}, {dy}), 0.0) + math.sqrt({mx} * {mx} + {my} * {my})")


def capped_cylinder(radius=1.0, half_height=1.0) -> SDF:
    """Cylinder about the z axis, ``|z| <= half_height``, with flat caps (exact).

    Notes
    -----
    ``d = (sqrt(x^2 + y^2) - r, |z| - h)``; ``f = min(max(d), 0) + |max(d, 0)|``.
    """
    return CappedCylinder(as_scalar("radius", radius, lo=0.0, lo_open=True),
                          as_scalar("half_height", half_height, lo=0.0, lo_open=True))


class CappedCone(SDF):
    def __init__(self, half_height, r1, r2):
        self.h, self.r1, self.r2 = half_height, r1, r2
        m = max(r1, r2)
        super().__init__(exact=True, lipschitz=1.0, aabb=((-m, -m, -half_height), (m, m, half_height)))

    def _np(self, p):
        h, r1, r2 = self.h, self.r1, self.r2
        qx = np.sqrt(p[:, 0] * p[:, 0] + p[:, 1] * p[:, 1])
        qy = p[:, 2]
        k2x, k2y = r2 - r1, 2.0 * h
        cax = qx - np.minimum(qx, np.where(qy < 0.0, r1, r2))
        cay = np.abs(qy) - h
        t = np.clip(((r2 - qx) * k2x + (h - qy) * k2y) / (k2x * k2x + k2y * k2y), 0.0, 1.0)
        cbx = qx - r2 + k2x * t
        cby = qy - h + k2y * t
        s = np.where((cbx < 0.0) & (cay < 0.0), -1.0, 1.0)
        return s * np.sqrt(np.minimum(cax * cax + cay * cay, cbx * cbx + cby * cby))

    def _emit(self, g, x, y, z):
        h, r1, r2 = g.const(self.h, self.r1, self.r2)
        qx = g.let(f"math.sqrt({x} * {x} + {y} * {y})")
        k2x, k2y = g.let(f"{r2} - {r1}"), g.let(f"2.0 * {h}")
        cax = g.let(f"{qx} - min({qx}, {r1} if {z} < 0.0 else {r2})")
        cay = g.let(f"abs({z}) - {h}")
        t = g.let(f"min(max((({r2} - {qx}) * {k2x} + ({h} - {z}) * {k2y})"
                  f" / ({k2x} * {k2x} + {k2y} * {k2y}), 0.0), 1.0)")
        cbx, cby = g.let(f"{qx} - {r2} + {k2x} * {t}"), g.let(f"{z} - {h} + {k2y} * {t}")
        s = g.let(f"-1.0 if ({cbx} < 0.0 and {cay} < 0.0) else 1.0")
        return g.let(f"{s} * math.sqrt(min({cax} * {cax} + {cay} * {cay}, {cbx} * {cbx} + {cby} * {cby}))")


def capped_cone(half_height=1.0, bottom_radius=1.0, top_radius=0.0) -> SDF:
    """Truncated cone about the z axis between z = -h (``bottom_radius``) and z = +h (exact).

    Notes
    -----
    In the meridian half-plane q = (sqrt(x^2 + y^2), z) the distance is the
    smaller of the distance to the caps, ``ca``, and to the slanted side
    segment from (r2, h) to (r1, -h), ``cb``; the sign is negative when q lies
    below the side line and between the caps.
    """
    h = as_scalar("half_height", half_height, lo=0.0, lo_open=True)
    r1 = as_scalar("bottom_radius", bottom_radius, lo=0.0)
    r2 = as_scalar("top_radius", top_radius, lo=0.0)
    if r1 == 0.0 and r2 == 0.0:
        raise ValueError("`bottom_radius` and `top_radius` must not both be zero")
    return CappedCone(h, r1, r2)


class Plane(SDF):
    def __init__(self, normal, offset):
        self.normal, self.offset = normal, offset
        super().__init__(exact=True, lipschitz=1.0, aabb=None)

    def _np(self, p):
        return p @ self.normal - self.offset

    def _grad(self, p):
        return self._np(p), np.broadcast_to(self.normal, p.shape).copy()

    def _emit(self, g, x, y, z):
        nx, ny, nz, o = g.const(*self.normal, self.offset)
        return g.let(f"{x} * {nx} + {y} * {ny} + {z} * {nz} - {o}")


def _unit(name, v):
    v = as_vector(name, v)
    n = float(np.linalg.norm(v))
    if n == 0.0:
        raise ValueError(f"`{name}` must have non-zero length")
    return v / n


def plane(normal=(0.0, 0.0, 1.0), point=(0.0, 0.0, 0.0)) -> SDF:
    """Half-space below the plane through ``point`` with outward ``normal`` (exact).

    Notes
    -----
    ``f = n.(p - point)`` with n normalized: negative on the side opposite the normal.
    Unbounded (``aabb`` is None).
    """
    n = _unit("normal", normal)
    return Plane(n, float(n @ as_vector("point", point)))


class Slab(SDF):
    def __init__(self, normal, offset, half):
        self.normal, self.offset, self.half = normal, offset, half
        super().__init__(exact=True, lipschitz=1.0, aabb=None)

    def _np(self, p):
        return np.abs(p @ self.normal - self.offset) - self.half

    def _emit(self, g, x, y, z):
        nx, ny, nz, o, t = g.const(*self.normal, self.offset, self.half)
        return g.let(f"abs({x} * {nx} + {y} * {ny} + {z} * {nz} - {o}) - {t}")


def slab(normal=(0.0, 0.0, 1.0), thickness=1.0, point=(0.0, 0.0, 0.0)) -> SDF:
    """The layer of ``thickness`` between two planes with ``normal``, centred on ``point`` (exact).

    Notes
    -----
    ``f = |n.(p - point)| - thickness / 2``. Unbounded (``aabb`` is None).
    """
    n = _unit("normal", normal)
    t = as_scalar("thickness", thickness, lo=0.0, lo_open=True)
    return Slab(n, float(n @ as_vector("point", point)), 0.5 * t)


class Ellipsoid(SDF):
    def __init__(self, radii):
        self.radii = radii
        super().__init__(exact=False, lipschitz=1.0, aabb=(-radii, radii))

    def _np(self, p):
        return self.radii.min() * (_norm(p / self.radii) - 1.0)

    def _emit(self, g, x, y, z):
        a, b, c, m = g.const(*self.radii, self.radii.min())
        return g.let(f"{m} * (math.sqrt(({x} / {a}) * ({x} / {a}) + ({y} / {b}) * ({y} / {b})"
                     f" + ({z} / {c}) * ({z} / {c})) - 1.0)")


def ellipsoid(radii=(1.0, 0.5, 0.25)) -> SDF:
    """Axis-aligned ellipsoid with semi-axes ``radii`` (a bound, not exact).

    Notes
    -----
    ``f = min(r) (|p / r| - 1)``. Its gradient is ``min(r) (p / r^2) / |p / r|``,
    whose length is at most 1, so f is 1-Lipschitz, vanishes exactly on the
    ellipsoid and has the right sign: ``|f(p)| <= d(p)``. It equals the true
    distance only for a sphere.
    """
    r = as_vector("radii", radii)
    if np.any(r <= 0):
        raise ValueError(f"`radii` must be positive; got {r.tolist()}")
    return Ellipsoid(r)


class Octahedron(SDF):
    def __init__(self, size):
        self.size = size
        super().__init__(exact=True, lipschitz=1.0, aabb=((-size,) * 3, (size,) * 3))

    def _np(self, p):
        s = self.size
        a = np.abs(p)
        x, y, z = a[:, 0], a[:, 1], a[:, 2]
        m = x + y + z - s
        c1 = 3.0 * x < m
        c2 = ~c1 & (3.0 * y < m)
        c3 = ~c1 & ~c2 & (3.0 * z < m)
        qx = np.where(c1, x, np.where(c2, y, z))
        qy = np.where(c1, y, np.where(c2, z, x))
        qz = np.where(c1, z, np.where(c2, x, y))
        k = np.clip(0.5 * (qz - qy + s), 0.0, s)
        d = np.sqrt(qx * qx + (qy - s + k) * (qy - s + k) + (qz - k) * (qz - k))
        return np.where(c1 | c2 | c3, d, m * _INV_SQRT3)

    def _emit(self, g, x, y, z):
        s = g.const(self.size)
        ax, ay, az = g.let(f"abs({x})"), g.let(f"abs({y})"), g.let(f"abs({z})")
        m = g.let(f"{ax} + {ay} + {az} - {s}")
        qx, qy, qz, d = g.var(), g.var(), g.var(), g.var()
        for i, (cond, (u, v, w)) in enumerate(((f"3.0 * {ax} < {m}", (ax, ay, az)),
                                               (f"3.0 * {ay} < {m}", (ay, az, ax)),
                                               (f"3.0 * {az} < {m}", (az, ax, ay)))):
            g.line(f"{'if' if i == 0 else 'elif'} {cond}:")
            g.line(f"    {qx}, {qy}, {qz} = {u}, {v}, {w}")
        g.line("else:")
        g.line(f"    {qx}, {qy}, {qz} = 0.0, 0.0, 0.0")
        k = g.let(f"min(max(0.5 * ({qz} - {qy} + {s}), 0.0), {s})")
        g.line(f"if 3.0 * {ax} < {m} or 3.0 * {ay} < {m} or 3.0 * {az} < {m}:")
        g.line(f"    {d} = math.sqrt({qx} * {qx} + ({qy} - {s} + {k}) * ({qy} - {s} + {k})"
               f" + ({qz} - {k}) * ({qz} - {k}))")
        g.line("else:")
        g.line(f"    {d} = {m} * {_INV_SQRT3!r}")
        return d


def octahedron(size=1.0) -> SDF:
    """Regular octahedron ``|x| + |y| + |z| <= size`` (exact).

    Notes
    -----
    Outside the region where the nearest feature is the face (``3 |p|_i < m``
    for no i, ``m = |x| + |y| + |z| - s``) the distance is the plane distance
    ``m / sqrt(3)``; otherwise it is the distance to the nearest edge segment,
    found after permuting the coordinates so that the relevant one comes first.
    """
    return Octahedron(as_scalar("size", size, lo=0.0, lo_open=True))
