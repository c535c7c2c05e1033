"""PLY reading (ascii, binary little and big endian) and writing (binary, float64).

trimesh's PLY exporter stores positions and normals as float32 and its loader
drops custom vertex properties, so cgkit reads and writes PLY itself: the
written file is standard PLY (trimesh, MeshLab and others read it) holding
``x y z`` (double), ``nx ny nz``, ``s t``, ``red green blue [alpha]`` (double,
linear [0, 1]) and ``tx ty tz [tw]``. Colors stored as ``uchar`` by other
programs are divided by 255 on reading.
"""

from __future__ import annotations

import numpy as np

from .mesh import Mesh


class PlyError(ValueError):
    """A malformed PLY file (the message names the file)."""


_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
          "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
          "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}


def _header(data, name):
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise PlyError(f"{name}: not a PLY file (missing 'ply' magic or 'end_header')")
    nl = data.find(b"\n", end)
    body = nl + 1 if nl >= 0 else len(data)
    fmt, elements = None, []
    for line in data[:end].decode("ascii", "replace").splitlines()[1:]:
        try:
            fmt = _header_line(line.split(), fmt, elements, name)
        except (KeyError, IndexError, ValueError) as exc:
            if isinstance(exc, PlyError):
                raise
            raise PlyError(f"{name}: malformed PLY header line {line!r}") from None
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise PlyError(f"{name}: unsupported PLY format {fmt!r}")
    return fmt, elements, body


def _header_line(p, fmt, elements, name):
    """Apply one split header line; return the (possibly updated) format."""
    if not p or p[0] in ("comment", "obj_info"):
        return fmt
    if p[0] == "format":
        return p[1]
    if p[0] == "element":
        elements.append((p[1], int(p[2]), []))
    elif p[0] == "property":
        if not elements:
            raise PlyError(f"{name}: property before any element")
        if p[1] == "list":
            elements[-1][2].append((p[4], "list", _TYPES[p[2]], _TYPES[p[3]]))
        else:
            if p[1] not in _TYPES:
                raise PlyError(f"{name}: unknown property type {p[1]!r}")
            elements[-1][2].append((p[2], _TYPES[p[1]], None, None))
    return fmt


def _read_binary(data, pos, count, props, endian, name, elem):
    if all(kind != "list" for _, kind, _, _ in props):
        dt = np.dtype([(p, endian + kind) for p, kind, _, _ in props])
        need = dt.itemsize * count
        if pos + need > len(data):
            raise PlyError(f"{name}: file is truncated in element {elem!r}")
        rec = np.frombuffer(data, dtype=dt, count=count, offset=pos)
        return {p: rec[p].astype(np.float64 if kind[0] == "f" else np.int64) for p, kind, _, _ in props}, pos + need
    if len(props) == 1:
        # Fast path: all faces triangles (checked after the structured read).
        p, _, ct, it = props[0]
        dt = np.dtype([("n", endian + ct), ("i", endian + it, (3,))])
        if pos + dt.itemsize * count <= len(data):
            rec = np.frombuffer(data, dtype=dt, count=count, offset=pos)
            if count == 0 or (rec["n"] == 3).all():
                return {p: rec["i"].astype(np.int64)}, pos + dt.itemsize * count
    out = {p: [] for p, _, _, _ in props}
    for _ in range(count):
        for p, kind, ct, it in props:
            if kind == "list":
                csz = np.dtype(ct).itemsize
                if pos + csz > len(data):
                    raise PlyError(f"{name}: file is truncated in element {elem!r}")
                n = int(np.frombuffer(data, endian + ct, 1, pos)[0])
                pos += csz
                isz = np.dtype(it).itemsize * n
                if pos + isz > len(data):
                    raise PlyError(f"{name}: file is truncated in element {elem!r}")
                out[p].append(np.frombuffer(data, endian + it, n, pos).astype(np.int64))
                pos += isz
            else:
                sz = np.dtype(kind).itemsize
                if pos + sz > len(data):
                    raise PlyError(f"{name}: file is truncated in element {elem!r}")
                out[p].append(np.frombuffer(data, endian + kind, 1, pos)[0])
                pos += sz
    return out, pos


def _read_ascii(tokens, pos, count, props, name, elem):
    out = {p: [] for p, _, _, _ in props}
    try:
        for _ in range(count):
            for p, kind, _, _ in props:
                if kind == "list":
                    n = int(tokens[pos])
                    out[p].append(np.array(tokens[pos + 1:pos + 1 + n], dtype=np.int64))
                    if len(out[p][-1]) != n:
                        raise IndexError
                    pos += 1 + n
                else:
                    out[p].append(float(tokens[pos]))
                    pos += 1
    except (IndexError, ValueError):
        raise PlyError(f"{name}: file is truncated or malformed in element {elem!r}") from None
    return out, pos


