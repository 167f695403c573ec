"""Exceptions of the diff-IK package (configuration only; a tick never raises)."""

from __future__ import annotations


class DiffIKConfigError(ValueError):
    """An invalid diff-IK configuration (non-positive gain, period or size)."""
