"""cgkit: a computer-graphics toolkit following the GAMES101 course.

Subpackages (import what you need; nothing heavy is imported here):

- :mod:`cgkit.transform`: vectors, homogeneous coordinates, 2D/3D transforms,
  rotations, viewing and projection matrices, the camera.
- :mod:`cgkit.mesh`: the triangle ``Mesh`` and explicit-geometry algorithms.
"""

__version__ = "0.1.0"
