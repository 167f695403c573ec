"""Exceptions of the motion package (raised at plan time, never inside a tick)."""

from __future__ import annotations


class MotionError(ValueError):
    """Invalid motion limits or targets (non-finite, non-positive, above the Panda's)."""
