"""Exceptions of the alignment package.

The alignment itself never raises on empty or degenerate inputs (an empty
image, no candidates, no keypoints): it returns a result marked ``weak`` with
the reason. Exceptions are kept for programming errors (arrays of the wrong
shape or type) and for optional backends whose local weights are missing.
"""

from __future__ import annotations

__all__ = ["AlignmentError", "BackendUnavailable", "InputError"]


class AlignmentError(Exception):
    """Base class of every alignment exception."""


class InputError(AlignmentError, ValueError):
    """An argument has the wrong type or shape (e.g. a mask that is not 2-D)."""


class BackendUnavailable(AlignmentError, RuntimeError):
    """An optional matcher backend cannot run here (missing local model file)."""
