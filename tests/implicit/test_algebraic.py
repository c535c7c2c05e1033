"""Algebraic surfaces: polynomial expansion, f / |grad f| (approximate, not exact), meshing."""

import numpy as np
import pytest

import cgkit.implicit as im


def test_heart_polynomial_matches_the_closed_form():
    p = np.random.default_rng(0).uniform(-1.3, 1.3, (500, 3))
    x, y, z = p.T
    f = (x ** 2 + 9 / 4 * y ** 2 + z ** 2 - 1) ** 3 - x ** 2 * z ** 3 - 9 / 80 * y ** 2 * z ** 3
    np.testing.assert_allclose(im.heart_surface(normalize=False)(p), f, rtol=1e-12, atol=1e-12)


def test_quartic_torus_has_the_torus_zero_set():
    R, r = 0.7, 0.2
    p = np.random.default_rng(1).uniform(-1, 1, (2000, 3))
    exact = im.torus(R, r)(p)
    quartic = im.quartic_torus(R, r, normalize=False)(p)
    assert np.array_equal(quartic < 0, exact < 0)


def test_normalized_value_is_first_order_distance_not_exact():
    s = im.algebraic_sphere(1.0)
    r = np.array([0.5, 0.9, 0.999, 1.0, 1.001, 1.5, 3.0])
    p = np.stack([r, 0 * r, 0 * r], 1)
    np.testing.assert_allclose(s(p), (r ** 2 - 1) / (2 * r))   # f / |grad f|
    err = np.abs(s(p) - (r - 1))
    assert err[3] == 0 and err[2] < 1e-6 and err[-1] > 0.5     # exact only at the surface
    assert not s.exact and s.lipschitz == np.inf


def test_polynomial_fused_matches_numpy_and_gradient_is_analytic():
    h = im.heart_surface()
    p = np.random.default_rng(2).uniform(-1.3, 1.3, (2000, 3))
    ref = h(p)
    np.testing.assert_allclose(im.evaluate(h, p), ref, rtol=1e-12, atol=1e-12)
    raw = im.heart_surface(normalize=False)
    g = im.gradient(raw, p)
    e = 1e-6
    num = np.stack([(raw(p + e * np.eye(3)[a]) - raw(p - e * np.eye(3)[a])) / (2 * e) for a in range(3)], 1)
    np.testing.assert_allclose(g, num, rtol=1e-5, atol=1e-5)


def test_heart_meshes_closed_with_positive_volume():
    m = im.mesh_sdf(im.heart_surface(), resolution=36)
    v, f = np.asarray(m.vertices), np.asarray(m.faces)
    vol = np.einsum("ij,ij->i", v[f[:, 0]], np.cross(v[f[:, 1]], v[f[:, 2]])).sum() / 6
    assert vol > 0.5
    e = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    _, c = np.unique(e, axis=0, return_counts=True)
    assert np.all(c == 2)


def test_implicit_function_wraps_callables_and_evaluates_through_numpy():
    fn = im.implicit_function(lambda p: np.linalg.norm(p, axis=1) - 0.5, aabb=((-0.5,) * 3, (0.5,) * 3))
    assert not fn.is_fusable
    p = np.random.default_rng(3).normal(size=(10, 3))
    np.testing.assert_allclose(im.evaluate(fn | im.sphere(0.1, (1, 0, 0)), p),
                               np.minimum(np.linalg.norm(p, axis=1) - 0.5, im.sphere(0.1, (1, 0, 0))(p)))


@pytest.mark.parametrize("call, arg", [
    (lambda: im.polynomial({}), "terms"),
    (lambda: im.polynomial({(1, 0): 1.0}), "terms"),
    (lambda: im.quartic_torus(-1.0), "major_radius"),
    (lambda: im.implicit_function(3.0), "function"),
])
def test_algebraic_rejects_bad_arguments(call, arg):
    with pytest.raises((ValueError, TypeError), match=arg):
        call()
