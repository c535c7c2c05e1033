"""cgkit.scene: scenes and the entry points that the command line calls."""
