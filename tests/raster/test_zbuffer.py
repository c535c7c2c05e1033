"""Depth test, draw order, several draw calls, deferred shading, the painter's algorithm."""

import itertools

import numpy as np
import pytest

from cgkit.raster import DrawCall, rasterize, render

from tests.raster._raster_reference import clip_from_screen

W = H = 32


def _cyclic_triangles():
    """Three wedges in a pinwheel, each in front of the next where they overlap (a cycle)."""
    c = np.array([16.0, 16.0])
    xy, depth = [], []
    for k in range(3):
        th = 2 * np.pi * k / 3
        u = np.array([np.cos(th), np.sin(th)])
        n = np.array([-np.sin(th), np.cos(th)])
        base = c + 3 * n
        xy += [base + 14 * u + 5 * n, base + 14 * u - 5 * n, base - 14 * u]
        depth += [0.2, 0.2, 0.8]
    return np.array(xy), np.array(depth), np.arange(9).reshape(3, 3)


def _analytic_nearest(xy, depth, faces, w, h, margin=1e-3):
    """Nearest triangle at each pixel center from the exact screen-linear depth planes,
    and a mask of the centers that lie farther than ``margin`` px from every edge."""
    px, py = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
    best = np.full((h, w), np.inf)
    fid = np.full((h, w), -1)
    sure = np.ones((h, w), bool)
    for k, (a, b, c) in enumerate(faces):
        p = xy[[a, b, c]]
        area = (p[1, 0] - p[0, 0]) * (p[2, 1] - p[0, 1]) - (p[2, 0] - p[0, 0]) * (p[1, 1] - p[0, 1])
        lam = []
        for i in range(3):
            q, r = p[(i + 1) % 3], p[(i + 2) % 3]
            e = (r[0] - q[0]) * (py - q[1]) - (r[1] - q[1]) * (px - q[0])
            sure &= np.abs(e) / np.hypot(*(r - q)) > margin
            lam.append(e / area)
        lam = np.array(lam)
        inside = (lam >= 0).all(axis=0)
        d = np.tensordot(depth[[a, b, c]], lam, axes=1)
        win = inside & (d < best)
        best = np.where(win, d, best)
        fid = np.where(win, k, fid)
    return fid, best, sure


def test_painter_fails_on_cyclic_overlap_and_the_zbuffer_succeeds():
    xy, depth, faces = _cyclic_triangles()
    clip = clip_from_screen(xy, W, H, z=1 - 2 * depth)
    truth, tdepth, sure = _analytic_nearest(xy, depth, faces, W, H)
    zb = rasterize(clip, faces, width=W, height=H)
    np.testing.assert_array_equal(zb.triangle_id[sure], truth[sure])
    np.testing.assert_allclose(zb.depth[sure & (truth >= 0)], tdepth[sure & (truth >= 0)], atol=1e-6)
    # no order of the three triangles lets the painter's algorithm get it right
    for perm in itertools.permutations(range(3)):
        pa = rasterize(clip, faces[list(perm)], width=W, height=H, visibility="painter")
        ids = np.where(pa.triangle_id >= 0, np.array(perm)[pa.triangle_id], -1)
        assert (ids[sure] != truth[sure]).sum() >= 10


def test_painter_sorts_far_to_near_for_non_cyclic_layers():
    xy = np.array([[2.0, 2.0], [30.0, 2.0], [2.0, 30.0]])
    clip = np.vstack([clip_from_screen(xy, W, H, z=0.0), clip_from_screen(xy + 1, W, H, z=0.5)])
    faces = [[3, 4, 5], [0, 1, 2]]  # the near triangle first: painter must still put it on top
    pa = rasterize(clip, faces, width=W, height=H, visibility="painter")
    zb = rasterize(clip, faces, width=W, height=H)
    np.testing.assert_array_equal(pa.triangle_id, zb.triangle_id)


def test_equal_depth_keeps_the_first_triangle():
    xy = np.array([[1.0, 1.0], [15.0, 1.0], [1.0, 15.0]])
    clip = clip_from_screen(np.vstack([xy, xy]), 16, 16, z=0.25)
    fb = rasterize(clip, [[0, 1, 2], [3, 4, 5], [0, 1, 2]], width=16, height=16)
    covered = fb.triangle_id >= 0
    assert covered.sum() > 50
    assert (fb.triangle_id[covered] == 0).all()


