"""What the alignment is given: the referred object in the human view and the robot-view candidates.

Both come from a detector (Grounding DINO + SAM 2 in the paper, the
simulator's ground-truth segmentation in our benchmark): a box
``(x0, y0, x1, y1)`` in pixels and, optionally, a boolean mask of the whole
image (``True`` on the object). Nothing here knows a camera pose.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np

from famhri_rt.alignment.errors import InputError
from famhri_rt.alignment.geometry import Box

__all__ = ["Candidate", "Target", "mask_from_polygon"]


def _check_box(box: Sequence[float]) -> Box:
    try:
        x0, y0, x1, y1 = (float(v) for v in box)
    except (TypeError, ValueError) as exc:
        raise InputError(f"a box is four numbers (x0, y0, x1, y1), got {box!r}") from exc
    if not all(np.isfinite([x0, y0, x1, y1])):
        raise InputError(f"box {box!r} is not finite")
    return (min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1))


def _check_mask(mask: np.ndarray | None) -> np.ndarray | None:
    if mask is None:
        return None
    m = np.asarray(mask)
    if m.ndim != 2:
        raise InputError(f"a mask is a 2-D array of the image size, got shape {m.shape}")
    return m.astype(bool, copy=False)


def mask_from_polygon(polygon: Sequence[Sequence[float]], shape: tuple[int, ...]) -> np.ndarray:
    """Boolean mask ``(H, W)`` of the pixels inside a polygon ``[[u, v], ...]`` (px)."""
    out = np.zeros((int(shape[0]), int(shape[1])), dtype=np.uint8)
    pts = np.asarray(polygon, dtype=float).reshape(-1, 2)
    if len(pts) >= 3:
        cv2.fillPoly(out, [np.round(pts - 0.5).astype(np.int32)], 1)
    return out.astype(bool)


@dataclass(frozen=True)
class Target:
    """The referred object in the human (glasses) view: box (px) and optional mask."""

    box: Box
    mask: np.ndarray | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "box", _check_box(self.box))
        object.__setattr__(self, "mask", _check_mask(self.mask))


@dataclass(frozen=True)
class Candidate:
    """One robot-view detection of the referred object's category: id, box (px), optional mask."""

    id: str
    box: Box
    mask: np.ndarray | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "box", _check_box(self.box))
        object.__setattr__(self, "mask", _check_mask(self.mask))
