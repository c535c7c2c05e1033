import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from cgkit.signal.edge_scene import random_triangle_scene
from cgkit.signal.patterns import Grating, ZonePlate
from cgkit.signal.prefilter import pixel_average
from cgkit.signal.supersample import halton, halton_2d, point_sample, sample_offsets, supersample


@pytest.mark.parametrize("n", [1, 2, 3, 4, 8])
def test_rotated_grid_is_a_rotated_square_lattice_with_distinct_projections(n):
    off = sample_offsets("rotated", n)
    assert off.shape == (n * n, 2)
    assert np.all((off > 0) & (off < 1))
    k = np.sort(off * n * n - 0.5, axis=0)
    np.testing.assert_allclose(k, np.tile(np.arange(n * n)[:, None], (1, 2)), atol=1e-12)  # distinct x, y
    if n > 1:
        grid = off.reshape(n, n, 2)
        da = grid[1, 0] - grid[0, 0]
        db = grid[0, 1] - grid[0, 0]
        assert abs(np.dot(da, db)) < 1e-15 and np.isclose(np.dot(da, da), np.dot(db, db))
        assert np.isclose(abs(np.arctan2(-da[1], da[0])), np.arctan(1 / n))


def test_regular_offsets_and_point_sampling():
    assert sample_offsets("regular", 2).tolist() == [[0.25, 0.25], [0.75, 0.25], [0.25, 0.75], [0.75, 0.75]]
    g = Grating(0.31, 0.2, 0.1)
    np.testing.assert_array_equal(point_sample(g, 7, 5), g.image(7, 5))


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_regular_ssaa_of_a_grating_is_the_dirichlet_attenuation(n):
    # The mean of cos over n equally spaced samples 1/n apart, centered on c, is
    # cos(c) * sin(pi f) / (n sin(pi f / n)).
    fx, fy = 0.37, 0.81
    g = Grating(np.hypot(fx, fy), np.arctan2(fy, fx), 0.4)

    def dirichlet(f):
        return np.sin(np.pi * f) / (n * np.sin(np.pi * f / n))
    expected = 0.5 + (g.image(9, 6) - 0.5) * dirichlet(fx) * dirichlet(fy)
    np.testing.assert_allclose(supersample(g, 9, 6, n=n), expected, atol=1e-13)


def test_ssaa_error_decreases_with_the_sample_count():
    s = random_triangle_scene(24, 24, n_triangles=20, seed=2)
    exact = pixel_average(s, 24, 24)

    def rmse(img):
        return np.sqrt(np.mean((img - exact) ** 2))
    errs = [rmse(supersample(s, 24, 24, n=n)) for n in (1, 2, 4, 8)]
    assert all(a > b for a, b in zip(errs, errs[1:]))
    assert rmse(supersample(s, 24, 24, pattern="rotated", n=4)) < errs[1]
    assert rmse(supersample(s, 24, 24, pattern="jittered", n=4)) < errs[1]


def test_jittered_samples_stay_in_their_strata_and_are_reproducible():
    seen = []

    def recorder(x, y):
        seen.append((x.copy(), y.copy()))
        return np.zeros(x.shape)
    supersample(recorder, 3, 2, pattern="jittered", n=4, seed=7)
    x, y = seen[0]
    fx, fy = (x - np.floor(x)) * 4, (y - np.floor(y)) * 4
    strata = np.floor(fx) + 4 * np.floor(fy)
    assert np.array_equal(np.sort(strata, axis=-1), np.tile(np.arange(16.0), (2, 3, 1)))
    z = ZonePlate.for_image(6, 6, max_frequency=1.0)
    a = supersample(z, 6, 6, pattern="jittered", n=2, seed=7)
    np.testing.assert_array_equal(a, supersample(z, 6, 6, pattern="jittered", n=2, seed=7))
    assert not np.array_equal(a, supersample(z, 6, 6, pattern="jittered", n=2, seed=8))


def test_custom_offsets_color_scene_empty_and_single_pixel():
    def rgb(x, y):
        return np.stack([x, y, 0 * x], axis=-1)
    out = supersample(rgb, 2, 1, offsets=[[0.0, 0.0], [1.0, 1.0]])
    np.testing.assert_allclose(out, [[[0.5, 0.5, 0.0], [1.5, 0.5, 0.0]]])
    assert supersample(rgb, 0, 4).shape == (4, 0, 3)
    assert point_sample(Grating(0.1), 3, 0).shape == (0, 3)
    assert supersample(Grating(0.0, mean=0.25), 1, 1, n=8)[0, 0] == pytest.approx(0.75)


def test_halton_known_values():
    assert halton(4, 2, start=1).tolist() == [0.5, 0.25, 0.75, 0.125]
    np.testing.assert_allclose(halton(5, 3), [0, 1 / 3, 2 / 3, 1 / 9, 4 / 9])
    assert halton(0, 2).shape == (0,)
    h = halton_2d(3)
    np.testing.assert_allclose(h, [[0.5, 1 / 3], [0.25, 2 / 3], [0.75, 1 / 9]])


@settings(deadline=None, max_examples=20)
@given(k=st.integers(1, 10), start=st.integers(0, 1000))
def test_halton_base_2_blocks_are_stratified(k, start):
    # Any 2^k consecutive values starting at a multiple of 2^k hit each [j, j+1) / 2^k once.
    s = (start // 2 ** k) * 2 ** k
    v = halton(2 ** k, 2, start=s)
    assert np.array_equal(np.sort(np.floor(v * 2 ** k)), np.arange(2.0 ** k))


def test_supersample_rejects_bad_input():
    g = Grating(0.1)
    with pytest.raises(TypeError, match="scene"):
        supersample(1.0, 2, 2)
    with pytest.raises(ValueError, match="scene"):
        supersample(lambda x, y: np.zeros(3), 2, 2)
    with pytest.raises(ValueError, match="scene"):
        supersample(lambda x, y: np.full(x.shape, np.nan), 2, 2)
    with pytest.raises(ValueError, match="pattern"):
        supersample(g, 2, 2, pattern="poisson")
    with pytest.raises(ValueError, match="n"):
        supersample(g, 2, 2, n=0)
    with pytest.raises(ValueError, match="offsets"):
        supersample(g, 2, 2, offsets=[[0.5, 1.5]])
    with pytest.raises(ValueError, match="offsets"):
        supersample(g, 2, 2, offsets=np.zeros((0, 2)))
    with pytest.raises(ValueError, match="height"):
        point_sample(g, 2, -1)
    with pytest.raises(ValueError, match="pattern"):
        sample_offsets("jittered", 2)
    with pytest.raises(ValueError, match="base"):
        halton(3, 1)


def test_halton_matches_scipy_qmc():
    from scipy.stats import qmc
    ref = qmc.Halton(d=2, scramble=False).random(200)
    np.testing.assert_allclose(halton_2d(200, start=0), ref, atol=1e-15)
    np.testing.assert_allclose(halton_2d(199), ref[1:], atol=1e-15)
