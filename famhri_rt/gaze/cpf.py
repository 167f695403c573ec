"""Gaze angles in the Central Pupil Frame (CPF) and the 3D gaze point.

The CPF sits between the two pupils: x to the wearer's left, y up, z forward
(out of the face), metres. MPS eye gaze gives a yaw and a pitch in radians; the
official Aria convention turns them into a direction by the tangents:

    d(yaw, pitch) = normalize(tan(yaw), tan(pitch), 1)

so ``yaw = atan(x / z)`` and ``pitch = atan(y / z)`` (angles in the xz and yz planes,
not spherical angles). The gaze point at depth ``D`` metres is ``D * d``. This
holds only for forward directions, |yaw|, |pitch| < pi/2.

Gen1 vergence files give one yaw per eye and a shared pitch; the combined yaw of
the two rays (eye origins at +-IPD/2 on x) is ``atan((tan yaw_l + tan yaw_r) / 2)``,
the direction from the CPF origin to the rays' intersection, whatever the IPD.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


def gaze_direction(yaw: ArrayLike, pitch: ArrayLike) -> FloatArray:
    """Unit gaze directions (..., 3) in CPF from yaw and pitch (radians, same shape)."""
    yaw = np.asarray(yaw, dtype=float)
    pitch = np.asarray(pitch, dtype=float)
    v = np.stack(np.broadcast_arrays(np.tan(yaw), np.tan(pitch), np.ones_like(yaw)), -1)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def gaze_point(yaw: ArrayLike, pitch: ArrayLike, depth_m: ArrayLike) -> FloatArray:
    """3D gaze points (..., 3) in CPF, metres: ``depth_m * gaze_direction(yaw, pitch)``."""
    return np.asarray(depth_m, dtype=float)[..., None] * gaze_direction(yaw, pitch)


def yaw_pitch(direction: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Inverse of :func:`gaze_direction`: ``(atan(x/z), atan(y/z))`` of (..., 3) vectors with z > 0."""
    d = np.asarray(direction, dtype=float)
    return np.arctan(d[..., 0] / d[..., 2]), np.arctan(d[..., 1] / d[..., 2])


def combined_yaw(left_yaw: ArrayLike, right_yaw: ArrayLike) -> FloatArray:
    """Combined (cyclopean) yaw of two eye rays with a shared pitch: ``atan((tan l + tan r) / 2)``."""
    return np.arctan(0.5 * (np.tan(np.asarray(left_yaw, dtype=float)) + np.tan(np.asarray(right_yaw, dtype=float))))
