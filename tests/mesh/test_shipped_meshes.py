"""The OBJ files in meshes/ are exactly what meshes/make_meshes.py makes."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from cgkit.mesh.io import read_mesh

from ._shape_checks import edge_use, face_normal_agreement, signed_volume, weld

MESHES = Path(__file__).resolve().parents[2] / "meshes"


def _script():
    spec = importlib.util.spec_from_file_location("make_meshes", MESHES / "make_meshes.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_shipped_meshes_equal_script_output(tmp_path):
    written = _script().main([str(tmp_path)])
    names = sorted(p.name for p in written)
    assert names == sorted(p.name for p in MESHES.glob("*.obj"))
    for name in names:
        assert (tmp_path / name).read_bytes() == (MESHES / name).read_bytes(), name


@pytest.mark.parametrize("name", sorted(p.name for p in MESHES.glob("*.obj")))
def test_shipped_mesh_is_small_with_uv_normals_and_outward(name):
    path = MESHES / name
    assert path.stat().st_size < 300 * 1024
    m = read_mesh(path)
    assert m.uv is not None and m.normals is not None
    assert (face_normal_agreement(m) > 0.0).all()
    if name in ("plane.obj", "teapot.obj"):
        return
    assert signed_volume(m.vertices, m.faces) > 0
    _, Fw = weld(m.vertices, m.faces)
    hist, directed = edge_use(Fw)
    assert hist.nonzero()[0].tolist() == [2] and directed == 1  # watertight after welding seams


def test_sdf_blob_vertices_lie_on_the_surface():
    mod = _script()
    m = read_mesh(MESHES / "sdf_blob.obj")
    d = mod.blob_sdf()(m.vertices)
    step = 2.2 / 25
    assert np.abs(d).max() < 0.1 * step
    # outward: the SDF grows along the stored normals
    assert (mod.blob_sdf()(m.vertices + 1e-3 * m.normals) > d).all()
