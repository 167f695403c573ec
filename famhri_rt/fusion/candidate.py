"""A human-view detection of the target category: the things the user may mean.

One :class:`Candidate` per detection of the category the command agent named
(Grounding DINO box, optionally a SAM 2 mask polygon), in image pixels of the
window's reference frame. As in the paper, the object's position is the centre
of its box; its *region* (for the distance of conflict rule C1 and for deciding
whether a fixation lies on a candidate) is the mask polygon when given, else
the box.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from famhri_rt.fusion.errors import InputError
from famhri_rt.fusion.geometry2d import box_centre, point_box_distance, point_polygon_distance

__all__ = ["Candidate", "centres", "region_distances"]


@dataclass(frozen=True)
class Candidate:
    """One detection: ``id``, ``box`` ``(x0, y0, x1, y1)`` px, optional ``mask`` polygon (K, 2) px."""

    id: str
    box: tuple[float, float, float, float]
    mask: np.ndarray | None = None

    def __post_init__(self) -> None:
        x0, y0, x1, y1 = self.box
        if not all(np.isfinite(c) for c in self.box):
            raise InputError("box coordinates must be finite numbers", where="box")
        if x1 < x0 or y1 < y0:
            raise InputError("box must be [x0, y0, x1, y1] with x1 >= x0 and y1 >= y0", where="box")
        if self.mask is not None:
            m = np.asarray(self.mask, dtype=float)
            if m.ndim != 2 or m.shape[1] != 2 or m.shape[0] < 3:
                raise InputError("mask must be a polygon of at least 3 [u, v] vertices", where="mask")
            if not np.all(np.isfinite(m)):
                raise InputError("mask coordinates must be finite numbers", where="mask")
            object.__setattr__(self, "mask", m)

    @property
    def centre(self) -> np.ndarray:
        """Box centre (px), the paper's object position p_g_i."""
        return box_centre(np.asarray(self.box))

    def region_distance(self, points: np.ndarray) -> np.ndarray:
        """Distance (px) from point(s) to the mask polygon (or the box when no mask); 0 inside."""
        if self.mask is not None:
            return point_polygon_distance(points, self.mask)
        return point_box_distance(points, np.asarray(self.box))


def centres(candidates: Sequence[Candidate]) -> np.ndarray:
    """Box centres of the candidates, shape (M, 2) px (M may be 0)."""
    if not candidates:
        return np.zeros((0, 2))
    return np.stack([c.centre for c in candidates])


def region_distances(point: np.ndarray, candidates: Sequence[Candidate]) -> np.ndarray:
    """Distance (px) from one point (2,) to each candidate's region, shape (M,)."""
    p = np.asarray(point, dtype=float)
    return np.array([float(c.region_distance(p)) for c in candidates])
