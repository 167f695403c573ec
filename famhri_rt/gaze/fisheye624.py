"""The Aria camera model FISHEYE624 (``FisheyeRadTanThinPrism``, one focal length).

Parameters (15): ``[f, cx, cy, k0..k5, p0, p1, s0..s3]`` in pixels (f, c) and unitless
coefficients. A point (x, y, z) in the camera frame (OpenCV axes: x right, y down,
z forward, z > 0) projects as

    a = x/z, b = y/z, r = sqrt(a^2 + b^2), th = atan(r)
    th_d = th (1 + k0 th^2 + k1 th^4 + ... + k5 th^12)
    (xr, yr) = th_d / r * (a, b)                  ((a, b) itself when r ~ 0)
    rd2 = xr^2 + yr^2
    u_d = xr + (2 xr^2 + rd2) p0 + 2 xr yr p1 + s0 rd2 + s1 rd2^2
    v_d = yr + (2 yr^2 + rd2) p1 + 2 xr yr p0 + s2 rd2 + s3 rd2^2
    (u, v) = f (u_d, v_d) + (cx, cy)

Pixel centres are at integer coordinates. Unprojection inverts the tangential and
thin-prism part by Newton's method on (xr, yr), then the radial polynomial by
Newton's method on th, and returns the ray (tan(th) / |xr yr| * (xr, yr), 1).
Both work on (N, 3) / (N, 2) arrays; ``params`` is (15,) or (N, 15) (one
calibration per point). No validity checks here: see :mod:`.camera`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

NUM_PARAMS = 15
_NEWTON_ITERATIONS = 20
_NEWTON_TOLERANCE = 1e-13


def _split(params: ArrayLike) -> tuple[FloatArray, ...]:
    P = np.asarray(params, dtype=float)
    if P.shape[-1] != NUM_PARAMS:
        raise ValueError(f"FISHEYE624 needs {NUM_PARAMS} parameters, got {P.shape[-1]}")
    P = np.atleast_2d(P)
    return P[:, 0], P[:, 1:3], P[:, 3:9], P[:, 9:11], P[:, 11:15]


def _tangential_prism(xr: FloatArray, p: FloatArray, s: FloatArray) -> FloatArray:
    """``(xr, yr)`` plus the tangential and thin-prism terms, (N, 2)."""
    rd2 = np.sum(xr * xr, -1)
    out = xr + 2.0 * np.sum(xr * p, -1)[:, None] * xr + rd2[:, None] * p
    out[:, 0] += s[:, 0] * rd2 + s[:, 1] * rd2 * rd2
    out[:, 1] += s[:, 2] * rd2 + s[:, 3] * rd2 * rd2
    return out


def project(points: ArrayLike, params: ArrayLike) -> FloatArray:
    """Pixels (N, 2) of camera-frame points (N, 3) with z > 0."""
    X = np.atleast_2d(np.asarray(points, dtype=float))
    f, c, k, p, s = _split(params)
    ab = X[:, :2] / X[:, 2:3]
    r = np.linalg.norm(ab, axis=-1)
    th = np.arctan(r)
    th2 = th * th
    poly = np.ones_like(th)
    power = th2.copy()
    for i in range(6):
        poly = poly + k[:, i] * power
        power = power * th2
    tiny = r < np.finfo(float).eps
    scale = poly * np.where(tiny, 1.0, th / np.where(tiny, 1.0, r))
    uv_d = _tangential_prism(scale[:, None] * ab, p, s)
    return f[:, None] * uv_d + c


def _jacobian_tangential_prism(xr: FloatArray, p: FloatArray, s: FloatArray) -> FloatArray:
    """d(u_d, v_d)/d(xr, yr), (N, 2, 2)."""
    x, y = xr[:, 0], xr[:, 1]
    rd2 = x * x + y * y
    p0, p1 = p[:, 0], p[:, 1]
    J = np.empty((xr.shape[0], 2, 2))
    J[:, 0, 0] = 1 + 6 * x * p0 + 2 * y * p1 + 2 * x * (s[:, 0] + 2 * s[:, 1] * rd2)
    J[:, 0, 1] = 2 * x * p1 + 2 * y * p0 + 2 * y * (s[:, 0] + 2 * s[:, 1] * rd2)
    J[:, 1, 0] = 2 * y * p0 + 2 * x * p1 + 2 * x * (s[:, 2] + 2 * s[:, 3] * rd2)
    J[:, 1, 1] = 1 + 6 * y * p1 + 2 * x * p0 + 2 * y * (s[:, 2] + 2 * s[:, 3] * rd2)
    return J


def unproject(pixels: ArrayLike, params: ArrayLike) -> FloatArray:
    """Rays (N, 3) with z = 1 (not normalised) through pixels (N, 2)."""
    uv = np.atleast_2d(np.asarray(pixels, dtype=float))
    f, c, k, p, s = _split(params)
    target = (uv - c) / f[:, None]
    xr = target.copy()
    for _ in range(_NEWTON_ITERATIONS):
        step = np.linalg.solve(_jacobian_tangential_prism(xr, p, s), (target - _tangential_prism(xr, p, s))[..., None])[..., 0]
        xr = xr + step
        if np.max(np.abs(step)) < _NEWTON_TOLERANCE:
            break
    rho = np.linalg.norm(xr, axis=-1)
    th = rho.copy()
    for _ in range(_NEWTON_ITERATIONS):
        th2 = th * th
        poly, dpoly, power = np.ones_like(th), np.ones_like(th), th2.copy()
        for i in range(6):
            poly = poly + k[:, i] * power
            dpoly = dpoly + (2 * i + 3) * k[:, i] * power
            power = power * th2
        step = (rho - th * poly) / dpoly
        th = np.clip(th + step, 0.0, 0.999 * np.pi / 2)
        if np.max(np.abs(step)) < _NEWTON_TOLERANCE:
            break
    safe = np.where(rho > 0, rho, 1.0)
    ab = np.where((rho > 0)[:, None], (np.tan(th) / safe)[:, None] * xr, 0.0)
    return np.column_stack([ab, np.ones(len(ab))])
