"""Algebraic surfaces ``f(x, y, z) = 0`` from polynomials or callables.

A polynomial is a sum of monomials ``c x^i y^j z^k``; it evaluates fused like
any SDF node (its exponents are part of the kernel's structure, its
coefficients are parameters). ``normalize=True`` divides by the gradient's
length, ``f / |grad f|``: the first-order distance estimate. It is **not** an
exact distance and not a guaranteed bound (``lipschitz = inf``), so such
surfaces mesh densely. Sign convention as for SDFs: negative inside.

Note: the course notes' list of pros and cons swaps implicit and explicit
for "sampling" (they call explicit sampling hard); the point is the
opposite: implicit sampling (finding points on the surface) is the hard one,
which is why a distance estimate like ``f / |grad f|`` is useful.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from .._validate import as_scalar
from .sdf import SDF

__all__ = ["Polynomial", "polynomial", "heart_surface", "quartic_torus", "algebraic_sphere", "implicit_function"]


def _mul(a, b):
    out = {}
    for ea, ca in a.items():
        for eb, cb in b.items():
            e = (ea[0] + eb[0], ea[1] + eb[1], ea[2] + eb[2])
            out[e] = out.get(e, 0) + ca * cb
    return {e: c for e, c in out.items() if c != 0}


def _add(*polys):
    out = {}
    for p in polys:
        for e, c in p.items():
            out[e] = out.get(e, 0) + c
    return {e: c for e, c in out.items() if c != 0}


def _scale(p, s):
    return {e: c * s for e, c in p.items()}


def _pow(p, n):
    out = {(0, 0, 0): 1}
    for _ in range(n):
        out = _mul(out, p)
    return out


_X, _Y, _Z, _ONE = {(1, 0, 0): 1}, {(0, 1, 0): 1}, {(0, 0, 1): 1}, {(0, 0, 0): 1}


class Polynomial(SDF):
    """Polynomial implicit surface, optionally normalized by its gradient length."""

    def __init__(self, exponents, coefficients, normalize, aabb=None):
        self.exponents = exponents
        self.coefficients = coefficients
        self.normalize = normalize
        super().__init__(exact=False, lipschitz=np.inf, aabb=aabb)

    def _terms(self):
        """Monomials of f and of its three partial derivatives: lists of (exps, coefs)."""
        out = [(self.exponents, self.coefficients)]
        for a in range(3):
            keep = self.exponents[:, a] > 0
            e = self.exponents[keep].copy()
            c = self.coefficients[keep] * e[:, a]
            e[:, a] -= 1
            out.append((e, c))
        return out

    def _values(self, p):
        x, y, z = p[:, 0], p[:, 1], p[:, 2]
        vals = []
        for e, c in self._terms():
            v = np.zeros(p.shape[0])
            for (i, j, k), cc in zip(e, c):
                v = v + cc * (x ** int(i)) * (y ** int(j)) * (z ** int(k))
            vals.append(v)
        return vals

    def _np(self, p):
        f, gx, gy, gz = self._values(p)
        if not self.normalize:
            return f
        g = np.sqrt(gx * gx + gy * gy + gz * gz)
        return np.where(g > 0, f / np.where(g > 0, g, 1.0), f)

    def _grad(self, p):
        if self.normalize:
            return None
        f, gx, gy, gz = self._values(p)
        return f, np.stack([gx, gy, gz], axis=1)

    def _emit(self, g, x, y, z):
        names = []
        for e, c in self._terms():
            acc = g.let("0.0")
            for (i, j, k), cc in zip(e, c):
                cn = g.const(cc)
                g.line(f"{acc} = {acc} + {cn} * {x} ** {int(i)} * {y} ** {int(j)} * {z} ** {int(k)}")
            names.append(acc)
            if not self.normalize:
                break
        if not self.normalize:
            return names[0]
        f, gx, gy, gz = names
        n = g.let(f"math.sqrt({gx} * {gx} + {gy} * {gy} + {gz} * {gz})")
        return g.let(f"{f} / {n} if {n} > 0.0 else {f}")


def polynomial(terms, *, normalize: bool = True, aabb=None) -> Polynomial:
    """A polynomial implicit surface from ``{(i, j, k): coefficient}`` monomials.

    Parameters
    ----------
    terms : dict of (int, int, int) to float
        Monomial exponents and coefficients: ``f = sum c x^i y^j z^k``.
    normalize : bool
        Return ``f / |grad f|`` (first-order distance estimate; f itself where
        the gradient vanishes) instead of f.
    aabb : ((3,), (3,)), optional
        A box known to contain the solid ``{f <= 0}``.

    Returns
    -------
    Polynomial
        ``exact=False``, ``lipschitz=inf`` (neither f nor ``f / |grad f|`` is a
        distance bound in general).
    """
    if not isinstance(terms, dict) or not terms:
        raise TypeError("`terms` must be a non-empty dict {(i, j, k): coefficient}")
    exps, coefs = [], []
    for e, c in terms.items():
        if not (isinstance(e, tuple) and len(e) == 3 and all(isinstance(v, (int, np.integer)) and v >= 0
                                                           for v in e)):
            raise ValueError(f"`terms` keys must be 3 non-negative integer exponents; got {e!r}")
        exps.append(e)
        coefs.append(as_scalar("terms", float(c)))
    return Polynomial(np.array(exps, dtype=np.int64), np.array(coefs), bool(normalize), aabb)


def heart_surface(*, normalize: bool = True) -> Polynomial:
    """The heart surface ``(x^2 + 9/4 y^2 + z^2 - 1)^3 - x^2 z^3 - 9/80 y^2 z^3 = 0``.

    Notes
    -----
    z is up; negative inside. Expanded exactly (rational arithmetic) into monomials.
    """
    q = _add(_mul(_X, _X), _scale(_mul(_Y, _Y), Fraction(9, 4)), _mul(_Z, _Z), _scale(_ONE, -1))
    z3 = _pow(_Z, 3)
    f = _add(_pow(q, 3), _scale(_mul(_mul(_X, _X), z3), -1), _scale(_mul(_mul(_Y, _Y), z3), Fraction(-9, 80)))
    return polynomial({e: float(c) for e, c in f.items()}, normalize=normalize,
                      aabb=((-1.25, -0.8, -1.05), (1.25, 0.8, 1.3)))


def quartic_torus(major_radius=1.0, minor_radius=0.25, *, normalize: bool = True) -> Polynomial:
    """Torus about z as the quartic ``(|p|^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + y^2) = 0``."""
    R = as_scalar("major_radius", major_radius, lo=0.0, lo_open=True)
    r = as_scalar("minor_radius", minor_radius, lo=0.0, lo_open=True)
    s = _add(_mul(_X, _X), _mul(_Y, _Y), _mul(_Z, _Z), _scale(_ONE, R * R - r * r))
    f = _add(_pow(s, 2), _scale(_add(_mul(_X, _X), _mul(_Y, _Y)), -4 * R * R))
    e = R + r
    return polynomial(f, normalize=normalize, aabb=((-e, -e, -r), (e, e, r)))


def algebraic_sphere(radius=1.0, *, normalize: bool = True) -> Polynomial:
    """Sphere as the quadric ``x^2 + y^2 + z^2 - r^2 = 0``.

    Notes
    -----
    ``f / |grad f| = (|p|^2 - r^2) / (2 |p|)``, which equals the true distance
    ``|p| - r`` only on the surface (first order): a worked example of why
    the normalized value is not exact.
    """
    r = as_scalar("radius", radius, lo=0.0, lo_open=True)
    f = _add(_mul(_X, _X), _mul(_Y, _Y), _mul(_Z, _Z), _scale(_ONE, -r * r))
    return polynomial(f, normalize=normalize, aabb=((-r,) * 3, (r,) * 3))


class Callable(SDF):
    """An implicit function given as a Python callable (numpy path only)."""

    fusable = False

    def __init__(self, fn, grad, aabb, lipschitz):
        self.fn, self.grad_fn = fn, grad
        super().__init__(exact=False, lipschitz=lipschitz, aabb=aabb)

    def _np(self, p):
        v = np.asarray(self.fn(p), dtype=np.float64)
        if v.shape != (p.shape[0],):
            raise ValueError(f"`function` must return shape ({p.shape[0]},); got {v.shape}")
        return v

    def _grad(self, p):
        if self.grad_fn is None:
            return None
        g = np.asarray(self.grad_fn(p), dtype=np.float64)
        if g.shape != p.shape:
            raise ValueError(f"`gradient` must return shape {p.shape}; got {g.shape}")
        return self._np(p), g

    def _emit(self, g, x, y, z):
        raise TypeError("a callable implicit function cannot be fused; evaluate with method='numpy'")


def implicit_function(function, *, gradient=None, aabb=None, lipschitz=np.inf) -> SDF:
    """Wrap a callable ``function(points (N, 3)) -> (N,)`` (negative inside) as a tree node.

    Parameters
    ----------
    function : callable
    gradient : callable, optional
        ``(N, 3) -> (N, 3)``; else central differences are used.
    aabb : ((3,), (3,)), optional
    lipschitz : float
        A Lipschitz constant if known (default inf: no bound).

    Notes
    -----
    Trees containing a callable evaluate through numpy (the fused path falls
    back automatically).
    """
    if not callable(function):
        raise TypeError("`function` must be callable (N, 3) -> (N,)")
    if gradient is not None and not callable(gradient):
        raise TypeError("`gradient` must be callable (N, 3) -> (N, 3)")
    L = as_scalar("lipschitz", lipschitz, lo=0.0, lo_open=True) if np.isfinite(lipschitz) else np.inf
    return Callable(function, gradient, aabb, L)
