"""Mesh -> level set -> re-initialization -> CSG with an analytic SDF -> mesh.

Run: ``python demos/implicit_level_set.py [--n N]``.
"""

import argparse
import sys
from pathlib import Path

import numpy as np
import trimesh

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import cgkit.implicit as im  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=64, help="grid samples per axis")
    args = ap.parse_args(argv)
    n = args.n
    h = 2.4 / (n - 1)
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.8)
    ls = im.level_set_from_mesh(mesh.vertices, mesh.faces, (n, n, n), origin=(-1.2,) * 3, spacing=h)
    print(f"level set {ls.shape}, Lipschitz bound {ls.lipschitz:.3f}")
    # distort it (same zero set) and restore a distance field
    distorted = im.LevelSet(ls.values * (1.5 + np.tanh(ls.values)), ls.origin, ls.spacing)
    fixed = im.reinitialize(distorted)
    err = np.abs(fixed.values - ls.values)
    print(f"re-initialization: max |d - d_mesh| = {err.max():.4f} (spacing {h:.4f})")
    carved = fixed - im.box(0.4, (0.7, 0.0, 0.5))
    out = im.mesh_sdf(carved, bounds=((-1.2,) * 3, (1.2,) * 3), resolution=n - 1)
    print(f"carved mesh: {out.n_vertices} vertices, {out.n_faces} faces")
    return out


if __name__ == "__main__":
    main()
