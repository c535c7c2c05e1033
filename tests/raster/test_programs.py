"""Built-in fragment programs: shaded inside the deferred kernel, equal to the
same program called as an ordinary fragment function (the reference path)."""

import numpy as np
import pytest
import trimesh

from cgkit.mesh import plane_grid, vertex_normals
from cgkit.raster import (DrawCall, FragmentProgram, depth_program, headlight_program, normal_program, render,
                          render_mesh)
from cgkit.raster._program_kernels import _power
from cgkit.transform import Camera

SPHERE = trimesh.creation.icosphere(subdivisions=3)
SV = np.asarray(SPHERE.vertices)
SF = np.asarray(SPHERE.faces, dtype=np.int64)
SN, _ = vertex_normals(SV, SF, weighting="area")
GROUND = plane_grid(30.0, 30.0, nx=6, ny=6, axis="y")
GV = np.asarray(GROUND.vertices) + [0.0, -1.0, 0.0]
GF = np.asarray(GROUND.faces)
GN = np.tile([0.0, 1.0, 0.0], (GV.shape[0], 1))
# low camera: the ground reaches far behind it and is clipped at the near plane
CAM = Camera(eye=(0.3, -0.7, 2.6), target=(0.0, -0.2, 0.0), up=(0, 1, 0), near=0.1, far=40.0)
W, H = 48, 36


def _programs(v, n):
    return {
        "normal": normal_program(n),
        "depth": depth_program(),
        "headlight": headlight_program(n, v, CAM.eye),
        "headlight two-sided": headlight_program(n, v, CAM.eye, color=(0.8, 0.3, 0.2), two_sided=True, clip=True,
                                                 shininess=7.5, specular=0.6, diffuse=0.9),
    }


def _draws(name, as_callable):
    out = []
    for v, f, n in ((GV, GF, GN), (SV, SF, SN)):
        prog = _programs(v, n)[name]
        frag = (lambda fr, p=prog: p(fr)) if as_callable else prog
        out.append(DrawCall(v, f, CAM.view_projection, frag))
    return out


OPTIONS = [dict(samples=1), dict(samples=4), dict(samples=4, filter="tent"), dict(samples=4, antialias="ssaa"),
           dict(samples=9, pattern="jittered", clear_color=(0.1, 0.2, 0.3))]


@pytest.mark.parametrize("name", ["normal", "depth", "headlight", "headlight two-sided"])
@pytest.mark.parametrize("opts", OPTIONS, ids=lambda o: ",".join(f"{k}={v}" for k, v in o.items()))
@pytest.mark.parametrize("n_draws", [1, 2])
def test_program_path_equals_the_reference_path(name, opts, n_draws):
    fast = render(_draws(name, False)[-n_draws:], width=W, height=H, **opts)
    ref = render(_draws(name, True)[-n_draws:], width=W, height=H, **opts)
    np.testing.assert_allclose(fast.color, ref.color, rtol=0, atol=1e-6)
    np.testing.assert_array_equal(fast.triangle_id, ref.triangle_id)
    np.testing.assert_array_equal(fast.draw_id, ref.draw_id)
    np.testing.assert_array_equal(fast.depth, ref.depth)
    if opts["samples"] > 1:
        np.testing.assert_array_equal(fast.sample_triangle_id, ref.sample_triangle_id)
    assert (fast.triangle_id >= 0).sum() > W * H // 3  # the scene covers the frame


def test_clipped_ground_is_drawn_and_matches_the_formula():
    """The ground crosses the near plane: the clipped pieces take the full path."""
    prog = normal_program(GN)
    fb = render([DrawCall(GV, GF, CAM.view_projection, prog)], width=W, height=H)
    ground = fb.triangle_id >= 0
    assert ground[0].all()  # the bottom row shows ground right in front of the camera
    np.testing.assert_allclose(fb.color[ground], np.broadcast_to([0.5, 1.0, 0.5], (ground.sum(), 3)), atol=1e-6)


def test_single_draw_ids_are_derived_like_the_resolved_ones():
    """One draw call: draw ids and per-sample face ids are derived on access; with a second
    (empty) draw call they are resolved by the id pass. Both agree."""
    prog = normal_program(SN)
    empty = DrawCall(np.zeros((3, 3)), np.zeros((0, 3), np.int64), CAM.view_projection)
    one = render([DrawCall(SV, SF, CAM.view_projection, prog)], width=W, height=H, samples=4)
    two = render([DrawCall(SV, SF, CAM.view_projection, prog), empty], width=W, height=H, samples=4)
    for a in ("triangle_id", "draw_id", "sample_triangle_id", "depth", "color"):
        np.testing.assert_array_equal(getattr(one, a), getattr(two, a))
    assert one.sample_triangle_id.dtype == np.int32 and one.draw_id.dtype == np.int32
    assert set(np.unique(one.draw_id)) == {-1, 0}


