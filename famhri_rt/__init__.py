"""famhri-rt: gaze-and-speech commanded Franka Panda runtime (FAM-HRI)."""

__version__ = "0.1.0"