def _faces(lists, triangulate, name):
    if isinstance(lists, np.ndarray):
        return lists.reshape(-1, 3)
    sizes = np.array([len(f) for f in lists], dtype=np.int64)
    if sizes.size and sizes.min() < 3:
        raise PlyError(f"{name}: a face has fewer than 3 vertices")
    if sizes.size and sizes.max() > 3 and not triangulate:
        raise PlyError(f"{name}: the mesh has polygons (up to {sizes.max()} corners); "
                       "pass triangulate=True to fan-triangulate them")
    tris = [(f[0], f[k], f[k + 1]) for f in lists for k in range(1, len(f) - 1)]
    return np.array(tris, dtype=np.int64).reshape(-1, 3)


def parse_ply(data, name, *, triangulate=False):
    """Parse PLY bytes into a Mesh."""
    fmt, elements, pos = _header(data, name)
    tokens = data[pos:].split() if fmt == "ascii" else None
    tpos = 0
    endian = "<" if fmt == "binary_little_endian" else ">"
    found = {}
    for elem, count, props in elements:
        if fmt == "ascii":
            found[elem], tpos = _read_ascii(tokens, tpos, count, props, name, elem)
        else:
            found[elem], pos = _read_binary(data, pos, count, props, endian, name, elem)
    vert = found.get("vertex")
    if vert is None or not all(k in vert for k in "xyz"):
        raise PlyError(f"{name}: no vertex element with x, y, z")
    col = lambda keys: np.stack([np.asarray(vert[k], dtype=np.float64) for k in keys], axis=1)
    V = col("xyz")
    face = found.get("face", {})
    key = "vertex_indices" if "vertex_indices" in face else "vertex_index"
    F = _faces(face.get(key, []), triangulate, name)
    kw = {}
    if all(k in vert for k in ("nx", "ny", "nz")):
        kw["normals"] = col(("nx", "ny", "nz"))
    for uvk in (("s", "t"), ("u", "v"), ("texture_u", "texture_v")):
        if all(k in vert for k in uvk):
            kw["uv"] = col(uvk)
            break
    ck = [k for k in ("red", "green", "blue", "alpha") if k in vert]
    if len(ck) >= 3:
        kinds = {p: kind for p, kind, _, _ in next(e[2] for e in elements if e[0] == "vertex")}
        C = col(ck)
        if kinds[ck[0]][0] in "iu":
            C = C / 255.0
        kw["colors"] = C
    tk = [k for k in ("tx", "ty", "tz", "tw") if k in vert]
    if len(tk) >= 3:
        kw["tangents"] = col(tk)
    if F.size and (F.min() < 0 or F.max() >= V.shape[0]):
        raise PlyError(f"{name}: face index out of range (have {V.shape[0]} vertices)")
    for k, a in (("vertices", V), *kw.items()):
        if not np.isfinite(a).all():
            raise PlyError(f"{name}: non-finite value in {k}")
    return Mesh(V, F, **kw)


def format_ply(mesh):
    """Binary little-endian PLY bytes for a Mesh with per-vertex attributes."""
    cols = [("x", mesh.vertices[:, 0]), ("y", mesh.vertices[:, 1]), ("z", mesh.vertices[:, 2])]
    for names, a in ((("nx", "ny", "nz"), mesh.normals), (("s", "t"), mesh.uv),
                     (("red", "green", "blue", "alpha"), mesh.colors), (("tx", "ty", "tz", "tw"), mesh.tangents)):
        if a is not None:
            cols += [(names[k], a[:, k]) for k in range(a.shape[1])]
    n = mesh.n_vertices
    head = ["ply", "format binary_little_endian 1.0", "comment written by cgkit", f"element vertex {n}"]
    head += [f"property double {c}" for c, _ in cols]
    head += [f"element face {mesh.n_faces}", "property list uchar int vertex_indices", "end_header"]
    vrec = np.empty(n, dtype=[(c, "<f8") for c, _ in cols])
    for c, a in cols:
        vrec[c] = a
    frec = np.empty(mesh.n_faces, dtype=[("n", "u1"), ("i", "<i4", (3,))])
    frec["n"] = 3
    frec["i"] = mesh.faces
    return ("\n".join(head) + "\n").encode("ascii") + vrec.tobytes() + frec.tobytes()
