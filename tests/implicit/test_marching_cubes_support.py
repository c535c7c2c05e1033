"""Shared helpers for the marching-cubes tests: mesh topology and analytic fields."""

from __future__ import annotations

import numpy as np


def edge_counts(faces: np.ndarray, n_vertices: int):
    """Directed edges (E, 2) of the faces and how often each undirected edge occurs."""
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    und = np.sort(e, axis=1)
    _, counts = np.unique(und[:, 0] * (n_vertices + 1) + und[:, 1], return_counts=True)
    return e, counts


def is_closed_oriented(faces: np.ndarray, n_vertices: int) -> bool:
    """Every edge in exactly two faces, traversed once in each direction."""
    if len(faces) == 0:
        return True
    e, counts = edge_counts(faces, n_vertices)
    key = e[:, 0] * (n_vertices + 1) + e[:, 1]
    rkey = e[:, 1] * (n_vertices + 1) + e[:, 0]
    return bool(np.all(counts == 2) and len(np.unique(key)) == len(key) and np.isin(key, rkey).all())


def is_balanced(faces: np.ndarray, n_vertices: int) -> bool:
    """No holes in the chain sense: every directed edge occurs as often as its reverse."""
    if len(faces) == 0:
        return True
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    fwd, cf = np.unique(e[:, 0] * (n_vertices + 1) + e[:, 1], return_counts=True)
    rev, cr = np.unique(e[:, 1] * (n_vertices + 1) + e[:, 0], return_counts=True)
    return bool(np.array_equal(fwd, rev) and np.array_equal(cf, cr))


def is_vertex_manifold(faces: np.ndarray) -> bool:
    """The faces around every vertex form one fan (a single cycle of neighbours)."""
    by_vertex: dict[int, dict[int, int]] = {}
    for a, b, c in faces:
        for v, p, q in ((a, b, c), (b, c, a), (c, a, b)):
            nxt = by_vertex.setdefault(int(v), {})
            if int(p) in nxt:
                return False
            nxt[int(p)] = int(q)
    for nxt in by_vertex.values():
        start = next(iter(nxt))
        cur, steps = nxt[start], 1
        while cur != start:
            if cur not in nxt:
                return False
            cur, steps = nxt[cur], steps + 1
        if steps != len(nxt):
            return False
    return True


def euler_characteristic(faces: np.ndarray, n_vertices: int) -> int:
    _, counts = edge_counts(faces, n_vertices)
    return len(np.unique(faces)) - len(counts) + len(faces)


def triangle_areas(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    v = vertices[faces]
    return 0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)


def signed_volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    v = vertices[faces]
    return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)


def has_duplicate_faces(faces: np.ndarray) -> bool:
    return len(np.unique(np.sort(faces, axis=1), axis=0)) != len(faces)


def has_duplicate_vertices(vertices: np.ndarray) -> bool:
    return len(np.unique(vertices, axis=0)) != len(vertices)


def assert_sound(mesh, *, vertex_manifold: bool = True) -> None:
    """Closed, oriented, no duplicate faces or vertices, no zero-area triangles."""
    f = mesh.faces
    assert is_closed_oriented(f, mesh.n_vertices)
    assert not has_duplicate_faces(f)
    assert not has_duplicate_vertices(mesh.vertices)
    if len(f):
        assert triangle_areas(mesh.vertices, f).min() > 0
    if vertex_manifold:
        assert is_vertex_manifold(f)


def grid(n: int, lo: float = -1.0, hi: float = 1.0):
    """Cubic grid: (X, Y, Z) in ij indexing, spacing (3,), origin (3,)."""
    x = np.linspace(lo, hi, n)
    h = x[1] - x[0]
    X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
    return (X, Y, Z), np.array([h, h, h]), np.array([lo, lo, lo])
