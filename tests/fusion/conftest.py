"""Fixtures of the fusion tests."""

from __future__ import annotations

import pytest

from fusion_helpers import square
from famhri_rt.fusion import Candidate


@pytest.fixture
def row() -> list[Candidate]:
    """Three candidates 240 px apart (15 cm at the paper's 16 px/cm), like S1 pawns."""
    return [square("a", 100.0, 300.0), square("b", 340.0, 300.0), square("c", 580.0, 300.0)]
