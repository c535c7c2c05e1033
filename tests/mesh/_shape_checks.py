"""Checks shared by the primitive, teapot and subdivision tests."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree


def weld(vertices, faces, tol=0.0):
    """Merge vertices closer than ``tol`` (exactly equal for tol = 0); return (labels, faces)."""
    V = np.asarray(vertices)
    if tol == 0.0:
        _, inv = np.unique(V, axis=0, return_inverse=True)
        lab = inv.reshape(-1)
    else:
        pairs = cKDTree(V).query_pairs(tol, output_type="ndarray")
        G = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(V),) * 2)
        _, lab = connected_components(G, directed=False)
    return lab, lab[np.asarray(faces)]


def edge_use(faces):
    """(undirected edge use counts histogram, max directed edge multiplicity)."""
    F = np.asarray(faces)
    de = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    _, dcount = np.unique(de, axis=0, return_counts=True)
    _, ucount = np.unique(np.sort(de, axis=1), axis=0, return_counts=True)
    return np.bincount(ucount), int(dcount.max())


def signed_volume(vertices, faces):
    V, F = np.asarray(vertices), np.asarray(faces)
    return float(np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6.0)


def face_normal_agreement(mesh):
    """cos of the angle between each face's geometric normal and its corners' mean normal."""
    V, F = mesh.vertices, mesh.faces
    fn = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    fn /= np.linalg.norm(fn, axis=1, keepdims=True)
    nf = mesh.normal_faces if mesh.normal_faces is not None else F
    mean = mesh.normals[nf].mean(axis=1)
    return np.einsum("ij,ij->i", fn, mean / np.linalg.norm(mean, axis=1, keepdims=True))
