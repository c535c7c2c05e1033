"""cgkit.raster: a watertight, clipped, perspective-correct rasterizer.

Pipeline (course order): vertex processing, triangle setup with homogeneous
clipping (:func:`triangle_setup`), tiled rasterization with exact integer
edge functions and a top-left fill rule (:func:`visibility_pass`), z-buffer,
deferred fragment processing (:class:`Fragments`), multisampling and resolve.

Entry points: :func:`render` (several :class:`DrawCall` into one
:class:`Framebuffer`), :func:`rasterize` (one batch of clip-space triangles),
:func:`render_mesh` (a mesh with a default normal / depth / shaded look).
Built-in fragment programs (:mod:`cgkit.raster.programs`) are shaded inside
the deferred kernel. A render's temporaries come from buffers kept between
calls, and its framebuffer arrays from blocks reused once no earlier frame
refers to them (:mod:`cgkit.raster.scratch`).
"""

from .framebuffer import Framebuffer
from .fragments import Fragments
from .samples import PATTERNS, sample_pattern
from .reconstruct import FILTERS, resolve
from .setup import Geometry, triangle_setup
from .visibility import coverage_counts, visibility_pass
from .pipeline import DrawCall, rasterize, render
from .programs import FragmentProgram, depth_program, headlight_program, normal_program
from .mesh_render import MODES, render_mesh
from .scratch import (frame_pool_bytes, frame_pool_limit, release_scratch, scratch_bytes, scratch_limit,
                      set_frame_pool_limit, set_scratch_limit)

__all__ = [
    "Framebuffer", "Fragments", "PATTERNS", "sample_pattern", "FILTERS", "resolve",
    "Geometry", "triangle_setup", "visibility_pass", "coverage_counts", "DrawCall", "rasterize", "render",
    "FragmentProgram", "depth_program", "headlight_program", "normal_program", "MODES", "render_mesh",
    "release_scratch", "scratch_bytes", "scratch_limit", "set_scratch_limit", "frame_pool_bytes", "frame_pool_limit",
    "set_frame_pool_limit",
]
