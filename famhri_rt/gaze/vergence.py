"""Gaze depth from the vergence of the two eye rays (Aria Gen2 eye gaze).

Gen2 MPS files give each eye's yaw and pitch and each eye's origin in the CPF, but
no depth. The 3D gaze point is where the two rays come closest:

    left ray  pL(t) = oL + t dL,    right ray  pR(s) = oR + s dR,
    c = dL . dR,  w = oL - oR,
    t = (c (dR . w) - dL . w) / (1 - c^2),   s = ((dR . w) - c (dL . w)) / (1 - c^2),
    vergence point = (pL(t) + pR(s)) / 2,    depth = |vergence point - (oL + oR) / 2|.

Per-eye directions follow the official Gen2 reader: spherical angles,
``d = (sin yaw cos pitch, sin pitch, cos yaw cos pitch)`` (unit by construction;
the combined yaw/pitch of the file keep the tangent convention of :mod:`.cpf`).
On the first row of the shared Gen2 sample this gives 0.58716 m, as the official
package does.

A vergence is *not valid* (no depth; the caller falls back to a default) when the
rays are nearly parallel (vergence angle below ``min_angle_deg``), meet behind an
eye (t < 0 or s < 0), miss each other by more than ``max_miss_m``, or meet
farther than ``max_depth_m`` ahead: beyond a few metres vergence carries no
usable depth. The defaults are the guardrails of the official reader.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

MIN_VERGENCE_ANGLE_DEG = 0.75
MAX_MISS_DISTANCE_M = 0.03
MAX_RELIABLE_DEPTH_M = 6.0


@dataclass(frozen=True)
class Vergence:
    """Closest approach of N pairs of eye rays, CPF, metres.

    ``point`` (N, 3) is the midpoint of the closest points (NaN where not valid),
    ``depth_m`` (N,) its distance from the cyclopean origin (NaN where not valid),
    ``miss_m`` (N,) the distance between the rays' closest points, ``valid`` (N,).
    """

    point: FloatArray
    depth_m: FloatArray
    miss_m: FloatArray
    valid: NDArray[np.bool_]


def eye_direction(yaw: ArrayLike, pitch: ArrayLike) -> FloatArray:
    """Unit per-eye ray directions (..., 3): ``(sin y cos p, sin p, cos y cos p)``."""
    y = np.asarray(yaw, dtype=float)
    p = np.asarray(pitch, dtype=float)
    return np.stack([np.sin(y) * np.cos(p), np.sin(p), np.cos(y) * np.cos(p)], -1)


def vergence(
    left_origin: ArrayLike,
    left_yaw: ArrayLike,
    left_pitch: ArrayLike,
    right_origin: ArrayLike,
    right_yaw: ArrayLike,
    right_pitch: ArrayLike,
    *,
    min_angle_deg: float = MIN_VERGENCE_ANGLE_DEG,
    max_miss_m: float = MAX_MISS_DISTANCE_M,
    max_depth_m: float = MAX_RELIABLE_DEPTH_M,
) -> Vergence:
    """Vergence points of eye rays; origins (N, 3) in CPF metres, angles (N,) radians."""
    oL = np.atleast_2d(np.asarray(left_origin, dtype=float))
    oR = np.atleast_2d(np.asarray(right_origin, dtype=float))
    dL = np.atleast_2d(eye_direction(left_yaw, left_pitch))
    dR = np.atleast_2d(eye_direction(right_yaw, right_pitch))
    c = np.clip(np.sum(dL * dR, -1), -1.0, 1.0)
    denom = 1.0 - c * c
    converging = (c <= np.cos(np.radians(min_angle_deg))) & (denom > 1e-12)
    safe = np.where(converging, denom, 1.0)
    w = oL - oR
    dLw = np.sum(dL * w, -1)
    dRw = np.sum(dR * w, -1)
    t = (c * dRw - dLw) / safe
    s = (dRw - c * dLw) / safe
    pL = oL + t[:, None] * dL
    pR = oR + s[:, None] * dR
    mid = 0.5 * (pL + pR)
    miss = np.linalg.norm(pL - pR, axis=-1)
    origin = 0.5 * (oL + oR)
    fused = dL + dR
    fused /= np.maximum(np.linalg.norm(fused, axis=-1, keepdims=True), 1e-12)
    ahead = np.sum(fused * (mid - origin), -1)
    valid = converging & (t >= 0) & (s >= 0) & (miss <= max_miss_m) & (ahead <= max_depth_m)
    point = np.where(valid[:, None], mid, np.nan)
    depth = np.where(valid, np.linalg.norm(mid - origin, axis=-1), np.nan)
    return Vergence(point=point, depth_m=depth, miss_m=np.where(converging, miss, np.nan), valid=valid)
