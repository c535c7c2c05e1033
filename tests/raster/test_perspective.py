"""Perspective-correct interpolation, screen-linear depth and exact screen-space derivatives."""

import numpy as np
import pytest

from cgkit.raster import DrawCall, render
from cgkit.transform import Camera

from tests.raster._raster_reference import pixel_rays

W, H = 48, 40
CAM = Camera(eye=(0, 0, 0), target=(0, 0, -1), up=(0, 1, 0), fov_y=1.0, aspect=W / H, near=0.1, far=50.0)
# a quad at a steep angle: O + u E1 + v E2, receding from z = -1.5 to z = -13.5
O = np.array([-1.2, -0.6, -1.5])
E1 = np.array([2.4, 0.0, 0.0])
E2 = np.array([0.0, 1.3, -12.0])


def _quad():
    v = np.array([O, O + E1, O + E1 + E2, O + E2])
    uv = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    return v, [[0, 1, 2], [0, 2, 3]], uv


def _analytic_uv(sx, sy):
    """uv where the camera ray through screen point (sx, sy) meets the quad's plane."""
    t = np.tan(CAM.fov_y / 2)
    d = np.stack([(2 * sx / W - 1) * t * CAM.aspect, (2 * sy / H - 1) * t, -np.ones_like(sx)], axis=-1)
    a = np.stack([np.broadcast_to(E1, d.shape), np.broadcast_to(E2, d.shape), -d], axis=-1)
    sol = np.linalg.solve(a, np.broadcast_to(-O, d.shape)[..., None])[..., 0]
    return sol[..., :2], sol[..., 2]


def _render(samples=1, antialias="msaa"):
    v, f, uv = _quad()
    got = {}

    def frag(fr):
        got.update(x=fr.x, y=fr.y, pos=fr.position, uv=fr.attribute("uv"), dx=fr.attribute_dx("uv"),
                   dy=fr.attribute_dy("uv"), depth=fr.depth, bary=fr.barycentric,
                   bdx=fr.barycentric_dx, bdy=fr.barycentric_dy)
        return np.ones((len(fr), 3))

    fb = render([DrawCall(v, f, CAM.model_view_projection(), frag, {"uv": uv})], width=W, height=H,
                samples=samples, antialias=antialias)
    return fb, got


def test_steep_textured_quad_matches_analytic_uv_to_1e6():
    fb, g = _render()
    assert len(g["x"]) > 500
    exact, t = _analytic_uv(g["pos"][:, 0], g["pos"][:, 1])
    assert np.abs(g["uv"] - exact).max() < 1e-6
    # affine (screen-linear) interpolation would be far off: the check has teeth
    assert np.abs(g["bary"].sum(axis=1) - 1).max() < 1e-12


def test_depth_is_screen_linear_and_matches_the_projection():
    fb, g = _render()
    _, t = _analytic_uv(g["pos"][:, 0], g["pos"][:, 1])
    z_cam = -t  # the ray has z = -1 per unit t
    pm = CAM.projection_matrix
    z_ndc = (pm[2, 2] * z_cam + pm[2, 3]) / (pm[3, 2] * z_cam + pm[3, 3])
    np.testing.assert_allclose(g["depth"], (1 - z_ndc) / 2, atol=1e-9)
    np.testing.assert_allclose(fb.depth[g["y"], g["x"]], (1 - z_ndc) / 2, atol=2e-7)


def test_uv_derivatives_are_exact():
    fb, g = _render()
    h = 1e-4
    x, y = g["pos"][:, 0], g["pos"][:, 1]
    ddx = (_analytic_uv(x + h, y)[0] - _analytic_uv(x - h, y)[0]) / (2 * h)
    ddy = (_analytic_uv(x, y + h)[0] - _analytic_uv(x, y - h)[0]) / (2 * h)
    scale = np.abs(ddy).max()
    assert np.abs(g["dx"] - ddx).max() < 1e-6 * scale + 1e-9
    assert np.abs(g["dy"] - ddy).max() < 1e-6 * scale
    # barycentric derivatives sum to zero (the barycentrics sum to one everywhere)
    assert np.abs(g["bdx"].sum(axis=1)).max() < 1e-12
    assert np.abs(g["bdy"].sum(axis=1)).max() < 1e-12


@pytest.mark.parametrize("antialias", ["msaa", "ssaa"])
def test_multisampled_fragments_stay_perspective_correct(antialias):
    fb, g = _render(samples=4, antialias=antialias)
    exact, _ = _analytic_uv(g["pos"][:, 0], g["pos"][:, 1])
    assert np.abs(g["uv"] - exact).max() < 1e-6


def test_near_clipped_quad_keeps_original_barycentrics():
    # the same plane extended behind the camera: pieces made by clipping map back to the face
    v, f, uv = _quad()
    v2 = v.copy()
    v2[[0, 1]] += -1.2 * E2  # the near edge now lies behind the camera (z = +12.9)
    uv2 = uv.copy()
    uv2[[0, 1], 1] = -1.2
    got = {}

    def frag(fr):
        got.update(pos=fr.position, uv=fr.attribute("uv"))
        return np.ones((len(fr), 3))

    render([DrawCall(v2, f, CAM.model_view_projection(), frag, {"uv": uv2})], width=W, height=H)
    exact, _ = _analytic_uv(got["pos"][:, 0], got["pos"][:, 1])
    assert len(exact) > 500
    assert np.abs(got["uv"] - exact).max() < 1e-6
