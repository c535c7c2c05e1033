"""cgkit: a computer-graphics toolkit following the GAMES101 course.

Subpackages (import what you need; nothing heavy is imported here):

- :mod:`cgkit.transform`: vectors, homogeneous coordinates, 2D/3D transforms,
  rotations, viewing and projection matrices, the camera.
- :mod:`cgkit.signal`: sampling, spectra and aliasing, kernels and convolution,
  resampling, test patterns, supersampling, FXAA and TAA.
- :mod:`cgkit.mesh`: the triangle ``Mesh``, normals, topology, sampling,
  subdivision, curves, primitives, I/O and conversions.
- :mod:`cgkit.implicit`: SDFs and CSG, algebraic surfaces, level sets,
  fractals, marching cubes.
- :mod:`cgkit.raster`: the rasterization pipeline with clipping, z-buffer and
  multisampling.
- :mod:`cgkit.image`: y-up buffers to image files (sRGB, row order).
- :mod:`cgkit.scene`: the built-in scene and the entry points of the ``cgkit``
  command line.
"""

__version__ = "0.1.0"
