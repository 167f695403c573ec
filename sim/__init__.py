"""The simulated Panda: MuJoCo scenes of the paper's scenarios, cameras, ground truth.

Import as ``famhri_rt.sim``. Only the composition root (CLI, daemon, tests)
imports it. Offscreen rendering needs an EGL context on the CPU, so
``MUJOCO_GL=egl`` is set here (unless the caller chose a backend) before any
submodule imports MuJoCo.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
