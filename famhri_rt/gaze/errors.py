"""Exceptions of the gaze front end, in one place.

Per-row problems (no depth, no head pose, a point the camera cannot see) are
*not* exceptions: they are reported per row as :class:`~famhri_rt.gaze.status.RowStatus`.
Exceptions are for inputs that cannot be read at all.
"""

from __future__ import annotations

from pathlib import Path


class GazeError(Exception):
    """Base class of every error raised by :mod:`famhri_rt.gaze`."""


class GazeFormatError(GazeError, ValueError):
    """A file that does not have the expected format.

    ``str(error)`` reads ``"<path>:<line>: <message>"`` (``line`` is 1-based; it is
    omitted when the problem concerns the whole file, e.g. a missing column).
    """

    def __init__(self, path: str | Path, line: int | None, message: str) -> None:
        self.path = str(path)
        self.line = line
        self.message = message
        where = self.path if line is None else f"{self.path}:{line}"
        super().__init__(f"{where}: {message}")


class CalibrationError(GazeError):
    """A calibration that cannot serve the request (unknown camera, unsupported model, size)."""


class OptionalDependencyError(GazeError, ImportError):
    """An optional package (``projectaria-tools``) is needed and is not installed."""
