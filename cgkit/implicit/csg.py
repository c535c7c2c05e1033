"""Constructive solid geometry on SDFs: union, intersection, difference and their
smooth (polynomial smooth-min) versions.

Exactness: ``min``/``max`` of exact distances are exact only on one side (a
union is exact outside, an intersection is exact inside), so these nodes are
flagged ``exact=False``; their Lipschitz constant is the largest of the
children's and they vanish exactly on the combined surface, so they are bounds.
The smooth operators are bounds too (their partial derivatives with respect to
the operands are non-negative and sum to one).
"""

from __future__ import annotations

import numpy as np

from .._validate import as_scalar
from .sdf import SDF, check_sdf

__all__ = ["union", "intersection", "difference", "smooth_union", "smooth_intersection",
           "smooth_difference"]


def _box_union(boxes):
    if any(b is None for b in boxes):
        return None
    return np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)


def _box_intersection(boxes):
    boxes = [b for b in boxes if b is not None]
    if not boxes:
        return None
    lo, hi = np.max([b[0] for b in boxes], axis=0), np.min([b[1] for b in boxes], axis=0)
    return lo, np.maximum(hi, lo)  # an empty intersection collapses to a point box


class Combine(SDF):
    """n-ary min (union), max (intersection) or max(a, -b, ...) (difference)."""

    def __init__(self, mode, children):
        self.mode = mode
        L = max(c.lipschitz for c in children)
        boxes = [c.aabb for c in children]
        if mode == "union":
            aabb, ext = _box_union(boxes), all(c.exterior_exact for c in children)
        elif mode == "intersection":
            aabb, ext = _box_intersection(boxes), False
        else:
            aabb, ext = children[0].aabb, False
        super().__init__(children, exact=False, lipschitz=L, aabb=aabb, exterior_exact=ext)

    def _np(self, p):
        vals = [c._np(p) for c in self.children]
        if self.mode == "union":
            return np.minimum.reduce(vals)
        if self.mode == "intersection":
            return np.maximum.reduce(vals)
        return np.maximum.reduce([vals[0]] + [-v for v in vals[1:]])

    def _grad(self, p):
        parts = [c._grad(p) for c in self.children]
        if any(q is None for q in parts):
            return None
        vals = np.stack([v if i == 0 or self.mode != "difference" else -v for i, (v, _) in enumerate(parts)])
        grads = np.stack([gr if i == 0 or self.mode != "difference" else -gr
                          for i, (_, gr) in enumerate(parts)])
        pick = vals.argmin(0) if self.mode == "union" else vals.argmax(0)
        idx = np.arange(p.shape[0])
        return vals[pick, idx], grads[pick, idx]

    def _emit(self, g, x, y, z):
        vals = [c._emit(g, x, y, z) for c in self.children]
        if self.mode == "difference":
            vals = [vals[0]] + [f"-{v}" for v in vals[1:]]
        fn = "min" if self.mode == "union" else "max"
        return g.let(f"{fn}({', '.join(vals)})")


def _children(name, shapes):
    if len(shapes) == 0:
        raise ValueError(f"`{name}` needs at least one SDF")
    return [check_sdf(f"{name}[{i}]", s) for i, s in enumerate(shapes)]


def union(*shapes) -> SDF:
    """Union of solids: ``min(f_1, ..., f_n)``.

    Returns
    -------
    SDF
        A bound (exact outside the union); Lipschitz ``max L_i``.
    """
    ch = _children("shapes", shapes)
    return ch[0] if len(ch) == 1 else Combine("union", ch)


def intersection(*shapes) -> SDF:
    """Intersection of solids: ``max(f_1, ..., f_n)`` (a bound, exact inside)."""
    ch = _children("shapes", shapes)
    return ch[0] if len(ch) == 1 else Combine("intersection", ch)


def difference(shape, *others) -> SDF:
    """``shape`` minus the union of ``others``: ``max(f, -g_1, ..., -g_n)`` (a bound)."""
    ch = _children("shapes", (shape,) + others)
    return ch[0] if len(ch) == 1 else Combine("difference", ch)


class Smooth(SDF):
    """Quadratic polynomial smooth min / max of two operands."""

    def __init__(self, mode, a, b, k):
        self.mode, self.k = mode, k
        L = max(a.lipschitz, b.lipschitz)
        aabb = None
        if a.exact and b.exact:
            # The blend adds material only where min(f_a, f_b) <= k / 4.
            base = _box_union([a.aabb, b.aabb]) if mode == "union" else (
                _box_intersection([a.aabb, b.aabb]) if mode == "intersection" else a.aabb)
            if base is not None and mode == "union":
                base = (base[0] - 0.25 * k, base[1] + 0.25 * k)
            aabb = base
        elif mode != "union":
            aabb = _box_intersection([a.aabb, b.aabb]) if mode == "intersection" else a.aabb
        super().__init__((a, b), exact=False, lipschitz=L, aabb=aabb)

    def _np(self, p):
        a = self.children[0]._np(p)
        b = self.children[1]._np(p)
        k = self.k
        if self.mode == "difference":
            b = -b
        if self.mode == "union":
            m = np.minimum(a, b)
        else:
            m = np.maximum(a, b)
        if k == 0.0:
            return m
        h = np.maximum(k - np.abs(a - b), 0.0) / k
        return m - h * h * k * 0.25 if self.mode == "union" else m + h * h * k * 0.25

    def _emit(self, g, x, y, z):
        a = self.children[0]._emit(g, x, y, z)
        b = self.children[1]._emit(g, x, y, z)
        if self.mode == "difference":
            b = g.let(f"-{b}")
        k = g.const(self.k)
        m = g.let(f"{'min' if self.mode == 'union' else 'max'}({a}, {b})")
        d, h = g.var(), g.var()
        sign = "-" if self.mode == "union" else "+"
        g.line(f"if {k} > 0.0:")
        g.line(f"    {h} = max({k} - abs({a} - {b}), 0.0) / {k}")
        g.line(f"    {d} = {m} {sign} {h} * {h} * {k} * 0.25")
        g.line("else:")
        g.line(f"    {d} = {m}")
        return d


def _smooth(mode, a, b, k):
    check_sdf("a", a)
    check_sdf("b", b)
    return Smooth(mode, a, b, as_scalar("k", k, lo=0.0))


def smooth_union(a, b, k=0.1) -> SDF:
    """Smooth union with blend width ``k`` (quadratic polynomial smooth-min).

    Parameters
    ----------
    a, b : SDF
    k : float
        Blend width, ``k >= 0``. ``k = 0`` is the hard union.

    Notes
    -----
    ``h = max(k - |a - b|, 0) / k``, ``f = min(a, b) - h^2 k / 4``. Where
    ``|a - b| >= k`` (in particular everywhere as k -> 0) h is exactly 0 and the
    result is exactly ``min(a, b)``; the largest deviation, at ``a = b``, is
    ``k / 4``. Both partial derivatives lie in [0, 1] and sum to 1, so the
    Lipschitz constant is ``max(L_a, L_b)`` (a bound, not exact).
    """
    return _smooth("union", a, b, k)


def smooth_intersection(a, b, k=0.1) -> SDF:
    """Smooth intersection: ``max(a, b) + h^2 k / 4`` (see :func:`smooth_union`)."""
    return _smooth("intersection", a, b, k)


def smooth_difference(a, b, k=0.1) -> SDF:
    """Smooth difference ``a - b``: the smooth intersection of ``a`` and ``-b``."""
    return _smooth("difference", a, b, k)