def test_render_mesh_uses_programs_and_matches_the_numpy_formula():
    fb = render_mesh(SV, SF, CAM, width=W, height=H, mode="shaded", normals=SN)
    hit = fb.triangle_id >= 0

    def frag(fr):
        nn = fr.attribute("normal")
        nn = nn / np.linalg.norm(nn, axis=1, keepdims=True)
        lv = CAM.eye - fr.attribute("position")
        lv /= np.linalg.norm(lv, axis=1, keepdims=True)
        d = np.maximum(0.0, (nn * lv).sum(axis=1))
        return np.repeat((0.1 + 0.7 * d + 0.2 * d ** 32)[:, None], 3, axis=1)

    ref = render([DrawCall(SV, SF, CAM.model_view_projection(), frag, {"normal": SN, "position": SV})],
                 width=W, height=H)
    np.testing.assert_array_equal(fb.triangle_id, ref.triangle_id)
    np.testing.assert_allclose(fb.color[hit], ref.color[hit], atol=1e-6)


@pytest.mark.parametrize("d", [0.0, 1e-300, 0.37, 0.999999, 1.0])
@pytest.mark.parametrize("e", [0, 1, 2, 5, 32, 33, 1024])
def test_integer_power_by_squaring_matches_pow(d, e):
    got = _power(d, float(e), e)
    np.testing.assert_allclose(got, d ** float(e), rtol=1e-13, atol=0)


def test_program_rows_must_match_the_draw_call():
    prog = normal_program(SN[:-1])
    with pytest.raises(ValueError, match="`fragment`.*vertex rows"):
        DrawCall(SV, SF, CAM.view_projection, prog)
    DrawCall(SV, SF, CAM.view_projection, depth_program())  # no per-vertex arrays: fits any draw call


def test_program_bad_arguments_are_named():
    with pytest.raises(ValueError, match="`normals`"):
        normal_program(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="`eye`"):
        headlight_program(SN, SV, (0.0, np.nan, 1.0))
    with pytest.raises(ValueError, match="`positions`"):
        headlight_program(SN, SV[:-2], CAM.eye)
    with pytest.raises(ValueError, match="`shininess`"):
        headlight_program(SN, SV, CAM.eye, shininess=-1.0)
    with pytest.raises(TypeError, match="`two_sided`"):
        headlight_program(SN, SV, CAM.eye, two_sided=1)
    with pytest.raises(ValueError, match="`color`"):
        headlight_program(SN, SV, CAM.eye, color=(1.0, 0.0))


def test_program_with_other_channel_counts_is_rejected_clearly():
    d = DrawCall(SV, SF, CAM.view_projection, normal_program(SN))
    with pytest.raises(ValueError, match="4 channels"):
        render([d], width=8, height=8, clear_color=(0.0, 0.0, 0.0, 1.0))
    assert isinstance(d.fragment, FragmentProgram) and repr(d.fragment) == "FragmentProgram('normal')"


@pytest.mark.parametrize("opts", [dict(samples=1), dict(samples=4), dict(samples=4, filter="tent")],
                         ids=["1spp", "msaa", "msaa-per-sample"])
def test_program_pass_is_bit_identical_on_long_short_clipped_and_flipped_runs(opts):
    """The program passes interpolate long runs run by run, short runs and pixels with
    several records as fragment lists, clipped records through the general path, and
    map a record whose vertices were reordered back to the face's vertex order: each
    path gives the reference colors exactly (one sample, MSAA resolved in the pass,
    MSAA with per-sample colors)."""
    from cgkit.raster._program_kernels import LONG_RUN

    wall = plane_grid(6.0, 4.0, nx=3, ny=2, axis="z")
    wv = np.asarray(wall.vertices) + [0.0, 0.0, -2.0]
    wn = np.tile([0.0, 0.0, 1.0], (wv.shape[0], 1))
    flipped = SF.copy()
    flipped[::2] = flipped[::2, ::-1]  # every other face wound the other way
    wf = np.asarray(wall.faces).copy()
    wf[::2] = wf[::2, ::-1]
    scene = ((GV, GF, GN), (wv, wf, wn), (SV, flipped, SN))
    for name in ("normal", "depth", "headlight", "headlight two-sided"):
        def draws(as_callable):
            out = []
            for v, f, n in scene:
                prog = _programs(v, n)[name]
                out.append(DrawCall(v, f, CAM.view_projection, (lambda fr, p=prog: p(fr)) if as_callable else prog))
            return out
        fast = render(draws(False), width=160, height=120, **opts)
        ref = render(draws(True), width=160, height=120, **opts)
        np.testing.assert_array_equal(fast.color, ref.color, err_msg=name)
    # the scene has what the test is about: long runs (the wall), short ones (the sphere),
    # clipped records (the ground) and visible reordered faces
    if opts["samples"] > 1:  # pixels with several records of one draw call
        st = fast.sample_triangle_id
        assert ((st != st[:, :, :1]).any(axis=2) & (fast.draw_id == 2)).sum() > 500
        return
    runs = {}
    for k in (1, 2):
        ids = np.where(fast.draw_id == k, fast.triangle_id, -1)
        lengths = []
        for row in ids:
            starts = np.flatnonzero(np.r_[True, row[1:] != row[:-1]])
            lengths += [n for s, n in zip(starts, np.diff(np.r_[starts, row.size])) if row[s] >= 0]
        runs[k] = np.array(lengths)
    assert (runs[1] >= LONG_RUN).sum() > 50 and (runs[2] < LONG_RUN).sum() > 1000
    assert (fast.draw_id == 0).sum() > 2000
    assert np.isin(fast.triangle_id[fast.draw_id == 2], np.arange(0, len(SF), 2)).sum() > 500
