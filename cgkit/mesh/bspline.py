"""B-spline curves: knot vectors, Cox-de Boor basis, de Boor evaluation, derivatives.

A degree-p B-spline with control points ``P_0 .. P_(n-1)`` and a
non-decreasing knot vector ``t_0 .. t_(n+p)`` is

    C(t) = sum_i N_(i,p)(t) P_i,     t in [t_p, t_n],

with the Cox-de Boor recursion ``N_(i,0) = [t_i <= t < t_(i+1)]`` and
``N_(i,p) = (t - t_i)/(t_(i+p) - t_i) N_(i,p-1) + (t_(i+p+1) - t)/(t_(i+p+1) - t_(i+1)) N_(i+1,p-1)``
(0/0 read as 0). At the right end ``t = t_n`` the last non-empty span is used,
so the curve is closed on its domain (scipy's ``BSpline`` does the same).
Parameters outside ``[t_p, t_n]`` are rejected.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_positive_int, check_finite
from .bezier import control_points_array

__all__ = ["uniform_knots", "bspline_basis", "bspline", "bspline_derivative"]


def uniform_knots(n_control, degree, *, clamped=True):
    """A uniform knot vector for ``n_control`` points of a degree.

    Parameters
    ----------
    n_control : int
        Number of control points n (>= degree + 1).
    degree : int
        Degree p.
    clamped : bool
        True: ``p + 1`` knots at 0 and at 1 and uniform interior knots
        (the curve interpolates its end control points), domain [0, 1].
        False: the uniform knots ``0, 1, ..., n + p``, domain [p, n].

    Returns
    -------
    (n + p + 1,) float64 ndarray
    """
    p = as_positive_int("degree", degree, allow_zero=True)
    n = as_positive_int("n_control", n_control)
    if n < p + 1:
        raise ValueError(f"`n_control` must be >= degree + 1 = {p + 1}; got {n}")
    if not clamped:
        return np.arange(n + p + 1, dtype=np.float64)
    inner = np.linspace(0.0, 1.0, n - p + 1)
    return np.concatenate([np.zeros(p), inner, np.ones(p)])


def _check(knots, degree, n_control, t):
    p = as_positive_int("degree", degree, allow_zero=True)
    try:
        k = np.asarray(knots, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError("`knots` must be an array of real numbers") from None
    if k.ndim != 1:
        raise ValueError(f"`knots` must have shape (K,); got {k.shape}")
    check_finite("knots", k)
    if k.size != n_control + p + 1:
        raise ValueError(f"`knots` must have n_control + degree + 1 = {n_control + p + 1} entries; got {k.size}")
    if np.any(np.diff(k) < 0):
        raise ValueError("`knots` must be non-decreasing")
    if not k[p] < k[n_control]:
        raise ValueError(f"`knots` give an empty domain [t_p, t_n] = [{k[p]}, {k[n_control]}]")
    try:
        ts = np.asarray(t, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError("`t` must be a real number or an array of them") from None
    if ts.ndim > 1:
        raise ValueError(f"`t` must be a scalar or have shape (T,); got {ts.shape}")
    check_finite("t", ts)
    scalar = ts.ndim == 0
    ts = np.atleast_1d(ts)
    lo, hi = k[p], k[n_control]
    if ts.size and (ts.min() < lo or ts.max() > hi):
        raise ValueError(f"`t` must lie in the domain [{lo}, {hi}]; got values in [{ts.min()}, {ts.max()}]")
    # Span index s with t_s <= t < t_(s+1), s in [p, n-1], skipping empty spans.
    s = np.clip(np.searchsorted(k, ts, side="right") - 1, p, n_control - 1)
    nonempty = k[:-1] < k[1:]
    last = np.maximum.accumulate(np.where(nonempty, np.arange(k.size - 1), -1))
    s = last[s]
    return k, p, ts, s, scalar


def _basis_on_span(k, p, ts, s):
    # The p + 1 non-zero basis functions N_(s-p..s, p)(t), built degree by degree.
    T = ts.size
    N = np.zeros((T, p + 1))
    N[:, 0] = 1.0
    left = np.zeros((T, p + 1))
    right = np.zeros((T, p + 1))
    for j in range(1, p + 1):
        left[:, j] = ts - k[s + 1 - j]
        right[:, j] = k[s + j] - ts
        saved = np.zeros(T)
        for r in range(j):
            den = right[:, r + 1] + left[:, j - r]
            temp = np.divide(N[:, r], den, out=np.zeros(T), where=den != 0)
            N[:, r] = saved + right[:, r + 1] * temp
            saved = left[:, j - r] * temp
        N[:, j] = saved
    return N


def bspline_basis(knots, degree, t):
    """All B-spline basis functions at parameters ``t``.

    Parameters
    ----------
    knots : (n + p + 1,) float array_like
        Non-decreasing knot vector.
    degree : int
        Degree p.
    t : float or (T,) float array_like
        Parameters in ``[t_p, t_n]``.

    Returns
    -------
    (T, n) float64 ndarray (or (n,) for scalar ``t``)
        ``B[k, i] = N_(i,p)(t_k)``; rows sum to 1 (partition of unity).
    """
    try:
        size = np.asarray(knots, dtype=np.float64).size
    except (TypeError, ValueError):
        raise TypeError("`knots` must be an array of real numbers") from None
    n = size - as_positive_int("degree", degree, allow_zero=True) - 1
    if n < 1:
        raise ValueError(f"`knots` must have more than degree + 1 entries; got {size}")
    k, p, ts, s, scalar = _check(knots, degree, n, t)
    N = _basis_on_span(k, p, ts, s)
    B = np.zeros((ts.size, n))
    cols = s[:, None] - p + np.arange(p + 1)
    np.put_along_axis(B, cols, N, axis=1)
    return B[0] if scalar else B


def bspline(control_points, knots, degree, t):
    """Evaluate a B-spline curve with de Boor's algorithm.

    Parameters
    ----------
    control_points : (n, D) float array_like
        Control points.
    knots : (n + p + 1,) float array_like
        Non-decreasing knot vector (:func:`uniform_knots` makes one).
    degree : int
        Degree p (n >= p + 1).
    t : float or (T,) float array_like
        Parameters in ``[t_p, t_n]``.

    Returns
    -------
    (T, D) float64 ndarray (or (D,) for scalar ``t``)

    Notes
    -----
    de Boor: start from ``d_j = P_(j+s-p)``, j = 0..p, for the span s holding t;
    for r = 1..p and j = p..r:
    ``alpha = (t - t_(j+s-p)) / (t_(j+1+s-r) - t_(j+s-p))``,
    ``d_j = (1 - alpha) d_(j-1) + alpha d_j``; the result is ``d_p``.

    Examples
    --------
    >>> k = uniform_knots(4, 3)
    >>> k
    array([0., 0., 0., 0., 1., 1., 1., 1.])
    >>> bspline([[0., 0.], [1., 2.], [3., 2.], [4., 0.]], k, 3, 0.5)
    array([2. , 1.5])
    """
    P = control_points_array(control_points)
    k, p, ts, s, scalar = _check(knots, degree, P.shape[0], t)
    if P.shape[0] < p + 1:
        raise ValueError(f"`control_points` must hold at least degree + 1 = {p + 1} points")
    d = P[s[:, None] - p + np.arange(p + 1)]  # (T, p+1, D)
    for r in range(1, p + 1):
        for j in range(p, r - 1, -1):
            i = j + s - p
            den = k[i + 1 + p - r] - k[i]
            alpha = np.divide(ts - k[i], den, out=np.zeros_like(ts), where=den != 0)[:, None]
            d[:, j] = (1.0 - alpha) * d[:, j - 1] + alpha * d[:, j]
    out = d[:, p]
    return out[0] if scalar else out


def bspline_derivative(control_points, knots, degree, t, *, order=1):
    """Evaluate the ``order``-th derivative of a B-spline curve.

    Parameters
    ----------
    control_points : (n, D) float array_like
    knots : (n + p + 1,) float array_like
    degree : int
    t : float or (T,) float array_like
        Parameters in ``[t_p, t_n]``.
    order : int
        Derivative order (> degree gives zeros).

    Returns
    -------
    (T, D) float64 ndarray (or (D,) for scalar ``t``)

    Notes
    -----
    The derivative of a degree-p B-spline is the degree p - 1 B-spline on the
    knots ``t_1 .. t_(n+p-1)`` with control points
    ``Q_i = p (P_(i+1) - P_i) / (t_(i+p+1) - t_(i+1))`` (0 where the knot
    difference is 0).
    """
    P = control_points_array(control_points)
    k, p, ts, _, scalar = _check(knots, degree, P.shape[0], t)
    m = as_positive_int("order", order, allow_zero=True)
    if m > p:
        out = np.zeros((ts.size, P.shape[1]))
        return out[0] if scalar else out
    for _ in range(m):
        den = (k[p + 1:-1] - k[1:P.shape[0]])[:, None]
        P = np.divide(p * np.diff(P, axis=0), den, out=np.zeros((P.shape[0] - 1, P.shape[1])),
                      where=den != 0)
        k, p = k[1:-1], p - 1
    return bspline(P, k, p, ts[0] if scalar else ts)
