"""Wavefront OBJ reading and writing with uv, normals and per-corner indices.

Written by hand because trimesh merges OBJ corners into vertices on load
(losing the per-corner ``f v/vt/vn`` indices). Floats are written with
``repr`` (17 significant digits), so a round trip is bit-exact.
"""

from __future__ import annotations

import numpy as np

from .mesh import Mesh


class ObjError(ValueError):
    """A malformed OBJ file (the message names the file and line)."""


def _fan(poly):
    return [(poly[0], poly[k], poly[k + 1]) for k in range(1, len(poly) - 1)]


def _resolve(tok, count, where):
    i = int(tok)
    if i > 0:
        return i - 1
    if i < 0:
        return count + i
    raise ObjError(f"{where}: index 0 is invalid in OBJ (indices start at 1)")


def parse_obj(text, name, *, triangulate=False):
    """Parse OBJ text into a Mesh; ``name`` is used in error messages."""
    v, vc, vt, vn = [], [], [], []
    fv, ft, fn = [], [], []
    has_t = has_n = None
    for lineno, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split()
        tag, args = parts[0], parts[1:]
        where = f"{name}, line {lineno}"
        try:
            if tag == "v":
                if len(args) not in (3, 4, 6, 7):
                    raise ObjError(f"{where}: a vertex needs 3 coordinates (optionally w or r g b); got {len(args)} values")
                nums = [float(a) for a in args]
                if len(nums) >= 6:
                    v.append(nums[:3])
                    vc.append(nums[3:])
                else:
                    v.append(nums[:3])  # a 4th value is the rational weight w; ignored
            elif tag == "vt":
                if len(args) not in (2, 3):
                    raise ObjError(f"{where}: a texture coordinate needs 2 values; got {len(args)}")
                vt.append([float(a) for a in args[:2]])
            elif tag == "vn":
                if len(args) != 3:
                    raise ObjError(f"{where}: a normal needs 3 values; got {len(args)}")
                vn.append([float(a) for a in args])
            elif tag == "f":
                if len(args) < 3:
                    raise ObjError(f"{where}: a face needs at least 3 corners; got {len(args)}")
                if len(args) > 3 and not triangulate:
                    raise ObjError(f"{where}: face with {len(args)} corners; the mesh has polygons "
                                   "(pass triangulate=True to fan-triangulate them)")
                cv, ct, cn = [], [], []
                for corner in args:
                    sub = corner.split("/")
                    if len(sub) > 3 or sub[0] == "":
                        raise ObjError(f"{where}: bad face corner {corner!r}")
                    cv.append(_resolve(sub[0], len(v), where))
                    t = len(sub) > 1 and sub[1] != ""
                    n = len(sub) > 2 and sub[2] != ""
                    if has_t is None:
                        has_t, has_n = t, n
                    if t != has_t or n != has_n:
                        raise ObjError(f"{where}: faces mix corners with and without uv/normal indices")
                    if t:
                        ct.append(_resolve(sub[1], len(vt), where))
                    if n:
                        cn.append(_resolve(sub[2], len(vn), where))
                fv.extend(_fan(cv))
                if has_t:
                    ft.extend(_fan(ct))
                if has_n:
                    fn.extend(_fan(cn))
            # o, g, s, usemtl, mtllib, l, p ...: grouping and materials are not part of a Mesh.
        except ValueError as exc:
            if isinstance(exc, ObjError):
                raise
            raise ObjError(f"{where}: cannot parse {raw.strip()!r} ({exc})") from None
    if vc and len(vc) != len(v):
        raise ObjError(f"{name}: only some vertices carry colors ({len(vc)} of {len(v)})")
    V = np.array(v, dtype=np.float64).reshape(-1, 3)
    F = np.array(fv, dtype=np.int64).reshape(-1, 3)
    kw = {}
    if vc:
        kw["colors"] = np.array(vc, dtype=np.float64)
    for key, idx_key, vals, idx, dim in (("uv", "uv_faces", vt, ft, 2), ("normals", "normal_faces", vn, fn, 3)):
        if not idx:
            continue
        A = np.array(vals, dtype=np.float64).reshape(-1, dim)
        I = np.array(idx, dtype=np.int64).reshape(-1, 3)
        if I.size and (I.min() < 0 or I.max() >= A.shape[0]):
            raise ObjError(f"{name}: face {key} index out of range (have {A.shape[0]})")
        if A.shape[0] == V.shape[0] and np.array_equal(I, F):
            kw[key] = A  # per-vertex: the indices repeat the position indices
        else:
            kw[key], kw[idx_key] = A, I
    if F.size and (F.min() < 0 or F.max() >= V.shape[0]):
        raise ObjError(f"{name}: face vertex index out of range (have {V.shape[0]} vertices)")
    for key, arr in (("vertices", V), *((k, a) for k, a in kw.items() if not k.endswith("faces"))):
        if not np.isfinite(arr).all():
            bad = int(np.argwhere(~np.isfinite(arr))[0, 0])
            raise ObjError(f"{name}: non-finite value in {key} (entry {bad})")
    return Mesh(V, F, **kw)


def _rows(prefix, a):
    return "".join(prefix + " ".join(repr(float(x)) for x in row) + "\n" for row in a)


def format_obj(mesh):
    """OBJ text for a Mesh (colors appended to ``v`` lines; no tangents)."""
    out = ["# written by cgkit\n"]
    if mesh.colors is not None:
        out.append(_rows("v ", np.concatenate([mesh.vertices, mesh.colors], axis=1)))
    else:
        out.append(_rows("v ", mesh.vertices))
    if mesh.uv is not None:
        out.append(_rows("vt ", mesh.uv))
    if mesh.normals is not None:
        out.append(_rows("vn ", mesh.normals))
    F = mesh.faces + 1
    T = None if mesh.uv is None else (mesh.uv_faces if mesh.uv_faces is not None else mesh.faces) + 1
    N = None if mesh.normals is None else (mesh.normal_faces if mesh.normal_faces is not None else mesh.faces) + 1
    if T is not None and N is not None:
        corner, cols = "%d/%d/%d", np.stack([F, T, N], axis=2)
    elif T is not None:
        corner, cols = "%d/%d", np.stack([F, T], axis=2)
    elif N is not None:
        corner, cols = "%d//%d", np.stack([F, N], axis=2)
    else:
        corner, cols = "%d", F[:, :, None]
    fmt = "f " + " ".join([corner] * 3) + "\n"
    out.append("".join([fmt % tuple(row) for row in cols.reshape(F.shape[0], 3 * cols.shape[2]).tolist()]))
    return "".join(out)
