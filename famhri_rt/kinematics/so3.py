"""Small SO(3) helpers in numpy (rotation matrices, axis-angle vectors in rad).

``exp3(w)`` is Rodrigues' formula ``R = I + sin(t)/t [w]x + (1-cos(t))/t^2 [w]x^2``
with ``t = |w|``; ``log3(R)`` is its inverse on ``t in [0, pi]``. These are the
same maps as ``pinocchio.exp3`` / ``pinocchio.log3``, kept in numpy so that the
motion package does not need a Pinocchio data structure.
"""

from __future__ import annotations

import math

import numpy as np


def skew(v: np.ndarray) -> np.ndarray:
    """The 3x3 matrix ``[v]x`` with ``[v]x u = v x u``."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a x b`` for 3-vectors (faster than ``np.cross`` on single vectors)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def exp_unit(K: np.ndarray, K2: np.ndarray, angle: float) -> np.ndarray:
    """``exp(angle [k]x)`` for a unit axis given as ``K = [k]x`` and ``K2 = K @ K``."""
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * K2


def exp3(w: np.ndarray) -> np.ndarray:
    """Rotation matrix of the axis-angle vector ``w`` (rad)."""
    t = float(np.linalg.norm(w))
    K = skew(w)
    if t < 1e-9:
        return np.eye(3) + K + 0.5 * K @ K
    return np.eye(3) + (np.sin(t) / t) * K + ((1.0 - np.cos(t)) / (t * t)) * K @ K


def log3(R: np.ndarray) -> np.ndarray:
    """Axis-angle vector (rad) of the rotation matrix ``R``; angle in ``[0, pi]``."""
    c = float(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0))
    t = float(np.arccos(c))
    v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if t < 1e-6:
        return 0.5 * v
    if np.pi - t < 1e-4:
        # Near pi: the axis is the dominant column of (R + I) / 2.
        B = (R + np.eye(3)) / 2.0
        k = int(np.argmax(np.diag(B)))
        axis = B[:, k] / np.sqrt(max(B[k, k], 1e-12))
        axis /= np.linalg.norm(axis)
        if np.dot(axis, v) < 0.0:
            axis = -axis
        return t * axis
    return (t / (2.0 * np.sin(t))) * v
