"""Fixtures of the DSL tests: scenes built with :mod:`dsl_cases`."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # dsl_cases, whatever pytest's import mode

from dsl_cases import make_scene  # noqa: E402

from famhri_rt.dsl.scene import Scene  # noqa: E402


@pytest.fixture(scope="session")
def s3() -> Scene:
    """The S3-like table with a robot camera and no ``gripper`` entry (unknown start state)."""
    return make_scene()


@pytest.fixture(scope="session")
def s3_open() -> Scene:
    """The same table with the gripper known to start open and empty."""
    return make_scene(gripper={"state": "open", "holding": None})


@pytest.fixture(scope="session")
def s3_no_camera() -> Scene:
    """The same table with image boxes but no robot camera: off-object pixels cannot become table positions."""
    return make_scene(camera=False)


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return Path(__file__).resolve().parents[2]
