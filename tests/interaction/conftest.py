"""Fixtures of the interaction tests: the language agents, loaded once per session.

Rendering runs offscreen through Mesa's EGL, so ``MUJOCO_GL`` is set before
anything imports MuJoCo. The embedded agents' model takes about 5 s to load:
one :class:`~famhri_rt.trial.Agents` serves every test that needs agents (its
recording backend is cleared at the start of each trial).
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import pytest  # noqa: E402


@pytest.fixture(scope="session")
def agents():
    """The embedded command and planning agents over one recording backend."""
    from famhri_rt.trial import Agents

    return Agents("embedded")
