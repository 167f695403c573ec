"""Shared fixtures of the executor tests (no simulator: Pinocchio only)."""

from __future__ import annotations

import numpy as np
import pytest

from famhri_rt.kinematics import PandaKinematics


@pytest.fixture(scope="session")
def kin() -> PandaKinematics:
    return PandaKinematics()


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(7)
