"""Numba kernel for stroking a polyline into a distance image (used by rasterize_bezier)."""

from __future__ import annotations

import math

from .._numba import jit


@jit
def polyline_distance_kernel(points, radius, out):
    """Write into ``out[y, x]`` the min of itself and the distance from the
    pixel center (x + 0.5, y + 0.5) to the polyline ``points`` (M, 2), for the
    pixels within ``radius`` of a segment's bounding box. ``out`` must hold
    +inf (or earlier distances) on entry."""
    h, w = out.shape
    for s in range(points.shape[0] - 1):
        ax, ay = points[s, 0], points[s, 1]
        bx, by = points[s + 1, 0], points[s + 1, 1]
        x0 = max(int(math.floor(min(ax, bx) - radius - 0.5)), 0)
        x1 = min(int(math.ceil(max(ax, bx) + radius + 0.5)), w - 1)
        y0 = max(int(math.floor(min(ay, by) - radius - 0.5)), 0)
        y1 = min(int(math.ceil(max(ay, by) + radius + 0.5)), h - 1)
        dx, dy = bx - ax, by - ay
        ll = dx * dx + dy * dy
        for y in range(y0, y1 + 1):
            py = y + 0.5
            for x in range(x0, x1 + 1):
                px = x + 0.5
                t = 0.0
                if ll > 0.0:
                    t = ((px - ax) * dx + (py - ay) * dy) / ll
                    t = min(max(t, 0.0), 1.0)
                qx = ax + t * dx - px
                qy = ay + t * dy - py
                d = math.sqrt(qx * qx + qy * qy)
                if d < out[y, x]:
                    out[y, x] = d