def test_equal_depth_across_draw_calls_keeps_the_first_draw():
    xy = np.array([[1.0, 1.0], [15.0, 1.0], [1.0, 15.0]])
    clip = clip_from_screen(xy, 16, 16, z=0.25)
    d = [DrawCall(clip, [[0, 1, 2]], fragment=lambda f, c=c: np.full((len(f), 3), c)) for c in (0.3, 0.7)]
    fb = render(d, width=16, height=16)
    covered = fb.triangle_id >= 0
    assert (fb.draw_id[covered] == 0).all()
    np.testing.assert_allclose(fb.color[covered], 0.3, atol=1e-7)


@pytest.mark.parametrize("order", [(0, 1), (1, 0)])
def test_draw_calls_are_depth_tested_against_each_other(order):
    xy = np.array([[0.0, 0.0], [12.0, 0.0], [0.0, 12.0]])
    near = DrawCall(clip_from_screen(xy, 16, 16, z=0.6), [[0, 1, 2]],
                    fragment=lambda f: np.tile([0.0, 1.0, 0.0], (len(f), 1)))
    # the far one has its own transform: shifted right by 4 px and pushed back
    shift = np.eye(4)
    shift[0, 3] = 4 * 2.0 / 16
    far = DrawCall(clip_from_screen(xy, 16, 16, z=-0.2), [[0, 1, 2]], transform=shift,
                   fragment=lambda f: np.tile([1.0, 0.0, 0.0], (len(f), 1)))
    draws = [near, far] if order == (0, 1) else [far, near]
    fb = render(draws, width=16, height=16)
    near_id = draws.index(near)
    # where both cover (e.g. pixel (5, 2)) the near one wins, whatever the order
    assert fb.draw_id[2, 5] == near_id
    np.testing.assert_array_equal(fb.color[2, 5], [0, 1, 0])
    assert fb.draw_id[1, 12] == 1 - near_id  # only the shifted far one reaches (12.5, 1.5)
    np.testing.assert_allclose(fb.depth[2, 5], (1 - 0.6) / 2, atol=1e-7)


def test_deferred_shading_calls_each_fragment_function_once_with_visible_samples_only():
    calls = []

    def frag(f):
        calls.append(len(f))
        return np.ones((len(f), 3))

    xy = np.array([[0.0, 0.0], [16.0, 0.0], [0.0, 16.0]])
    # ten layers of the same triangle, back to front: overdraw 10x, but each pixel shaded once
    clip = np.vstack([clip_from_screen(xy, 16, 16, z=-0.9 + 0.15 * k) for k in range(10)])
    faces = np.arange(30).reshape(10, 3)
    fb = render([DrawCall(clip, faces, fragment=frag)], width=16, height=16)
    assert calls == [int((fb.triangle_id >= 0).sum())]
    assert (fb.triangle_id[fb.triangle_id >= 0] == 9).all()


def test_per_sample_draw_ids_with_several_draw_calls():
    xy = np.array([[0.0, 0.0], [8.0, 0.0], [0.0, 8.0]])
    a = DrawCall(clip_from_screen(xy, 8, 8, z=0.5), [[0, 1, 2]])
    b = DrawCall(clip_from_screen(8 - xy, 8, 8, z=0.5), [[0, 1, 2]])
    fb = render([a, b], width=8, height=8, samples=4)
    assert fb.sample_draw_id.shape == (8, 8, 4)
    covered = fb.sample_triangle_id >= 0
    assert set(np.unique(fb.sample_draw_id[covered])) == {0, 1}
    assert (fb.sample_draw_id[~covered] == -1).all()
    # each draw's samples lie on its side of the diagonal x + y = 8
    off = fb.sample_offsets
    sx = np.arange(8)[None, :, None] + off[None, None, :, 0]
    sy = np.arange(8)[:, None, None] + off[None, None, :, 1]
    np.testing.assert_array_equal(fb.sample_draw_id[covered], (sx + sy > 8)[covered].astype(int))
