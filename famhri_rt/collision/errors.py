"""Exceptions of the collision package."""

from __future__ import annotations


class CollisionModelError(RuntimeError):
    """A mesh cannot be read or a proxy cannot be fitted."""
