"""Make the small OBJ meshes the project ships in ``meshes/``.

Run from the repository root: ``python meshes/make_meshes.py`` (or pass an
output folder). Every file is made here from cgkit's own generators, so the
test suite can check that the shipped files equal what this script makes.

- ``cube.obj``, ``uv_sphere.obj``, ``icosphere.obj``, ``torus.obj``,
  ``cylinder.obj``, ``cone.obj``, ``plane.obj``: :mod:`cgkit.mesh.primitives`.
- ``teapot.obj``: the Utah teapot from its 32 Bezier patches.
- ``sdf_blob.obj``: an SDF model (a sphere smoothly united with a torus),
  meshed with scikit-image's marching cubes from an analytic SDF written
  below. (cgkit's implicit package will replace this when it lands.)

All files have uv and normals. Values are rounded to 6 decimals to keep the
files small (each well under 300 KB); seams are split as the generators
split them (see :mod:`cgkit.mesh.primitives`).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from cgkit.mesh.io import write_mesh  # noqa: E402
from cgkit.mesh.mesh import Mesh  # noqa: E402
from cgkit.mesh.primitives import (cone, cube, cylinder, icosphere, plane_grid, spherical_uv, torus,  # noqa: E402
                                   uv_sphere)
from cgkit.mesh.teapot import teapot  # noqa: E402

DECIMALS = 6


def blob_sdf(p):
    """Signed distance (negative inside) of a sphere smoothly united with a torus.

    The polynomial smooth minimum with k = 0.25 is a bound, not an exact
    distance, near the blend; fine for meshing on a grid.
    """
    sphere = np.linalg.norm(p, axis=-1) - 0.55
    q = np.stack([np.hypot(p[..., 0], p[..., 2]) - 0.75, p[..., 1]], axis=-1)
    tor = np.linalg.norm(q, axis=-1) - 0.18
    k = 0.25
    h = np.clip(0.5 + 0.5 * (tor - sphere) / k, 0.0, 1.0)
    return tor * (1 - h) + sphere * h - k * h * (1 - h)


def sdf_blob(n=26):
    """Mesh of :func:`blob_sdf` by marching cubes on an n^3 grid over [-1.1, 1.1]^3."""
    from skimage.measure import marching_cubes

    # An irrational offset keeps grid nodes off the iso-level (a node exactly at 0
    # makes zero-area faces; see PITFALLS.md).
    axis = np.linspace(-1.1, 1.1, n) + 1e-3 * np.sqrt(2)
    X, Y, Z = np.meshgrid(axis, axis, axis, indexing="ij")
    field = blob_sdf(np.stack([X, Y, Z], axis=-1))
    assert not (field == 0).any()
    step = axis[1] - axis[0]
    verts, faces, _, _ = marching_cubes(field, 0.0, spacing=(step, step, step), gradient_direction="ascent")
    verts = verts + axis[0]
    # Analytic-SDF normals: central differences of the field at the vertices.
    h = 1e-6
    grad = np.stack([(blob_sdf(verts + h * e) - blob_sdf(verts - h * e)) / (2 * h) for e in np.eye(3)], axis=1)
    normals = grad / np.linalg.norm(grad, axis=1, keepdims=True)
    faces = faces.astype(np.int64)
    tri = verts[faces]
    if np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() < 0:
        faces = faces[:, ::-1].copy()  # make the winding outward (positive signed volume)
    idx, faces, uv = spherical_uv(verts, faces)
    return Mesh(verts[idx], faces, normals=normals[idx], uv=uv)


def build_meshes():
    """The shipped meshes by file name, before rounding."""
    return {
        "plane.obj": plane_grid(2.0, 2.0, nx=4, ny=4, axis="y"),
        "cube.obj": cube(2.0),
        "uv_sphere.obj": uv_sphere(1.0, n_lon=32, n_lat=16),
        "icosphere.obj": icosphere(1.0, level=3),
        "torus.obj": torus(1.0, 0.3, n_major=48, n_minor=24),
        "cylinder.obj": cylinder(0.5, 2.0, n_segments=32, n_stacks=4),
        "cone.obj": cone(0.75, 2.0, n_segments=32, n_stacks=4),
        "teapot.obj": teapot(6),
        "sdf_blob.obj": sdf_blob(),
    }


def _rounded(mesh):
    r = lambda a: None if a is None else np.round(a, DECIMALS) + 0.0  # + 0.0 turns -0.0 into 0.0
    return mesh.replace(vertices=r(mesh.vertices), normals=r(mesh.normals), uv=r(mesh.uv))


def main(argv=None):
    """Write every mesh into the output folder (default: this script's folder)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default=str(Path(__file__).resolve().parent))
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, mesh in build_meshes().items():
        write_mesh(out / name, _rounded(mesh))
        written.append(out / name)
    return written


if __name__ == "__main__":
    for path in main():
        print(f"{path}  {path.stat().st_size / 1024:.0f} KB")
