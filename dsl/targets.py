"""Targets of a primitive: an object id, a robot-image pixel, or a table position.

- ``"cup_1"``: a scene object by id;
- ``{"pixel": [u, v]}``: robot-camera pixel (px); it names the smallest scene
  object whose image box contains it, else the table point under it (through
  the scene's camera);
- ``{"table": [x, y]}``: a point on the table, base frame (m).
"""

from __future__ import annotations

from typing import Annotated, Union

from pydantic import BaseModel, ConfigDict, Field

#: A finite number (int or float; ``true`` and ``"1"`` are not numbers).
Finite = Annotated[float, Field(strict=True, allow_inf_nan=False)]

ObjectId = Annotated[str, Field(min_length=1, max_length=64)]


class PixelTarget(BaseModel):
    """A robot-camera image point ``(u, v)`` in pixels."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    pixel: tuple[Finite, Finite]


class TableTarget(BaseModel):
    """A table position ``(x, y)`` in metres, robot base frame."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    table: tuple[Finite, Finite]


Target = Union[ObjectId, PixelTarget, TableTarget]


def fmt_m(x: float, decimals: int = 3) -> str:
    """A length (m) for a message: fixed decimals, or 3 significant digits when huge."""
    return f"{x:.{decimals}f}" if abs(x) < 1e4 else f"{x:.3g}"


def describe(target: Target) -> str:
    """Short human form: ``cup_1``, ``pixel (640, 360)``, ``table (0.50, 0.10) m``."""
    if isinstance(target, str):
        return target
    if isinstance(target, PixelTarget):
        return f"pixel ({target.pixel[0]:g}, {target.pixel[1]:g})"
    return f"table ({fmt_m(target.table[0], 2)}, {fmt_m(target.table[1], 2)}) m"
