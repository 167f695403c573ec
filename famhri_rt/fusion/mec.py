"""Minimum enclosing circle (MEC) of 2D points, Welzl's algorithm (iterative form).

For points p_1..p_n the MEC is the circle (centre o, radius r) of least r with
||p_i - o|| <= r for all i. It is unique and is fixed by 2 or 3 of the points
on its boundary. The randomised incremental algorithm (Welzl 1991, in the
iterative three-loop form) runs in expected O(n): points are visited in a fixed
pseudo-random order (a seeded permutation, so results are deterministic), and
whenever a point falls outside the current circle, the circle is rebuilt with
that point on its boundary.

The paper uses the MEC of a fixation segment as "the spatial extent of visual
attention": its centre ``o`` is the fixation's position, its radius the
dispersion that decides whether the segment is a fixation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

__all__ = ["Circle", "min_enclosing_circle"]

# Relative slack for "inside the circle" against rounding (px scale ~1e3).
_EPS = 1e-9


@dataclass(frozen=True)
class Circle:
    """Circle of ``centre`` (2,) and ``radius`` (same units as the points)."""

    centre: np.ndarray
    radius: float

    def contains(self, p: np.ndarray) -> bool:
        """True when ``p`` lies inside or on the circle (with a small rounding slack)."""
        return _inside(float(self.centre[0]), float(self.centre[1]), self.radius, float(p[0]), float(p[1]))


def _inside(cx: float, cy: float, r: float, x: float, y: float) -> bool:
    return math.hypot(x - cx, y - cy) <= r * (1.0 + _EPS) + _EPS


def _circle2(ax: float, ay: float, bx: float, by: float) -> tuple[float, float, float]:
    """Smallest circle through two points: centred at their midpoint."""
    cx, cy = (ax + bx) / 2.0, (ay + by) / 2.0
    return cx, cy, math.hypot(ax - cx, ay - cy)


def _circle3(ax: float, ay: float, bx: float, by: float, qx: float, qy: float) -> tuple[float, float, float]:
    """Circumcircle of a, b, q (all three on its boundary).

    For (nearly) collinear points, where the circumcircle degenerates, the circle
    on the farthest pair as diameter is returned; it encloses all three.
    """
    ux, uy = bx - ax, by - ay
    vx, vy = qx - ax, qy - ay
    d = 2.0 * (ux * vy - uy * vx)
    scale = max(abs(ux), abs(uy), abs(vx), abs(vy), 1.0)
    if abs(d) <= 1e-12 * scale * scale:
        pairs = (_circle2(ax, ay, bx, by), _circle2(ax, ay, qx, qy), _circle2(bx, by, qx, qy))
        return max(pairs, key=lambda c: c[2])
    u2 = ux * ux + uy * uy
    v2 = vx * vx + vy * vy
    ox = (vy * u2 - uy * v2) / d
    oy = (ux * v2 - vx * u2) / d
    return ax + ox, ay + oy, math.hypot(ox, oy)


@lru_cache(maxsize=256)
def _permutation(n: int, seed: int) -> np.ndarray:
    """A fixed pseudo-random visiting order of n points (cached; deterministic)."""
    return np.random.default_rng(seed).permutation(n)


def min_enclosing_circle(points: np.ndarray, seed: int = 0) -> Circle:
    """MEC of (n, 2) points, n >= 1 (a single point gives radius 0)."""
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[0] == 0 or pts.shape[1] != 2:
        raise ValueError("min_enclosing_circle needs an (n >= 1, 2) array of points")
    order = _permutation(pts.shape[0], seed)
    xs = pts[order, 0].tolist()
    ys = pts[order, 1].tolist()
    cx, cy, r = xs[0], ys[0], 0.0
    for i in range(1, len(xs)):
        if _inside(cx, cy, r, xs[i], ys[i]):
            continue
        cx, cy, r = xs[i], ys[i], 0.0
        for j in range(i):
            if _inside(cx, cy, r, xs[j], ys[j]):
                continue
            cx, cy, r = _circle2(xs[i], ys[i], xs[j], ys[j])
            for k in range(j):
                if not _inside(cx, cy, r, xs[k], ys[k]):
                    cx, cy, r = _circle3(xs[i], ys[i], xs[j], ys[j], xs[k], ys[k])
    return Circle(np.array([cx, cy]), float(r))
