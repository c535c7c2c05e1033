"""cgkit.mesh: explicit triangle meshes and the algorithms on them."""

from .boundary import boundary_edges, boundary_loops, boundary_vertices
from .manifold import (
    inconsistent_edges,
    is_edge_manifold,
    is_vertex_manifold,
    non_manifold_edges,
    non_manifold_vertices,
)
from .mesh import Mesh
from .normals import WEIGHTINGS, corner_angles, face_areas, face_normals, vertex_normals
from .point_cloud import estimate_normals
from .repair import (
    FaceChange,
    OrientationChange,
    VertexChange,
    merge_duplicate_vertices,
    orient_faces,
    remove_degenerate_faces,
    remove_duplicate_faces,
    remove_faces,
    remove_unreferenced_vertices,
)
from .sampling import SurfaceSamples, interpolate_attributes, poisson_disk_sample, sample_surface
from .topology import (
    edge_face_adjacency,
    edge_face_counts,
    edges,
    euler_characteristic,
    face_adjacency,
    face_components,
    genus,
    half_edges,
    unique_edges,
    vertex_adjacency,
    vertex_components,
    vertex_face_adjacency,
)
from .validation import ValidationReport, duplicate_faces, validate

__all__ = [
    "Mesh",
    # normals
    "WEIGHTINGS", "corner_angles", "face_areas", "face_normals", "vertex_normals",
    # topology
    "half_edges", "unique_edges", "edges", "edge_face_counts", "edge_face_adjacency",
    "vertex_adjacency", "vertex_face_adjacency", "face_adjacency", "vertex_components",
    "face_components", "euler_characteristic", "genus",
    "boundary_edges", "boundary_loops", "boundary_vertices",
    "non_manifold_edges", "non_manifold_vertices", "inconsistent_edges",
    "is_edge_manifold", "is_vertex_manifold",
    # validation and repair
    "ValidationReport", "validate", "duplicate_faces",
    "VertexChange", "FaceChange", "OrientationChange", "merge_duplicate_vertices",
    "remove_unreferenced_vertices", "remove_faces", "remove_degenerate_faces",
    "remove_duplicate_faces", "orient_faces",
    # sampling and point clouds
    "SurfaceSamples", "sample_surface", "poisson_disk_sample", "interpolate_attributes",
    "estimate_normals",
]
