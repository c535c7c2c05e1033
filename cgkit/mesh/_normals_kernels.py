"""Numba kernels for face and vertex normals (no validation here; see normals.py).

Every kernel forms edge vectors ``v_j - v_i`` of one face before anything
else, so the arithmetic happens in the face's local frame: a mesh translated
far from the origin loses nothing beyond the rounding of its stored
coordinates.
"""

import math

import numpy as np

from .._numba import jit, num_threads, pjit, prange

# Weighting codes shared with normals.py.
UNIFORM = 0
AREA = 1
ANGLE = 2

#: A face is degenerate when |e1 x e2| <= DEGENERATE_SINE * |e1| |e2|: its cross
#: product is then no larger than its own rounding error (about eps |e1| |e2|),
#: so it has no meaningful normal. Exactly zero-area faces are the extreme case.
DEGENERATE_SINE = 16.0 * 2.220446049250313e-16
_SINE2 = DEGENERATE_SINE * DEGENERATE_SINE


# Rational minimax approximation of atan on |x| <= 0.66 (the coefficients of
# S. Moshier's Cephes library): atan(x) = x + x z P(z) / Q(z), z = x^2.
_P0, _P1, _P2, _P3, _P4 = (-8.750608600031904122785e-1, -1.615753718733365076637e1,
                           -7.500855792314704667340e1, -1.228866684490136173410e2,
                           -6.485021904942025371773e1)
_Q0, _Q1, _Q2, _Q3, _Q4 = (2.485846490142306297962e1, 1.650270098316988542046e2,
                           4.328810604912902668951e2, 4.853903996359136964868e2,
                           1.945506571482613964425e2)


@jit
def angle_weight(r, d):
    """atan2(r, d) for r > 0, to within 5e-16 absolute, without a libm call.

    Reduces to t = min(r, |d|) / max(r, |d|) in [0, 1], then to |x| <= 0.66
    with atan(t) = pi/4 + atan((t - 1) / (t + 1)), evaluates the rational
    approximation, and undoes the reductions by reflection. Inlined into the
    scatter loop it costs about half of ``math.atan2``; weights only need
    absolute accuracy, and ``corner_angles`` keeps ``math.atan2``.
    """
    ad = abs(d)
    t = min(r, ad) / max(r, ad)
    big = t > 0.66
    x = (t - 1.0) / (t + 1.0) if big else t
    z = x * x
    p = (((_P0 * z + _P1) * z + _P2) * z + _P3) * z + _P4
    q = ((((z + _Q0) * z + _Q1) * z + _Q2) * z + _Q3) * z + _Q4
    a = x + x * (z * p / q)
    if big:
        a += 0.25 * math.pi
    if r > ad:
        a = 0.5 * math.pi - a
    if d < 0.0:
        a = math.pi - a
    return a


@jit
def _corner_angles3(ax, ay, az, bx, by, bz, cx, cy, cz, r):
    """Interior angles at a, b, c of one triangle, atan2(|cross|, dot) form.

    ``r`` is |(b - a) x (c - a)| (twice the area); every corner's cross product
    has that length, so one square root serves all three corners.
    """
    abx, aby, abz = bx - ax, by - ay, bz - az
    acx, acy, acz = cx - ax, cy - ay, cz - az
    bcx, bcy, bcz = cx - bx, cy - by, cz - bz
    d0 = abx * acx + aby * acy + abz * acz
    d1 = -(abx * bcx + aby * bcy + abz * bcz)
    d2 = acx * bcx + acy * bcy + acz * bcz
    return math.atan2(r, d0), math.atan2(r, d1), math.atan2(r, d2)


@jit
def face_normals_kernel(vertices, faces, normals, areas, valid):
    """Unit normals (zero for degenerate faces), areas and validity per face."""
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        ux = vertices[i1, 0] - vertices[i0, 0]
        uy = vertices[i1, 1] - vertices[i0, 1]
        uz = vertices[i1, 2] - vertices[i0, 2]
        wx = vertices[i2, 0] - vertices[i0, 0]
        wy = vertices[i2, 1] - vertices[i0, 1]
        wz = vertices[i2, 2] - vertices[i0, 2]
        cx = uy * wz - uz * wy
        cy = uz * wx - ux * wz
        cz = ux * wy - uy * wx
        r2 = cx * cx + cy * cy + cz * cz
        r = math.sqrt(r2)
        areas[f] = 0.5 * r
        if r2 > _SINE2 * (ux * ux + uy * uy + uz * uz) * (wx * wx + wy * wy + wz * wz):
            normals[f, 0] = cx / r
            normals[f, 1] = cy / r
            normals[f, 2] = cz / r
            valid[f] = True
        else:
            normals[f, 0] = 0.0
            normals[f, 1] = 0.0
            normals[f, 2] = 0.0
            valid[f] = False


