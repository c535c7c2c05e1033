"""Slow numpy references for the raster tests: exact ray casting and screen-space helpers."""

from __future__ import annotations

import numpy as np


def clip_from_screen(xy, width, height, z=0.0, w=1.0):
    """Clip-space (N, 4) positions that land exactly on screen positions ``xy`` (pixels)."""
    xy = np.asarray(xy, dtype=np.float64)
    ndc_x = 2.0 * xy[:, 0] / width - 1.0
    ndc_y = 2.0 * xy[:, 1] / height - 1.0
    z = np.broadcast_to(np.asarray(z, dtype=np.float64), ndc_x.shape)
    w = np.broadcast_to(np.asarray(w, dtype=np.float64), ndc_x.shape)
    return np.stack([ndc_x * w, ndc_y * w, z * w, w], axis=1)


def pixel_rays(camera, width, height, offsets=((0.5, 0.5),)):
    """Camera-space ray directions (H, W, S, 3) through the sample positions (z = -1)."""
    off = np.asarray(offsets, dtype=np.float64)
    xs = np.arange(width)[None, :, None] + off[None, None, :, 0]
    ys = np.arange(height)[:, None, None] + off[None, None, :, 1]
    xs, ys = np.broadcast_arrays(xs, ys)
    t = np.tan(camera.fov_y / 2.0)
    dx = (2.0 * xs / width - 1.0) * t * camera.aspect
    dy = (2.0 * ys / height - 1.0) * t
    return np.stack([dx, dy, -np.ones_like(dx)], axis=-1)


def raycast(vertices, faces, camera, width, height, offsets=((0.5, 0.5),)):
    """Exact visibility by ray casting against the unsnapped triangles.

    Returns (face id (H, W, S) int, depth (H, W, S), barycentric (H, W, S, 3),
    margin (H, W, S)): ``margin`` is the smallest distance in pixels from the
    sample to the visible triangle's edges or to the near plane crossing (or
    to any other triangle's edge when nothing is hit), to exclude samples
    whose owner depends on rounding.
    """
    v = np.asarray(vertices, dtype=np.float64)
    vc = (np.c_[v, np.ones(len(v))] @ camera.view_matrix.T)[:, :3]
    d = pixel_rays(camera, width, height, offsets)
    shp = d.shape[:3]
    best = np.full(shp, np.inf)
    fid = np.full(shp, -1)
    bary = np.zeros(shp + (3,))
    margin = np.full(shp, np.inf)
    n, f = camera.near, camera.far
    px_per_ndc = np.array([width / 2.0, height / 2.0])
    for k, (a, b, c) in enumerate(np.asarray(faces)):
        p0, p1, p2 = vc[a], vc[b], vc[c]
        e1, e2 = p1 - p0, p2 - p0
        pv = np.cross(d, e2)
        det = pv @ e1
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / det
            tv = -p0
            u = np.einsum("...k,k->...", pv, tv) * inv
            qv = np.cross(tv, e1)
            vv = np.einsum("...k,...k->...", d, qv) * inv
            t = (qv @ e2) * inv
        zc = -t  # camera z of the hit (the ray has z = -1 per unit t)
        depth_cam = t
        inside = (u >= 0) & (vv >= 0) & (u + vv <= 1) & (depth_cam >= n) & (depth_cam <= f) & np.isfinite(t)
        # z_ndc for the cgkit perspective: from the projection matrix
        pm = camera.projection_matrix
        zc_ = np.where(np.isfinite(zc), zc, 0.0)
        z_clip = pm[2, 2] * zc_ + pm[2, 3]
        w_clip = pm[3, 2] * zc_ + pm[3, 3]
        with np.errstate(divide="ignore", invalid="ignore"):
            dep = 0.5 - 0.5 * z_clip / w_clip
        closer = inside & (dep < best)
        best = np.where(closer, dep, best)
        fid = np.where(closer, k, fid)
        bw = np.stack([1 - u - vv, u, vv], axis=-1)
        bary = np.where(closer[..., None], bw, bary)
        # screen-space distance of the sample to the triangle's projected edges (clipped at near)
        m = _edge_margin(p0, p1, p2, camera, width, height, offsets, px_per_ndc)
        margin = np.minimum(margin, m)
    return fid, np.where(fid >= 0, best, 1.0), bary, margin


def _edge_margin(p0, p1, p2, camera, width, height, offsets, px_per_ndc):
    """Distance in pixels from each sample to the projected lines of the triangle's
    edges, clipped to the near plane (inf if the triangle is wholly behind it)."""
    pts = [p0, p1, p2]
    near = camera.near
    poly = []
    for i in range(3):
        a, b = pts[i], pts[(i + 1) % 3]
        ina, inb = -a[2] >= near, -b[2] >= near
        if ina:
            poly.append(a)
        if ina != inb:
            s = (-near - a[2]) / (b[2] - a[2])
            poly.append(a + s * (b - a))
    off = np.asarray(offsets, dtype=np.float64)
    xs = np.arange(width)[None, :, None] + off[None, None, :, 0]
    ys = np.arange(height)[:, None, None] + off[None, None, :, 1]
    xs, ys = np.broadcast_arrays(xs, ys)
    out = np.full(xs.shape, np.inf)
    if len(poly) < 3:
        return out
    pm = camera.projection_matrix
    scr = []
    for p in poly:
        c = pm @ np.append(p, 1.0)
        scr.append(((c[0] / c[3] + 1) * width / 2, (c[1] / c[3] + 1) * height / 2))
    for i in range(len(scr)):
        (ax, ay), (bx, by) = scr[i], scr[(i + 1) % len(scr)]
        ex, ey = bx - ax, by - ay
        ln = np.hypot(ex, ey)
        if ln == 0:
            continue
        dist = np.abs((xs - ax) * ey - (ys - ay) * ex) / ln
        out = np.minimum(out, dist)
    return out
