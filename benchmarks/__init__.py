"""cgkit benchmarks: one script per area, each measuring cgkit and a named peer in the same run."""
