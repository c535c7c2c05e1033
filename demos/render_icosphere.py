"""Render a shaded icosphere with cgkit.raster and save it as a PNG.

Usage::

    python demos/render_icosphere.py --subdivisions 5 --width 640 --height 480 --samples 4 out.png
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def _srgb_encode(linear):
    """Linear [0, 1] to sRGB-encoded 8-bit (the conventions' rule for 8-bit files)."""
    c = np.clip(linear, 0.0, 1.0)
    s = np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)
    return np.round(s * 255).astype(np.uint8)


def main(argv=None):
    """Render and save; returns the Framebuffer."""
    import imageio.v3 as iio
    import trimesh

    from cgkit.raster import render_mesh
    from cgkit.transform import Camera

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("output", help="PNG file to write")
    p.add_argument("--subdivisions", type=int, default=5)
    p.add_argument("--width", type=int, default=640)
    p.add_argument("--height", type=int, default=480)
    p.add_argument("--samples", type=int, default=4)
    p.add_argument("--mode", default="shaded", choices=("normal", "depth", "shaded"))
    a = p.parse_args(argv)

    sphere = trimesh.creation.icosphere(subdivisions=a.subdivisions)
    cam = Camera(eye=(1.2, 0.9, 2.4), target=(0, 0, 0), up=(0, 1, 0), aspect=a.width / a.height)
    t = time.perf_counter()
    fb = render_mesh(sphere.vertices, sphere.faces, cam, width=a.width, height=a.height, samples=a.samples,
                     mode=a.mode)
    dt = time.perf_counter() - t
    iio.imwrite(a.output, _srgb_encode(fb.image()))  # top row first, as image files expect
    print(f"{len(sphere.faces)} triangles, {a.width}x{a.height}, {a.samples} spp: {dt * 1e3:.1f} ms -> {a.output}")
    return fb


if __name__ == "__main__":
    main()
