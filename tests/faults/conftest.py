"""The executor on the simulated Panda: offscreen GL is not needed (no rendering here)."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
