"""Buffers kept between renders: reused for temporaries only, never aliasing an output."""

import threading

import numpy as np
import pytest

from cgkit.mesh import icosphere
from cgkit.raster import (DrawCall, headlight_program, rasterize, release_scratch, render, render_mesh,
                          scratch_bytes, scratch_limit, set_scratch_limit)
from cgkit.raster import scratch
from cgkit.transform import Camera

from tests.raster._raster_reference import clip_from_screen


@pytest.fixture(autouse=True)
def _default_limit():
    limit = scratch_limit()
    yield
    set_scratch_limit(limit)


def _mesh_render(subdiv, samples, eye=(0.0, 0.4, 3.0)):
    m = icosphere(level=subdiv)
    cam = Camera(eye=eye, target=(0, 0, 0), up=(0, 1, 0), fov_y=0.9, aspect=4 / 3, near=0.5, far=10)
    return render_mesh(m.vertices, m.faces, cam, width=80, height=60, samples=samples, mode="shaded")


def _outputs(fb):
    names = ("color", "depth", "triangle_id", "draw_id", "sample_depth", "sample_triangle_id", "sample_color")
    return {k: None if getattr(fb, k) is None else np.array(getattr(fb, k)) for k in names}


@pytest.mark.parametrize("samples", [1, 4])
def test_a_later_render_leaves_an_earlier_framebuffer_untouched(samples):
    release_scratch()
    fb = _mesh_render(3, samples)  # its ids are derived on first access from the stored records
    color = fb.color.copy()
    assert scratch_bytes() > 0
    for level in (3, 4):  # the same buffer sizes (the pool hands the same buffers out again), larger ones
        other = _mesh_render(level, samples, eye=(1.0, -0.5, 2.5))
        assert not np.array_equal(other.color, color)
    after = _outputs(fb)  # the derived ids computed only now, after the other renders
    set_scratch_limit(0)
    ref = _outputs(_mesh_render(3, samples))
    np.testing.assert_array_equal(color, ref["color"])
    for k, v in ref.items():
        if v is None:
            assert after[k] is None
        else:
            np.testing.assert_array_equal(after[k], v, err_msg=k)


def test_renders_with_and_without_the_pool_are_identical():
    pooled = _outputs(_mesh_render(3, 4))
    pooled_again = _outputs(_mesh_render(3, 4))
    set_scratch_limit(0)
    assert scratch_bytes() == 0
    plain = _outputs(_mesh_render(3, 4))
    assert scratch_bytes() == 0
    for k, v in pooled.items():
        if v is not None:
            np.testing.assert_array_equal(plain[k], v, err_msg=k)
            np.testing.assert_array_equal(pooled_again[k], v, err_msg=k)


def test_the_pool_stays_within_its_limit_and_can_be_released():
    release_scratch()
    _mesh_render(3, 1)
    held = scratch_bytes()
    assert held > 0
    set_scratch_limit(held // 2)
    assert 0 < scratch_bytes() <= held // 2
    _mesh_render(3, 1)
    assert scratch_bytes() <= held // 2
    release_scratch()
    assert scratch_bytes() == 0


def test_buffers_of_one_session_do_not_overlap():
    release_scratch()
    with scratch.session() as s:
        a = s.empty((100, 3), np.float64)
        b = s.empty(300, np.int32)
        c = s.empty((0, 4), np.float64)
        a[:] = 1.0
        b[:] = 7
        assert a.shape == (100, 3) and a.dtype == np.float64 and a.flags.c_contiguous
        assert b.dtype == np.int32 and c.shape == (0, 4)
        assert not np.shares_memory(a, b)
        assert (a == 1.0).all() and (b == 7).all()
    with scratch.session() as s:  # reused, the smallest buffer that fits first
        d = s.empty(40, np.int64)
        assert d.base is not None and d.base.nbytes in (2400, 1200)


def test_a_render_inside_a_fragment_function_gets_its_own_buffers():
    xy = np.array([[2.0, 2.0], [30.0, 3.0], [10.0, 28.0]])
    clip = clip_from_screen(xy, 32, 32, z=0.2)
    faces = np.array([[0, 1, 2]])
    inner = {}

    def frag(frags):
        inner["fb"] = rasterize(clip, faces, width=32, height=32, samples=4)
        return np.repeat(frags.depth[:, None], 3, axis=1)

    outer = render([DrawCall(clip, faces, fragment=frag)], width=32, height=32)
    alone = rasterize(clip, faces, width=32, height=32, samples=4)
    np.testing.assert_array_equal(inner["fb"].sample_depth, alone.sample_depth)
    np.testing.assert_array_equal(inner["fb"].triangle_id, alone.triangle_id)
    np.testing.assert_array_equal(outer.color[..., 0], np.where(outer.triangle_id >= 0, outer.depth, 0))


def test_threads_keep_separate_pools():
    ref = {n: _outputs(_mesh_render(n, 1))["color"] for n in (2, 3)}
    out, errors = {}, []

    def work(n):
        try:
            for _ in range(3):
                out.setdefault(n, []).append(_mesh_render(n, 1).color.copy())
        except Exception as e:  # reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(n,)) for n in (2, 3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for n, colors in out.items():
        for c in colors:
            np.testing.assert_array_equal(c, ref[n])


@pytest.mark.parametrize("value, exc", [(-1, ValueError), (1.5, TypeError), (True, TypeError), ("8", TypeError)])
def test_bad_limits_are_rejected(value, exc):
    with pytest.raises(exc, match="nbytes"):
        set_scratch_limit(value)


def test_shaded_program_draws_use_the_pool_too():
    m = icosphere(level=3)
    cam = Camera(eye=(0, 0, 3), target=(0, 0, 0), up=(0, 1, 0), fov_y=0.9, aspect=1.0, near=0.5, far=10)
    release_scratch()
    prog = headlight_program(m.vertices, m.vertices, (0, 0, 3))
    d = DrawCall(m.vertices, m.faces, transform=cam.view_projection, fragment=prog)
    a = render([d], width=40, height=40).color.copy()
    assert scratch_bytes() > 0
    b = render([d], width=40, height=40).color
    np.testing.assert_array_equal(a, b)
