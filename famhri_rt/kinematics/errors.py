"""Exceptions of the kinematics package."""

from __future__ import annotations


class KinematicsError(RuntimeError):
    """The Panda model cannot be built or a kinematic query is malformed."""
