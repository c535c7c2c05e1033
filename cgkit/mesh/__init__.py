"""cgkit.mesh: explicit triangle meshes and the algorithms on them."""

from .mesh import Mesh

__all__ = ["Mesh"]
