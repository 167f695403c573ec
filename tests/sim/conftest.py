"""Fixtures of the simulator tests: worlds built from the paper's scenarios.

Rendering runs offscreen through Mesa's EGL, so ``MUJOCO_GL`` is set before
anything imports MuJoCo. Fixtures that tests only read are module-scoped;
tests that move things build their own world.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import sys  # noqa: E402
from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))  # sim_scripted, whatever pytest's import mode

from famhri_rt.sim.render import Renderer  # noqa: E402
from famhri_rt.sim.world import World, build_world  # noqa: E402


@pytest.fixture(scope="module")
def s1() -> World:
    """S1, seed 2, settled, read-only."""
    return build_world("S1", 2)


@pytest.fixture(scope="module")
def s4() -> World:
    """S4, seed 2, settled, read-only."""
    return build_world("S4", 2)


@pytest.fixture(scope="module")
def renderer_s1(s1: World) -> Renderer:
    """Offscreen renderer of ``s1``."""
    r = Renderer(s1)
    yield r
    r.close()


@pytest.fixture(scope="module")
def renderer_s4(s4: World) -> Renderer:
    """Offscreen renderer of ``s4``."""
    r = Renderer(s4)
    yield r
    r.close()
