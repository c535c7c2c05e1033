"""The Framebuffer and the one top-row-first conversion."""

import numpy as np
import pytest

from cgkit.image import buffer_to_image
from cgkit.raster import rasterize

from tests.raster._raster_reference import clip_from_screen


def _fb(samples=1):
    xy = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 2.0]])  # bottom-left corner of a 4 x 4 screen
    return rasterize(clip_from_screen(xy, 4, 4), [[0, 1, 2]], width=4, height=4, samples=samples)


def test_buffers_are_y_up_and_image_is_top_row_first():
    fb = _fb()
    assert fb.color.shape == (4, 4, 3) and fb.color.dtype == np.float32
    assert fb.depth.shape == (4, 4) and fb.depth.dtype == np.float32
    assert fb.triangle_id.dtype == np.int32 and fb.draw_id.dtype == np.int32
    # row 0 is the bottom row: the hypotenuse x + 2y = 4 passes x = 3 at the row's centers
    np.testing.assert_array_equal(fb.triangle_id[0], [0, 0, 0, -1])
    assert (fb.triangle_id[2:] == -1).all()
    img = fb.image()
    np.testing.assert_array_equal(img, fb.color[::-1])
    np.testing.assert_array_equal(fb.image("triangle_id"), fb.triangle_id[::-1])
    assert (fb.width, fb.height, fb.samples, fb.antialias) == (4, 4, 1, "none")
    assert fb.sample_depth is None and fb.sample_color is None


def test_multisample_buffers():
    fb = _fb(4)
    assert fb.sample_depth.shape == (4, 4, 4) and fb.sample_depth.dtype == np.float32
    assert fb.sample_triangle_id.shape == (4, 4, 4) and fb.sample_triangle_id.dtype == np.int32
    assert fb.sample_draw_id is None  # one draw call: all covered samples are draw 0
    assert fb.sample_color is None  # MSAA with the box resolve keeps no sample colors
    np.testing.assert_array_equal(fb.image("sample_depth"), fb.sample_depth[::-1])


def test_framebuffer_is_frozen():
    fb = _fb()
    with pytest.raises(AttributeError):
        fb.color = None


def test_buffer_to_image_rejects_a_vector():
    with pytest.raises(ValueError, match="buffer"):
        buffer_to_image(np.zeros(3))


def test_image_rejects_unknown_or_missing_buffers():
    fb = _fb()
    with pytest.raises(ValueError, match="buffer"):
        fb.image("normals")
    with pytest.raises(ValueError, match="buffer"):
        fb.image("sample_color")
