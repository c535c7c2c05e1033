"""Reference renderers cgkit is cross-checked and benchmarked against.

Each peer lives in its own module and is meant to run in a process of its own
(see PITFALLS.md: an OpenGL context and another OpenGL user in one process
render garbage); tests and benchmarks reach them through
``benchmarks._harness.ProcessRunner`` and the ``*_case`` factories.
"""