@jit
def corner_angles_kernel(vertices, faces, angles):
    """Interior angle at each corner of each face, radians in [0, pi]."""
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        ax, ay, az = vertices[i0, 0], vertices[i0, 1], vertices[i0, 2]
        bx, by, bz = vertices[i1, 0], vertices[i1, 1], vertices[i1, 2]
        qx, qy, qz = vertices[i2, 0], vertices[i2, 1], vertices[i2, 2]
        ux, uy, uz = bx - ax, by - ay, bz - az
        wx, wy, wz = qx - ax, qy - ay, qz - az
        cx = uy * wz - uz * wy
        cy = uz * wx - ux * wz
        cz = ux * wy - uy * wx
        r = math.sqrt(cx * cx + cy * cy + cz * cz)
        a0, a1, a2 = _corner_angles3(ax, ay, az, bx, by, bz, qx, qy, qz, r)
        angles[f, 0] = a0
        angles[f, 1] = a1
        angles[f, 2] = a2


@jit
def _scatter_faces(vertices, faces, weighting, out, lo, hi):
    """Add the weighted unit normals of faces ``lo:hi`` to the rows of their vertices."""
    for f in range(lo, hi):
        # Validated indices are non-negative: unsigned ones spare numba's
        # negative-index wraparound on every one of the 18 row accesses.
        i0, i1, i2 = np.uint64(faces[f, 0]), np.uint64(faces[f, 1]), np.uint64(faces[f, 2])
        ax, ay, az = vertices[i0, 0], vertices[i0, 1], vertices[i0, 2]
        ux = vertices[i1, 0] - ax
        uy = vertices[i1, 1] - ay
        uz = vertices[i1, 2] - az
        wx = vertices[i2, 0] - ax
        wy = vertices[i2, 1] - ay
        wz = vertices[i2, 2] - az
        cx = uy * wz - uz * wy
        cy = uz * wx - ux * wz
        cz = ux * wy - uy * wx
        r2 = cx * cx + cy * cy + cz * cz
        if r2 <= _SINE2 * (ux * ux + uy * uy + uz * uz) * (wx * wx + wy * wy + wz * wz):
            continue  # degenerate face: no normal, contributes nothing
        if weighting == AREA:
            # |cross| * unit normal is the cross product itself.
            w0 = 1.0
            w1 = 1.0
            w2 = 1.0
        else:
            r = math.sqrt(r2)
            s = 1.0 / r
            if weighting == UNIFORM:
                w0 = 1.0
                w1 = 1.0
                w2 = 1.0
            else:
                # Two angles; the third from the angle sum (absolute error
                # ~1e-15, all a weight needs).
                w0 = angle_weight(r, ux * wx + uy * wy + uz * wz)
                w1 = angle_weight(r, ux * (ux - wx) + uy * (uy - wy) + uz * (uz - wz))
                w2 = max(math.pi - w0 - w1, 0.0)
            cx *= s
            cy *= s
            cz *= s
        out[i0, 0] += w0 * cx
        out[i0, 1] += w0 * cy
        out[i0, 2] += w0 * cz
        out[i1, 0] += w1 * cx
        out[i1, 1] += w1 * cy
        out[i1, 2] += w1 * cz
        out[i2, 0] += w2 * cx
        out[i2, 1] += w2 * cy
        out[i2, 2] += w2 * cz


@jit
def _normalize_rows(out, valid):
    """Normalize the rows of ``out`` in place; ``valid`` False (row stays 0) where zero."""
    for v in range(out.shape[0]):
        sx = out[v, 0]
        sy = out[v, 1]
        sz = out[v, 2]
        r = math.sqrt(sx * sx + sy * sy + sz * sz)
        if r > 0.0:
            out[v, 0] = sx / r
            out[v, 1] = sy / r
            out[v, 2] = sz / r
            valid[v] = True
        else:
            valid[v] = False


@jit
def vertex_normals_kernel(vertices, faces, weighting, out, valid):
    """Weighted scatter of face normals into ``out`` (zero on entry), then normalize.

    One serial pass over the faces in order: each vertex sums its faces in
    face order. ``valid[v]`` is False where the sum is exactly zero (``out[v]``
    stays 0). A parallel version (threads owning vertex ranges, or face chunks
    with one accumulator each) was slower on the 2-core shared benchmark
    machine, where a parallel region waits for its slowest, preempted thread.
    """
    _scatter_faces(vertices, faces, weighting, out, 0, faces.shape[0])
    _normalize_rows(out, valid)


@pjit
def vertex_normals_parallel_kernel(vertices, faces, weighting, out, partial, valid):
    """:func:`vertex_normals_kernel` with the faces split into ``partial.shape[0] + 1`` chunks.

    Chunk 0 scatters into ``out``, chunk c > 0 into ``partial[c - 1]`` (all
    zero on entry), one thread each; then every vertex sums its chunk rows in
    chunk order (in parallel over vertices) and the rows are normalized. The result is
    deterministic for a given chunk count; it differs from the serial kernel's
    only by the order of the additions (rounding, ~1e-16).
    """
    n_chunks = partial.shape[0] + 1
    n_faces = faces.shape[0]
    for c in prange(n_chunks):
        lo = c * n_faces // n_chunks
        hi = (c + 1) * n_faces // n_chunks
        if c == 0:
            _scatter_faces(vertices, faces, weighting, out, lo, hi)
        else:
            _scatter_faces(vertices, faces, weighting, partial[c - 1], lo, hi)
    for v in prange(out.shape[0]):
        for k in range(partial.shape[0]):
            out[v, 0] += partial[k, v, 0]
            out[v, 1] += partial[k, v, 1]
            out[v, 2] += partial[k, v, 2]
    _normalize_rows(out, valid)
