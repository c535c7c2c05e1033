import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.interpolate import BSpline

from cgkit.mesh.bspline import bspline, bspline_basis, bspline_derivative, uniform_knots


@pytest.mark.parametrize("degree", [0, 1, 2, 3, 5])
@pytest.mark.parametrize("clamped", [True, False])
def test_bspline_matches_scipy_uniform(degree, clamped):
    rng = np.random.default_rng(degree)
    n = 8
    P = rng.normal(size=(n, 3))
    k = uniform_knots(n, degree, clamped=clamped)
    t = np.linspace(k[degree], k[n], 41)
    ref = BSpline(k, P, degree, extrapolate=False)
    np.testing.assert_allclose(bspline(P, k, degree, t), ref(t), rtol=0, atol=1e-12)
    np.testing.assert_allclose(bspline_basis(k, degree, t), BSpline.design_matrix(t, k, degree).toarray(),
                               atol=1e-12)
    for order in range(1, degree + 2):
        np.testing.assert_allclose(bspline_derivative(P, k, degree, t, order=order),
                                   ref.derivative(order)(t) if order <= degree else 0.0, atol=1e-9)


def test_bspline_matches_scipy_non_uniform_with_multiple_knots():
    k = np.array([0, 0, 0, 0, 0.1, 0.35, 0.35, 0.6, 0.6, 0.6, 0.9, 1, 1, 1, 1.0])
    p = 3
    P = np.random.default_rng(7).normal(size=(k.size - p - 1, 2))
    t = np.r_[np.linspace(0, 1, 101), 0.35, 0.6]
    ref = BSpline(k, P, p)
    np.testing.assert_allclose(bspline(P, k, p, t), ref(t), atol=1e-12)
    np.testing.assert_allclose(bspline_derivative(P, k, p, t, order=1), ref.derivative(1)(t), atol=1e-9)
    np.testing.assert_allclose(bspline_basis(k, p, t), BSpline.design_matrix(t, k, p).toarray(), atol=1e-12)


def test_clamped_bspline_interpolates_end_points():
    P = np.array([[0.0, 0.0], [1, 3], [2, -1], [5, 2], [6, 0]])
    k = uniform_knots(5, 3)
    np.testing.assert_allclose(bspline(P, k, 3, [0.0, 1.0]), P[[0, -1]], atol=1e-15)
    assert bspline(P, k, 3, 0.5).shape == (2,)


@settings(deadline=None, max_examples=30)
@given(st.integers(0, 4), st.integers(0, 5), st.lists(st.floats(0, 1), min_size=1, max_size=10), st.integers(0, 99))
def test_basis_is_partition_of_unity(degree, extra, t, seed):
    n = degree + 1 + extra
    inner = np.sort(np.random.default_rng(seed).random(n - degree - 1))
    k = np.r_[np.zeros(degree + 1), inner, np.ones(degree + 1)]
    B = bspline_basis(k, degree, t)
    assert (B >= -1e-15).all()
    np.testing.assert_allclose(B.sum(axis=1), 1.0, atol=1e-12)


def test_bspline_rejects_arguments():
    P = np.zeros((4, 2))
    k = uniform_knots(4, 3)
    with pytest.raises(ValueError, match="`t`"):
        bspline(P, k, 3, 1.5)
    with pytest.raises(ValueError, match="knots"):
        bspline(P, k[:-1], 3, 0.5)
    with pytest.raises(ValueError, match="knots"):
        bspline(P, k[::-1], 3, 0.5)
    with pytest.raises(ValueError, match="n_control"):
        uniform_knots(2, 3)
    with pytest.raises(ValueError, match="control_points"):
        bspline(np.zeros((4, 2, 1)), k, 3, 0.5)
    with pytest.raises(TypeError, match="degree"):
        bspline(P, k, 3.0, 0.5)


def test_bspline_empty_parameters_give_empty_outputs():
    k = uniform_knots(5, 3)
    P = np.zeros((5, 2))
    assert bspline(P, k, 3, []).shape == (0, 2)
    assert bspline_basis(k, 3, []).shape == (0, 5)
    assert bspline_derivative(P, k, 3, [], order=2).shape == (0, 2)
