"""View a cgkit mesh with pyvista: smooth shading from the mesh's own normals,
optionally a checker texture through its uv.

    python demos/pyvista_view.py meshes/teapot.obj                # interactive window
    python demos/pyvista_view.py meshes/torus.obj --checker --off-screen --output torus.png

Run each pyvista (OpenGL) user in its own process (see PITFALLS.md).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from cgkit.mesh.convert import to_pyvista  # noqa: E402
from cgkit.mesh.io import read_mesh  # noqa: E402


def checker(n=8, size=256):
    """An (size, size, 3) uint8 checkerboard with n squares per side (for a uv texture)."""
    i = (np.arange(size) * n // size)
    board = (i[:, None] + i[None, :]) % 2
    return np.where(board[..., None] == 1, [230, 120, 40], [240, 240, 240]).astype(np.uint8)


def render(mesh, *, off_screen=False, output=None, size=(640, 480), use_checker=False):
    """Show ``mesh`` in a pyvista window (or render it off screen to ``output``).

    Returns the rendered image as an (H, W, 3) uint8 array (top row first),
    or None when shown interactively.
    """
    import pyvista as pv

    poly = to_pyvista(mesh)
    plotter = pv.Plotter(off_screen=off_screen, window_size=list(size))
    kwargs = dict(smooth_shading=mesh.normals is not None, specular=0.3)
    if use_checker and mesh.uv is not None:
        kwargs["texture"] = pv.numpy_to_texture(checker())
    else:
        kwargs["color"] = "#c8a064"
    plotter.add_mesh(poly, **kwargs)
    plotter.set_background("#1e2430")
    # cgkit's world is y-up: look from the front-right, slightly above.
    lo, hi = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
    center, radius = (lo + hi) / 2, max(float(np.linalg.norm(hi - lo)) / 2, 1e-9)
    direction = np.array([0.55, 0.45, 1.0]) / np.linalg.norm([0.55, 0.45, 1.0])
    plotter.camera_position = [tuple(center + 2.6 * radius * direction), tuple(center), (0.0, 1.0, 0.0)]
    if not off_screen:
        plotter.show(title="cgkit mesh")
        return None
    image = plotter.screenshot(str(output) if output else None, return_img=True)
    plotter.close()
    return image


def main(argv=None):
    parser = argparse.ArgumentParser(description="View a mesh file with pyvista.")
    parser.add_argument("mesh", nargs="?", default=str(ROOT / "meshes" / "teapot.obj"))
    parser.add_argument("--off-screen", action="store_true", help="render without a window")
    parser.add_argument("--output", help="PNG file to write (off screen)")
    parser.add_argument("--size", type=int, nargs=2, default=(640, 480), metavar=("W", "H"))
    parser.add_argument("--checker", action="store_true", help="texture the mesh through its uv")
    parser.add_argument("--triangulate", action="store_true", help="fan-triangulate polygons on reading")
    args = parser.parse_args(argv)
    mesh = read_mesh(args.mesh, triangulate=args.triangulate)
    return render(mesh, off_screen=args.off_screen, output=args.output, size=tuple(args.size),
                  use_checker=args.checker)


if __name__ == "__main__":
    main()
