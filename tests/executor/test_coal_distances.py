"""The per-tick pair distances (coal) against exact distances computed by dense sampling of the capsule axis.

A capsule is the set of points within ``r`` of its axis segment, so its distance to a convex
shape is ``min_t dist(a + t (b - a), shape) - r``; point-box and point-cylinder distances are
closed forms. python-fcl's GJK, which the per-tick path used before, was off by more than 1 cm
on a capsule-cylinder pair of a moving arm (found by the brute-force test of the field)."""

from __future__ import annotations

import math

import coal
import numpy as np

from famhri_rt.collision.distances import _capsule_transform, coal_pair


def _yaw(a: float) -> np.ndarray:
    return np.array([[math.cos(a), -math.sin(a), 0.0], [math.sin(a), math.cos(a), 0.0], [0.0, 0.0, 1.0]])


def _point_box(p: np.ndarray, c: np.ndarray, R: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Signed distances of points ``p`` (n, 3) to the box (centre ``c``, rotation ``R``, half extents)."""
    x = np.abs((p - c) @ R) - half
    return np.linalg.norm(np.maximum(x, 0.0), axis=1) + np.minimum(x.max(axis=1), 0.0)


def _point_cylinder(p: np.ndarray, c: np.ndarray, R: np.ndarray, r: float, h: float) -> np.ndarray:
    """Signed distances of points ``p`` (n, 3) to the upright cylinder (radius ``r``, height ``h``)."""
    x = (p - c) @ R
    dr, dz = np.hypot(x[:, 0], x[:, 1]) - r, np.abs(x[:, 2]) - h / 2.0
    return np.hypot(np.maximum(dr, 0.0), np.maximum(dz, 0.0)) + np.minimum(np.maximum(dr, dz), 0.0)


def test_capsule_distances_match_the_sampled_exact_distance(rng: np.random.Generator) -> None:
    s = np.linspace(0.0, 1.0, 4001)[:, None]
    for k in range(400):
        a, b = rng.normal(size=(2, 3)) * 0.15
        rc = float(rng.uniform(0.02, 0.06))
        T = _capsule_transform(a, b)
        cap = coal.Capsule(rc, float(np.linalg.norm(b - a))), coal.Transform3s(T.getRotation(), T.getTranslation())
        c, R = rng.normal(size=3) * 0.15, _yaw(float(rng.uniform(-2.0, 2.0)))
        if k % 2:
            half = rng.uniform(0.01, 0.06, 3)
            d, p1, p2 = coal_pair(*cap, coal.Box(*(2.0 * half)), coal.Transform3s(R, c))
            exact = float(_point_box(a + s * (b - a), c, R, half).min()) - rc
        else:
            r, h = float(rng.uniform(0.01, 0.05)), float(rng.uniform(0.02, 0.15))
            d, p1, p2 = coal_pair(*cap, coal.Cylinder(r, h), coal.Transform3s(R, c))
            exact = float(_point_cylinder(a + s * (b - a), c, R, r, h).min()) - rc
        if exact > 1e-3:  # separated: the distance, and witness points that far apart
            assert abs(d - exact) < 1e-4, k  # the sampling grid's resolution
            assert abs(float(np.linalg.norm(p1 - p2)) - d) < 1e-9
        elif exact < -1e-3:
            assert d < 0.0, k  # overlapping: a negative (signed) distance
