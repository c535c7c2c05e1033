"""The screen tiles of the visibility pass change the work split, never the image."""

import numpy as np
import pytest

from cgkit.raster import DrawCall, rasterize, render
from cgkit.raster.setup import triangle_setup
from cgkit.raster.samples import sample_pattern
from cgkit.raster.visibility import coverage_counts, tile_shape, tile_size_for

from tests.raster._raster_reference import clip_from_screen

W, H = 97, 61  # not a multiple of any tile edge below
TILES = [None, 1, 7, 64, (13, 5), (3, 40), (256, 16), (500, 1)]


def _scene(seed=3):
    """Overlapping triangles of all sizes (slivers up to screen-sized), with exact depth
    ties between copies, a few crossing the near plane, in random winding."""
    rng = np.random.default_rng(seed)
    n = 260
    size = np.exp(rng.uniform(np.log(0.3), np.log(25.0), n))[:, None, None]
    centers = rng.uniform(-10, [W + 10, H + 10], (n, 1, 2))
    xy = (centers + size * rng.normal(size=(n, 3, 2))).reshape(-1, 2)
    depth = np.repeat(rng.uniform(0.05, 0.95, n), 3) + rng.normal(scale=0.02, size=3 * n)
    clip = clip_from_screen(xy, W, H, z=1 - 2 * depth)
    clip[:30, 3] *= np.where(np.arange(30) % 3 == 0, -1.0, 1.0)  # some vertices behind the camera
    faces = np.arange(3 * n).reshape(n, 3)
    faces = np.concatenate([faces, faces[::7]])  # copies: equal depths, the earlier one wins
    return clip, faces


def _shade(frag):
    return np.stack([frag.triangle_id.astype(np.float64), frag.depth, frag.barycentric[:, 0]], axis=1)


@pytest.mark.parametrize("samples", [1, 4, 9])
def test_every_tile_shape_gives_the_same_framebuffer(samples):
    clip, faces = _scene()
    ref = None
    for tile in TILES:
        fb = rasterize(clip, faces, width=W, height=H, samples=samples, fragment=_shade, tile_size=tile)
        out = (fb.color, fb.depth, fb.triangle_id, fb.sample_depth, fb.sample_triangle_id)
        if ref is None:
            ref = out
            assert (fb.triangle_id >= 0).mean() > 0.5 and np.unique(fb.triangle_id).size > 80
            continue
        for a, b in zip(ref, out):
            if a is None:
                assert b is None
            else:
                np.testing.assert_array_equal(a, b, err_msg=f"tile_size={tile}")


def test_every_tile_shape_gives_the_same_image_across_draw_calls():
    clip, faces = _scene(5)
    half = faces.shape[0] // 2
    draws = [DrawCall(clip, faces[:half], fragment=_shade), DrawCall(clip, faces[half:], fragment=_shade)]
    ref = render(draws, width=W, height=H, samples=4)
    for tile in TILES[1:]:
        fb = render(draws, width=W, height=H, samples=4, tile_size=tile)
        np.testing.assert_array_equal(fb.color, ref.color, err_msg=f"tile_size={tile}")
        np.testing.assert_array_equal(fb.sample_draw_id, ref.sample_draw_id, err_msg=f"tile_size={tile}")
        np.testing.assert_array_equal(fb.sample_depth, ref.sample_depth, err_msg=f"tile_size={tile}")


@pytest.mark.parametrize("samples", [1, 4])
def test_coverage_counts_do_not_depend_on_the_tiles(samples):
    clip, faces = _scene(11)
    offsets = sample_pattern(samples)
    g = triangle_setup(clip, faces, W, H)
    ref = coverage_counts(g, offsets, W, H)
    assert ref.max() >= 3
    for tile in TILES[1:]:
        np.testing.assert_array_equal(coverage_counts(g, offsets, W, H, tile_size=tile), ref, err_msg=str(tile))


def test_default_tiles_are_wide_and_hold_at_most_4096_samples_up_to_16_per_pixel():
    for s in (1, 4, 9, 16):
        tw, th = tile_size_for(s)
        assert tw >= th and tw * th * s <= 4096
    assert tile_shape(None, 1) == tile_size_for(1)
    assert tile_shape(9, 4) == (9, 9)
    assert tile_shape((12, 3), 4) == (12, 3)


@pytest.mark.parametrize("tile, match", [
    ((0, 4), "tile_size"), ((4, -1), "tile_size"), ((4, 4, 4), "tile_size"), ((4.5, 4), "tile_size"),
    ("64", "tile_size"),
])
def test_bad_tile_sizes_are_rejected(tile, match):
    clip, faces = _scene()
    with pytest.raises((ValueError, TypeError), match=match):
        rasterize(clip, faces, width=8, height=8, tile_size=tile)
