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
from .marching_cubes import marching_cubes
from .meshing import SparseStats, mesh_sdf, occupancy_grid, sampling_grid, sdf_to_points
from .algebraic import algebraic_sphere, heart_surface, implicit_function, polynomial, quartic_torus
from .level_set import LevelSet, level_set_from_function, level_set_from_mesh, level_set_to_mesh, reinitialize
from .fractals import escape_time_colors, julia, mandelbrot, mandelbulb, menger_sponge

__all__ = [
    "SDF", "SDF2",
    "box", "capped_cone", "capped_cylinder", "capsule", "ellipsoid", "octahedron", "plane", "rounded_box",
    "slab", "sphere", "torus",
    "circle", "extrude", "polygon", "rectangle", "revolve",
    "difference", "intersection", "smooth_difference", "smooth_intersection", "smooth_union", "union",
    "rotate", "scale", "transform", "translate",
    "bend", "elongate", "repeat", "round_edges", "shell", "twist",
    "evaluate", "evaluate_grid", "gradient", "grid_points", "normals",
    "marching_cubes",
    "SparseStats", "mesh_sdf", "occupancy_grid", "sampling_grid", "sdf_to_points",
    "algebraic_sphere", "heart_surface", "implicit_function", "polynomial", "quartic_torus",
    "LevelSet", "level_set_from_function", "level_set_from_mesh", "level_set_to_mesh", "reinitialize",
    "escape_time_colors", "julia", "mandelbrot", "mandelbulb", "menger_sponge",
]
