"""The pinhole model, for the simulated glasses camera (no distortion).

Parameters (4): ``[fx, fy, cx, cy]`` in pixels. Camera frame in OpenCV axes
(x right, y down, z forward; a MuJoCo camera looks along -z with y up, so convert
at export: ``p_cv = diag(1, -1, -1) p_mujoco``):

    (u, v) = (fx x / z + cx, fy y / z + cy),     ray(u, v) = ((u - cx)/fx, (v - cy)/fy, 1).

For an image W x H with a vertical field of view ``fovy``:
``fy = (H / 2) / tan(fovy / 2)``, ``fx = fy`` for square pixels, and the principal
point at the image centre in the pixel-centre convention, ``((W - 1)/2, (H - 1)/2)``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

NUM_PARAMS = 4


def _split(params: ArrayLike) -> tuple[FloatArray, FloatArray]:
    P = np.atleast_2d(np.asarray(params, dtype=float))
    if P.shape[-1] != NUM_PARAMS:
        raise ValueError(f"pinhole needs {NUM_PARAMS} parameters [fx, fy, cx, cy], got {P.shape[-1]}")
    return P[:, 0:2], P[:, 2:4]


def project(points: ArrayLike, params: ArrayLike) -> FloatArray:
    """Pixels (N, 2) of camera-frame points (N, 3) with z > 0."""
    X = np.atleast_2d(np.asarray(points, dtype=float))
    f, c = _split(params)
    return f * X[:, :2] / X[:, 2:3] + c


def unproject(pixels: ArrayLike, params: ArrayLike) -> FloatArray:
    """Rays (N, 3) with z = 1 through pixels (N, 2)."""
    uv = np.atleast_2d(np.asarray(pixels, dtype=float))
    f, c = _split(params)
    return np.column_stack([(uv - c) / f, np.ones(len(uv))])


def params_from_fov(width: int, height: int, fovy_deg: float) -> FloatArray:
    """``[f, f, (W-1)/2, (H-1)/2]`` for a vertical field of view in degrees (MuJoCo's ``fovy``)."""
    f = 0.5 * height / math.tan(math.radians(fovy_deg) / 2.0)
    return np.array([f, f, (width - 1) / 2.0, (height - 1) / 2.0])
