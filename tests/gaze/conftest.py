"""Fixtures of the gaze tests: the shared real Aria files, and the optional projectaria-tools.

The files live outside the repository (never copied in): ``$FAMHRI_ARIA_DATA``, or
``../shared/data/aria`` next to the repository root. Tests that need them skip,
saying where to get them, when they are absent.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_ARIA_DIR = REPO_ROOT.parent / "shared" / "data" / "aria"
WHERE = ("the real Aria sample files are not here: set FAMHRI_ARIA_DATA to a folder with the 'data/' files of "
         "facebookresearch/projectaria_tools (mps_sample_gen1, mps_sample_gen2, adt_test, aea_test), "
         f"or place them at {DEFAULT_ARIA_DIR}")


def aria_data_dir() -> Path:
    """Where the shared Aria files are (may not exist)."""
    return Path(os.environ.get("FAMHRI_ARIA_DATA", str(DEFAULT_ARIA_DIR)))


@pytest.fixture(scope="session")
def aria() -> Path:
    """The Aria data folder; the test skips when it is absent."""
    d = aria_data_dir()
    if not (d / "mps_sample_gen1").is_dir():
        pytest.skip(WHERE)
    return d


@pytest.fixture(scope="session")
def pat() -> object:
    """``projectaria_tools.core`` (skips with the install line when absent)."""
    return pytest.importorskip(
        "projectaria_tools.core", reason="VRS and cross-checks need projectaria-tools: pip install projectaria-tools==2.3.0")


@pytest.fixture(scope="session")
def gen1(aria: Path) -> Path:
    return aria / "mps_sample_gen1"
