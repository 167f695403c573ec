"""Conservative capsule fitted to a point set.

A capsule is the set of points within radius ``r`` of the segment ``[a, b]``.
The fit tries candidate axis directions ``e`` (the principal directions of the
points and a Fibonacci lattice of directions on the half sphere) and keeps the
capsule of least volume ``pi r^2 L + 4/3 pi r^3``. For one direction, the
axis line passes through the centre of the points' bounding box in the plane
orthogonal to ``e``; the radius is the largest distance ``rho_i`` of a point to
that line. Each point with axial coordinate ``t_i`` lies in the capsule iff
``t_a - sqrt(r^2 - rho_i^2) <= t_i <= t_b + sqrt(r^2 - rho_i^2)`` (inside the
cylinder, or in an end cap), so the shortest segment containing every point is

    t_b = max_i (t_i - sqrt(r^2 - rho_i^2)),   t_a = min_i (t_i + sqrt(r^2 - rho_i^2)).

Every point is inside by construction; ``pad`` (m) adds a safety layer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.collision.errors import CollisionModelError


@dataclass(frozen=True)
class Capsule:
    """Segment end points ``a``, ``b`` (m, in the parent frame) and radius (m)."""

    a: np.ndarray
    b: np.ndarray
    radius: float

    @property
    def length(self) -> float:
        """Length of the axis segment (m)."""
        return float(np.linalg.norm(self.b - self.a))

    def distance_to_axis(self, points: np.ndarray) -> np.ndarray:
        """Distance (m) of each point ``(n, 3)`` to the segment ``[a, b]``."""
        d = self.b - self.a
        L2 = float(d @ d)
        t = np.zeros(len(points)) if L2 == 0.0 else np.clip((points - self.a) @ d / L2, 0.0, 1.0)
        closest = self.a + t[:, None] * d
        return np.linalg.norm(points - closest, axis=1)

    def contains(self, points: np.ndarray, tol: float = 1e-9) -> bool:
        """True when every point lies within the capsule (up to ``tol``, m)."""
        return bool(np.all(self.distance_to_axis(points) <= self.radius + tol))


def _basis(e: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    h = np.array([1.0, 0.0, 0.0]) if abs(e[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    f = np.cross(e, h)
    f /= np.linalg.norm(f)
    return f, np.cross(e, f)


def _fit_along(pts: np.ndarray, e: np.ndarray, pad: float) -> Capsule:
    f, g = _basis(e)
    pf, pg = pts @ f, pts @ g
    centre = 0.5 * (pf.max() + pf.min()) * f + 0.5 * (pg.max() + pg.min()) * g
    rel = pts - centre
    t = rel @ e
    rho = np.linalg.norm(rel - t[:, None] * e, axis=1)
    r = float(rho.max()) + pad
    cap = np.sqrt(np.maximum(r * r - rho * rho, 0.0))
    t_b = float(np.max(t - cap))
    t_a = float(np.min(t + cap))
    if t_a > t_b:  # a sphere suffices: centre it on the axis midpoint
        t_a = t_b = 0.5 * (t_a + t_b)
        r = float(np.max(np.linalg.norm(rel - t_a * e, axis=1))) + pad
    return Capsule(centre + t_a * e, centre + t_b * e, r)


def _volume(c: Capsule) -> float:
    return float(np.pi * c.radius**2 * c.length + 4.0 / 3.0 * np.pi * c.radius**3)


def candidate_axes(n: int = 400) -> np.ndarray:
    """``n`` unit directions spread over the half sphere (Fibonacci lattice)."""
    i = np.arange(n) + 0.5
    z = i / n
    phi = np.pi * (1.0 + 5.0**0.5) * i
    s = np.sqrt(1.0 - z * z)
    return np.stack([s * np.cos(phi), s * np.sin(phi), z], axis=1)


def fit_capsule(points: np.ndarray, pad: float = 0.0, n_directions: int = 400) -> Capsule:
    """Smallest-volume capsule over the candidate axes containing all ``points`` (m)."""
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < 2:
        raise CollisionModelError("need at least two 3-D points to fit a capsule")
    _, _, vt = np.linalg.svd(pts - pts.mean(axis=0), full_matrices=False)
    axes = np.vstack([vt, candidate_axes(n_directions)])
    fits = [_fit_along(pts, e / np.linalg.norm(e), pad) for e in axes]
    return min(fits, key=_volume)
