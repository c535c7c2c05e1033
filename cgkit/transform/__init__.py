"""cgkit.transform: the course's linear algebra, homogeneous transforms and viewing.

Every function is a plain function on numpy arrays; see the module docstrings for
conventions (right-handed, camera looks down -z, near plane at z_ndc = +1).
"""

from .vectors import cross, dot, dual_matrix, normalize, orthonormal_frame, project_onto_frame
from .homogeneous import (
    add_homogeneous, dehomogenize, is_point, is_vector, midpoint, subtract_homogeneous, to_point, to_vector,
)
from .transform2d import (
    compose, inverse, reflect_x_2d, reflect_y_2d, rotate_2d, rotate_about_2d, scale_2d, shear_x_2d,
    shear_y_2d, translate_2d,
)
from .transform3d import (
    euler_xyz, is_affine, rotate_x, rotate_y, rotate_z, scale, transform_normals, transform_points,
    transform_vectors, translate,
)
from .rotation import (
    axis_angle_to_matrix, is_rotation, matrix_to_axis_angle, matrix_to_euler_xyz, matrix_to_quaternion,
    orthonormalize, quaternion_to_matrix,
)
from .viewing import (
    OPENGL_FROM_CGKIT, depth_from_ndc, look_at, model_view_projection, ndc_from_depth, orthographic,
    persp_to_ortho, perspective, viewport,
)
from .camera import Camera

__all__ = [
    "cross", "dot", "dual_matrix", "normalize", "orthonormal_frame", "project_onto_frame",
    "add_homogeneous", "dehomogenize", "is_point", "is_vector", "midpoint", "subtract_homogeneous",
    "to_point", "to_vector",
    "compose", "inverse", "reflect_x_2d", "reflect_y_2d", "rotate_2d", "rotate_about_2d", "scale_2d",
    "shear_x_2d", "shear_y_2d", "translate_2d",
    "euler_xyz", "is_affine", "rotate_x", "rotate_y", "rotate_z", "scale", "transform_normals",
    "transform_points", "transform_vectors", "translate",
    "axis_angle_to_matrix", "is_rotation", "matrix_to_axis_angle", "matrix_to_euler_xyz",
    "matrix_to_quaternion", "orthonormalize", "quaternion_to_matrix",
    "OPENGL_FROM_CGKIT", "depth_from_ndc", "look_at", "model_view_projection", "ndc_from_depth",
    "orthographic", "persp_to_ortho", "perspective", "viewport",
    "Camera",
]
