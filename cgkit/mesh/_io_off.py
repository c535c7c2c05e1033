"""OFF reading and writing (positions, faces, optional vertex colors as COFF).

trimesh's OFF exporter rounds coordinates to 10 digits; cgkit writes ``repr``
floats so round trips are exact.
"""

from __future__ import annotations

import numpy as np

from .mesh import Mesh


class OffError(ValueError):
    """A malformed OFF file (the message names the file)."""


def parse_off(text, name, *, triangulate=False):
    """Parse OFF text into a Mesh."""
    lines = [ln.split("#", 1)[0].strip() for ln in text.splitlines()]
    lines = [ln for ln in lines if ln]
    first = lines[0].split() if lines else [""]
    header, rest = first[0].upper(), first[1:]
    if not header.endswith("OFF"):
        raise OffError(f"{name}: not an OFF file (missing the 'OFF' header)")
    colored = header.startswith("C")
    pos = 1
    try:
        counts = rest if rest else lines[pos].split()
        if not rest:
            pos += 1
        nv, nf = int(counts[0]), int(counts[1])
    except (IndexError, ValueError):
        raise OffError(f"{name}: missing or bad vertex/face counts") from None
    if len(lines) < pos + nv + nf:
        raise OffError(f"{name}: file is truncated (expected {nv} vertices and {nf} faces)")
    try:
        vals = [[float(x) for x in lines[pos + i].split()] for i in range(nv)]
    except ValueError as exc:
        raise OffError(f"{name}: bad vertex line ({exc})") from None
    need = 3 + (3 if colored else 0)
    if any(len(r) < need for r in vals):
        raise OffError(f"{name}: a vertex line has fewer than {need} values")
    width = min(min((len(r) for r in vals), default=need), 7) if colored else 3
    A = np.array([r[:width] for r in vals], dtype=np.float64).reshape(-1, width)
    V = A[:, :3].reshape(-1, 3)
    tris = []
    for i in range(nf):
        try:
            p = [int(x) for x in lines[pos + nv + i].split()]
        except ValueError:
            raise OffError(f"{name}: bad face line {i + 1}") from None
        if not p or len(p) < p[0] + 1 or p[0] < 3:
            raise OffError(f"{name}: face {i + 1} is truncated or has fewer than 3 vertices")
        k, idx = p[0], p[1:p[0] + 1]
        if k > 3 and not triangulate:
            raise OffError(f"{name}: face {i + 1} has {k} vertices; the mesh has polygons "
                           "(pass triangulate=True to fan-triangulate them)")
        tris += [(idx[0], idx[j], idx[j + 1]) for j in range(1, k - 1)]
    F = np.array(tris, dtype=np.int64).reshape(-1, 3)
    if F.size and (F.min() < 0 or F.max() >= nv):
        raise OffError(f"{name}: face index out of range (have {nv} vertices)")
    if not np.isfinite(A).all():
        raise OffError(f"{name}: non-finite value in the vertices")
    kw = {}
    if colored:
        C = A[:, 3:]
        kw["colors"] = C / 255.0 if C.size and C.max() > 1.0 else C
    return Mesh(V, F, **kw)


def format_off(mesh):
    """OFF text (COFF when the mesh has colors)."""
    rows = mesh.vertices if mesh.colors is None else np.concatenate([mesh.vertices, mesh.colors], axis=1)
    out = ["COFF\n" if mesh.colors is not None else "OFF\n", f"{mesh.n_vertices} {mesh.n_faces} 0\n"]
    out += [" ".join(repr(float(x)) for x in r) + "\n" for r in rows]
    out += [f"3 {a} {b} {c}\n" for a, b, c in mesh.faces.tolist()]
    return "".join(out)
