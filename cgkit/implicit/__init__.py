"""cgkit.implicit: signed distance functions, CSG, algebraic surfaces, level sets, fractals.

Convention: an SDF maps points (N, 3) to signed distances (N,), negative inside.
(trimesh's ``signed_distance`` is positive inside.) Every node reports whether
it is exact or a Lipschitz bound, and its bounding box.
"""

from .sdf import SDF, SDF2
from .primitives import (
    box, capped_cone, capped_cylinder, capsule, ellipsoid, octahedron, plane, rounded_box, slab, sphere, torus,
)
from .primitives2d import circle, extrude, polygon, rectangle, revolve
from .csg import difference, intersection, smooth_difference, smooth_intersection, smooth_union, union
from .transforms import rotate, scale, transform, translate
from .deform import bend, elongate, repeat, round_edges, shell, twist
from .evaluate import evaluate, evaluate_grid, gradient, grid_points, normals

__all__ = [
    "SDF", "SDF2",
    "box", "capped_cone", "capped_cylinder", "capsule", "ellipsoid", "octahedron", "plane", "rounded_box",
    "slab", "sphere", "torus",
    "circle", "extrude", "polygon", "rectangle", "revolve",
    "difference", "intersection", "smooth_difference", "smooth_intersection", "smooth_union", "union",
    "rotate", "scale", "transform", "translate",
    "bend", "elongate", "repeat", "round_edges", "shell", "twist",
    "evaluate", "evaluate_grid", "gradient", "grid_points", "normals",
]
