"""Exceptions of the fusion package."""

from __future__ import annotations

__all__ = ["FusionError", "InputError", "UnknownMethodError"]


class FusionError(Exception):
    """Base class of every error raised by :mod:`famhri_rt.fusion`."""


class InputError(FusionError, ValueError):
    """A case (gaze points, detections, scale) that cannot be read.

    ``where`` names the offending field as a dotted path (``objects[1].box``), so a
    caller can report what and where without a traceback.
    """

    def __init__(self, message: str, where: str = "") -> None:
        super().__init__(f"{where}: {message}" if where else message)
        self.message = message
        self.where = where

    def prefixed(self, prefix: str) -> "InputError":
        """The same error with ``prefix`` prepended to ``where`` (``objects[0]`` + ``box``)."""
        where = f"{prefix}.{self.where}" if self.where else prefix
        return InputError(self.message, where=where)


class UnknownMethodError(FusionError, KeyError):
    """A trajectory-filter method name that is not registered."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else "unknown method"
