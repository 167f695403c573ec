"""Image-plane geometry: boxes, windows, homographies.

Pixel convention (the simulator's and OpenCV's keypoint convention): continuous
coordinates ``(u, v)`` with the image spanning ``[0, W] x [0, H]``; array
element ``[r, c]`` covers ``[c, c + 1] x [r, r + 1]``. A box is
``(x0, y0, x1, y1)`` in the same coordinates (``x0 < x1``, ``y0 < y1``). A
window (:class:`Rect`) is an integer box used to crop an image:
``image[y0:y1, x0:x1]``.

A homography ``H`` (3x3) maps ``(u, v)`` to ``(u', v')`` with
``[u' w, v' w, w]^T = H [u, v, 1]^T``.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Box",
    "Rect",
    "apply_homography",
    "box_contains",
    "homography_jacobian",
    "merge_windows",
    "window_around",
]

Box = tuple[float, float, float, float]


@dataclass(frozen=True)
class Rect:
    """Integer crop window ``[x0, x1) x [y0, y1)`` (px); may be empty."""

    x0: int
    y0: int
    x1: int
    y1: int

    @property
    def width(self) -> int:
        """Width (px), 0 when empty."""
        return max(0, self.x1 - self.x0)

    @property
    def height(self) -> int:
        """Height (px), 0 when empty."""
        return max(0, self.y1 - self.y0)

    @property
    def empty(self) -> bool:
        """True when the window holds no pixel."""
        return self.width == 0 or self.height == 0

    @staticmethod
    def full(shape: tuple[int, ...]) -> Rect:
        """The whole image of ``shape`` ``(H, W[, C])``."""
        return Rect(0, 0, int(shape[1]), int(shape[0]))

    def clip(self, shape: tuple[int, ...]) -> Rect:
        """This window cut to an image of ``shape`` ``(H, W[, C])``."""
        h, w = int(shape[0]), int(shape[1])
        x0, y0 = min(max(self.x0, 0), w), min(max(self.y0, 0), h)
        return Rect(x0, y0, max(x0, min(self.x1, w)), max(y0, min(self.y1, h)))

    def union(self, other: Rect) -> Rect:
        """Smallest window holding both (an empty one is ignored)."""
        if self.empty:
            return other
        if other.empty:
            return self
        return Rect(min(self.x0, other.x0), min(self.y0, other.y0), max(self.x1, other.x1), max(self.y1, other.y1))

    def overlaps(self, other: Rect) -> bool:
        """Whether the two windows share a pixel."""
        return not (self.empty or other.empty or self.x1 <= other.x0 or other.x1 <= self.x0
                    or self.y1 <= other.y0 or other.y1 <= self.y0)

    @staticmethod
    def union_of(rects: Iterable[Rect]) -> Rect:
        """Union of many windows (empty when there is none)."""
        out = Rect(0, 0, 0, 0)
        for r in rects:
            out = out.union(r)
        return out


def merge_windows(rects: Iterable[Rect]) -> list[Rect]:
    """Disjoint windows covering ``rects``: overlapping ones are replaced by their union until none overlap.

    Features computed per merged window never see one pixel twice (a keypoint
    found twice would be its own second neighbour and fail the ratio test).
    """
    out = [r for r in rects if not r.empty]
    merged = True
    while merged:
        merged = False
        for i in range(len(out)):
            for j in range(i + 1, len(out)):
                if out[i].overlaps(out[j]):
                    out[i] = out[i].union(out.pop(j))
                    merged = True
                    break
            if merged:
                break
    return out


def window_around(box: Box, grow: float, min_half: float, shape: tuple[int, ...]) -> Rect:
    """Square window centred on ``box``, clipped to the image.

    Half side ``max(grow * max(w, h) / 2, min_half)`` (px), with ``w, h`` the
    box size: a context window that holds the object and the table around it.
    """
    x0, y0, x1, y1 = (float(x) for x in box)
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    half = max(grow * 0.5 * max(x1 - x0, y1 - y0), min_half)
    r = Rect(int(np.floor(cx - half)), int(np.floor(cy - half)), int(np.ceil(cx + half)), int(np.ceil(cy + half)))
    return r.clip(shape)


def box_contains(box: Box, points: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """Boolean ``(N,)``: which points ``(N, 2)`` lie in ``box`` grown by ``margin`` px."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    x0, y0, x1, y1 = box
    return (p[:, 0] >= x0 - margin) & (p[:, 0] <= x1 + margin) & (p[:, 1] >= y0 - margin) & (p[:, 1] <= y1 + margin)


def apply_homography(H: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Points ``(N, 2)`` mapped by ``H``; rows that map to infinity become NaN."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    q = np.c_[p, np.ones(len(p))] @ np.asarray(H, dtype=float).T
    w = q[:, 2:3]
    with np.errstate(divide="ignore", invalid="ignore"):
        out = q[:, :2] / w
    out[np.abs(w[:, 0]) < 1e-12] = np.nan
    return out


def homography_jacobian(H: np.ndarray, point: tuple[float, float]) -> np.ndarray:
    """2x2 Jacobian ``d(u', v') / d(u, v)`` of ``H`` at ``point``.

    With ``[a, b, w] = H [u, v, 1]``: ``J = (H[:2, :2] - [a/w, b/w]^T H[2, :2]) / w``.
    Its determinant is the local area ratio; a negative one means the map
    mirrors the image there (no real plane seen from the front by both cameras).
    """
    H = np.asarray(H, dtype=float)
    q = H @ np.array([point[0], point[1], 1.0])
    w = q[2]
    if abs(w) < 1e-12:
        return np.full((2, 2), np.nan)
    uv = q[:2] / w
    return (H[:2, :2] - np.outer(uv, H[2, :2])) / w
