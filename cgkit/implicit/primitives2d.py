"""2D SDF primitives (circle, rectangle, polygon) and their lifts to 3D (extrude, revolve).

2D nodes take points of shape (N, 2) and are negative inside. All three
primitives are exact; extrusion and revolution of an exact profile are exact.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_points, as_scalar, as_vector
from .sdf import SDF, SDF2, check_sdf

__all__ = ["circle", "rectangle", "polygon", "extrude", "revolve"]


class Circle(SDF2):
    def __init__(self, radius, center):
        self.radius, self.center = radius, center
        super().__init__(exact=True, lipschitz=1.0, aabb=(center - radius, center + radius))

    def _np(self, p):
        d = p - self.center
        return np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]) - self.radius

    def _emit(self, g, x, y):
        cx, cy, r = g.const(*self.center, self.radius)
        return g.let(f"math.sqrt(({x} - {cx}) * ({x} - {cx}) + ({y} - {cy}) * ({y} - {cy})) - {r}")


def circle(radius=1.0, center=(0.0, 0.0)) -> SDF2:
    """Disc of ``radius`` about ``center`` (exact): ``|p - c| - r``."""
    return Circle(as_scalar("radius", radius, lo=0.0, lo_open=True), as_vector("center", center, 2))


class Rectangle(SDF2):
    def __init__(self, half_size, center):
        self.half_size, self.center = half_size, center
        super().__init__(exact=True, lipschitz=1.0, aabb=(center - half_size, center + half_size))

    def _np(self, p):
        q = np.abs(p - self.center) - self.half_size
        m = np.maximum(q, 0.0)
        return np.sqrt(m[:, 0] * m[:, 0] + m[:, 1] * m[:, 1]) + np.minimum(np.maximum(q[:, 0], q[:, 1]), 0.0)

    def _emit(self, g, x, y):
        bx, by, cx, cy = g.const(*self.half_size, *self.center)
        qx, qy = g.let(f"abs({x} - {cx}) - {bx}"), g.let(f"abs({y} - {cy}) - {by}")
        mx, my = g.let(f"max({qx}, 0.0)"), g.let(f"max({qy}, 0.0)")
        return g.let(f"math.sqrt({mx} * {mx} + {my} * {my}) + min(max({qx}, {qy}), 0.0)")


def rectangle(half_size=(1.0, 1.0), center=(0.0, 0.0)) -> SDF2:
    """Axis-aligned rectangle with half extents ``half_size`` (exact)."""
    b = np.full(2, as_scalar("half_size", half_size)) if np.ndim(half_size) == 0 \
        else as_vector("half_size", half_size, 2)
    if np.any(b <= 0):
        raise ValueError(f"`half_size` must be positive; got {b.tolist()}")
    return Rectangle(b, as_vector("center", center, 2))


class Polygon(SDF2):
    def __init__(self, vertices):
        self.vertices = vertices
        super().__init__(exact=True, lipschitz=1.0, aabb=(vertices.min(0), vertices.max(0)))

    def _np(self, p):
        v = self.vertices
        x, y = p[:, 0], p[:, 1]
        d = (x - v[0, 0]) ** 2 + (y - v[0, 1]) ** 2
        s = np.ones_like(x)
        n = len(v)
        for i in range(n):
            j = i - 1 if i > 0 else n - 1
            ex, ey = v[j, 0] - v[i, 0], v[j, 1] - v[i, 1]
            wx, wy = x - v[i, 0], y - v[i, 1]
            t = np.clip((wx * ex + wy * ey) / (ex * ex + ey * ey), 0.0, 1.0)
            bx, by = wx - ex * t, wy - ey * t
            d = np.minimum(d, bx * bx + by * by)
            c1, c2, c3 = y >= v[i, 1], y < v[j, 1], ex * wy > ey * wx
            flip = (c1 & c2 & c3) | (~c1 & ~c2 & ~c3)
            s = np.where(flip, -s, s)
        return s * np.sqrt(d)

    def _emit(self, g, x, y):
        n = len(self.vertices)
        base = len(g.consts)
        g.const(*self.vertices.reshape(-1))
        d, s, i, j = g.var("d"), g.var("s"), g.var("i"), g.var("j")
        g.line(f"{d} = ({x} - c[{base}]) ** 2 + ({y} - c[{base + 1}]) ** 2")
        g.line(f"{s} = 1.0")
        g.line(f"{j} = {n - 1}")
        g.line(f"for {i} in range({n}):")
        g.indent += 1
        vix, viy = g.let(f"c[{base} + 2 * {i}]"), g.let(f"c[{base} + 2 * {i} + 1]")
        ex, ey = g.let(f"c[{base} + 2 * {j}] - {vix}"), g.let(f"c[{base} + 2 * {j} + 1] - {viy}")
        wx, wy = g.let(f"{x} - {vix}"), g.let(f"{y} - {viy}")
        t = g.let(f"min(max(({wx} * {ex} + {wy} * {ey}) / ({ex} * {ex} + {ey} * {ey}), 0.0), 1.0)")
        bx, by = g.let(f"{wx} - {ex} * {t}"), g.let(f"{wy} - {ey} * {t}")
        g.line(f"{d} = min({d}, {bx} * {bx} + {by} * {by})")
        c1, c2 = g.let(f"{y} >= {viy}"), g.let(f"{y} < c[{base} + 2 * {j} + 1]")
        c3 = g.let(f"{ex} * {wy} > {ey} * {wx}")
        g.line(f"if ({c1} and {c2} and {c3}) or ((not {c1}) and (not {c2}) and (not {c3})):")
        g.line(f"    {s} = -{s}")
        g.line(f"{j} = {i}")
        g.indent -= 1
        return g.let(f"{s} * math.sqrt({d})")


def polygon(vertices) -> SDF2:
    """Simple polygon with the given vertices, in either winding (exact).

    Parameters
    ----------
    vertices : array_like, shape (M, 2)
        At least 3 vertices; consecutive vertices (cyclically) must differ.

    Notes
    -----
    Unsigned distance: the minimum over edges of the distance to the edge
    segment. Sign: a crossing-number test along +x (the edge straddles the
    point's y and the point is on its left), so self-intersecting polygons use
    the even-odd rule. The vertex count is part of the tree's structure (a
    polygon with another count compiles another fused kernel).
    """
    v = as_points("vertices", vertices, 2)
    if len(v) < 3:
        raise ValueError(f"`vertices` must hold at least 3 points; got {len(v)}")
    if np.any(np.all(v == np.roll(v, 1, axis=0), axis=1)):
        raise ValueError("`vertices` must not repeat a vertex consecutively (zero-length edge)")
    return Polygon(v)


class Extrude(SDF):
    def __init__(self, shape, half_height):
        self.half_height = half_height
        L = max(shape.lipschitz, 1.0)
        aabb = None if shape.aabb is None else (
            (*shape.aabb[0], -half_height), (*shape.aabb[1], half_height))
        super().__init__((shape,), exact=shape.exact, lipschitz=L, aabb=aabb)

    def _np(self, p):
        dx = self.children[0]._np(p[:, :2])
        dy = np.abs(p[:, 2]) - self.half_height
        mx, my = np.maximum(dx, 0.0), np.maximum(dy, 0.0)
        return np.minimum(np.maximum(dx, dy), 0.0) + np.sqrt(mx * mx + my * my)

    def _emit(self, g, x, y, z):
        h = g.const(self.half_height)
        dx = self.children[0]._emit(g, x, y)
        dy = g.let(f"abs({z}) - {h}")
        mx, my = g.let(f"max({dx}, 0.0)"), g.let(f"max({dy}, 0.0)")
        return g.let(f"min(max({dx}, {dy}), 0.0) + math.sqrt({mx} * {mx} + {my} * {my})")


def extrude(shape, half_height=1.0) -> SDF:
    """Extrude a 2D shape (in the xy plane) along z over ``|z| <= half_height``.

    Notes
    -----
    With ``d = (f2(x, y), |z| - h)``: ``f = min(max(d), 0) + |max(d, 0)|``; exact
    when the profile is exact, otherwise Lipschitz ``max(L2, 1)`` (the two
    components vary along orthogonal directions).
    """
    check_sdf("shape", shape, 2)
    return Extrude(shape, as_scalar("half_height", half_height, lo=0.0, lo_open=True))


class Revolve(SDF):
    def __init__(self, shape, offset):
        self.offset = offset
        aabb = None
        if shape.aabb is not None:
            (u0, v0), (u1, v1) = shape.aabb
            rmax = max(abs(u0 + offset), abs(u1 + offset))
            aabb = ((-rmax, -rmax, v0), (rmax, rmax, v1))
        super().__init__((shape,), exact=shape.exact, lipschitz=shape.lipschitz, aabb=aabb)

    def _np(self, p):
        q = np.empty((p.shape[0], 2))
        q[:, 0] = np.sqrt(p[:, 0] * p[:, 0] + p[:, 1] * p[:, 1]) - self.offset
        q[:, 1] = p[:, 2]
        return self.children[0]._np(q)

    def _emit(self, g, x, y, z):
        o = g.const(self.offset)
        u = g.let(f"math.sqrt({x} * {x} + {y} * {y}) - {o}")
        return self.children[0]._emit(g, u, z)


def revolve(shape, offset=0.0) -> SDF:
    """Revolve a 2D profile about the z axis.

    The profile's x coordinate is the distance from the axis minus ``offset``,
    its y coordinate is z: ``f(p) = f2(sqrt(x^2 + y^2) - offset, z)``.

    Notes
    -----
    Exact when the profile is exact and lies at non-negative radius
    (``x >= -offset`` in profile coordinates); a profile crossing the axis is
    cut there. The map p -> (r - offset, z) is 1-Lipschitz, so the profile's
    Lipschitz constant carries over.
    """
    check_sdf("shape", shape, 2)
    return Revolve(shape, as_scalar("offset", offset))
