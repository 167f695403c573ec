"""A calibrated camera: intrinsics, image size, extrinsics, and when a pixel exists.

``CameraCalibration`` holds a model (``fisheye624`` for Aria cameras, ``pinhole``
for simulated ones), its parameters, the image size, ``T_device_camera`` (4x4,
maps camera-frame points to the device frame, metres) and the validity limits.

A point ``p`` in the camera frame (OpenCV axes, metres) has a pixel when

1. its ray is at most ``max_angle_rad`` off the optical axis,
   ``atan2(sqrt(x^2 + y^2), z) <= max_angle_rad`` (1.0 rad for the Aria RGB camera;
   this also rejects points behind the camera),
2. the pixel lies in ``[-0.5, W - 0.5] x [-0.5, H - 0.5]`` (pixel centres at integers),
3. and, if the calibration has one, within ``valid_radius_px`` of the principal point
   (VRS factory calibrations carry it; MPS online calibrations do not).

:func:`project` returns pixels with NaN and a :class:`RowStatus` per point instead
of raising. :func:`rescale` changes resolution the way the official tools do:
``c' = scale (c - offset + 0.5) - 0.5``, ``f' = scale f``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import fisheye624, pinhole
from .errors import CalibrationError
from .status import RowStatus

FloatArray = NDArray[np.float64]
CameraModel = Literal["fisheye624", "pinhole"]

_MODELS = {"fisheye624": fisheye624, "pinhole": pinhole}


@dataclass(frozen=True)
class CameraCalibration:
    """Intrinsics (``params`` per ``model``), size in pixels, extrinsics and limits of one camera."""

    label: str
    model: CameraModel
    params: FloatArray
    width: int
    height: int
    T_device_camera: FloatArray = field(default_factory=lambda: np.eye(4))
    max_angle_rad: float = 1.0
    valid_radius_px: float | None = None
    serial: str = ""

    def __post_init__(self) -> None:
        if self.model not in _MODELS:
            raise CalibrationError(f"camera {self.label!r}: unsupported model {self.model!r}")
        n = _MODELS[self.model].NUM_PARAMS
        if np.shape(self.params) != (n,):
            raise CalibrationError(f"camera {self.label!r}: model {self.model} needs {n} parameters, "
                                   f"got {np.shape(self.params)}")

    @property
    def principal_point(self) -> FloatArray:
        """``(cx, cy)`` in pixels."""
        return np.asarray(self.params[1:3] if self.model == "fisheye624" else self.params[2:4], dtype=float)

    @property
    def size(self) -> tuple[int, int]:
        """``(width, height)`` in pixels."""
        return self.width, self.height


@dataclass(frozen=True)
class Projection:
    """Pixels (N, 2), NaN where ``status`` (N,) is not ``RowStatus.OK``."""

    uv: FloatArray
    status: NDArray[np.int8]

    @property
    def ok(self) -> NDArray[np.bool_]:
        """Which points got a pixel."""
        return self.status == RowStatus.OK


def pinhole_camera(label: str, width: int, height: int, fovy_deg: float,
                   T_device_camera: ArrayLike | None = None) -> CameraCalibration:
    """A square-pixel pinhole camera (e.g. the simulated glasses) of vertical field of view ``fovy_deg``.

    Its cone limit is just under 90 degrees off axis, so only the image bounds decide.
    """
    T = np.eye(4) if T_device_camera is None else np.asarray(T_device_camera, dtype=float)
    return CameraCalibration(label=label, model="pinhole", params=pinhole.params_from_fov(width, height, fovy_deg),
                             width=width, height=height, T_device_camera=T, max_angle_rad=0.5 * np.pi - 1e-6)


def project_raw(model: CameraModel, points: ArrayLike, params: ArrayLike) -> FloatArray:
    """Pixels of camera-frame points with no checks (``params`` (P,) or (N, P))."""
    return _MODELS[model].project(points, params)


def project(camera: CameraCalibration, points_camera: ArrayLike, params: ArrayLike | None = None) -> Projection:
    """Project (N, 3) camera-frame points with the validity rules above.

    ``params`` may override the camera's parameters per point, (N, P), for rows that
    use different calibration records of the same camera (same model and size).
    """
    X = np.atleast_2d(np.asarray(points_camera, dtype=float))
    P = np.asarray(camera.params if params is None else params, dtype=float)
    n = X.shape[0]
    status = np.full(n, RowStatus.OK, dtype=np.int8)
    uv = np.full((n, 2), np.nan)
    finite = np.all(np.isfinite(X), axis=1)
    angle = np.full(n, np.inf)
    angle[finite] = np.arctan2(np.linalg.norm(X[finite, :2], axis=1), X[finite, 2])
    in_cone = angle <= camera.max_angle_rad
    status[~in_cone] = RowStatus.OUTSIDE_FIELD_OF_VIEW
    idx = np.flatnonzero(in_cone)
    if idx.size:
        sub = P if P.ndim == 1 else P[idx]
        px = project_raw(camera.model, X[idx], sub)
        inside = (px[:, 0] >= -0.5) & (px[:, 0] <= camera.width - 0.5) & (px[:, 1] >= -0.5) & (px[:, 1] <= camera.height - 0.5)
        ok = inside.copy()
        status[idx[~inside]] = RowStatus.OUTSIDE_IMAGE
        if camera.valid_radius_px is not None:
            c = sub[..., 1:3] if camera.model == "fisheye624" else sub[..., 2:4]
            in_circle = np.sum((px - c) ** 2, axis=-1) <= camera.valid_radius_px**2
            status[idx[inside & ~in_circle]] = RowStatus.OUTSIDE_VALID_RADIUS
            ok &= in_circle
        uv[idx[ok]] = px[ok]
    return Projection(uv=uv, status=status)


def unproject(camera: CameraCalibration, pixels: ArrayLike) -> FloatArray:
    """Unit rays (N, 3) in the camera frame through pixels (N, 2); NaN outside the image."""
    uv = np.atleast_2d(np.asarray(pixels, dtype=float))
    rays = np.full((uv.shape[0], 3), np.nan)
    inside = (uv[:, 0] >= -0.5) & (uv[:, 0] <= camera.width - 0.5) & (uv[:, 1] >= -0.5) & (uv[:, 1] <= camera.height - 0.5)
    if np.any(inside):
        r = _MODELS[camera.model].unproject(uv[inside], camera.params)
        rays[inside] = r / np.linalg.norm(r, axis=1, keepdims=True)
    return rays


def rescale(camera: CameraCalibration, new_size: tuple[int, int], scale: float,
            offset: tuple[float, float] = (0.0, 0.0)) -> CameraCalibration:
    """Crop ``offset`` pixels from each side, then scale: ``new = (old - 2 offset) * scale``."""
    for old, new, off in zip(camera.size, new_size, offset):
        if abs((old - 2.0 * off) * scale - new) > 1e-6:
            raise CalibrationError(f"camera {camera.label!r}: {camera.size} cropped by {offset} and scaled by {scale} "
                                   f"is not {new_size}")
    p = np.array(camera.params, dtype=float)
    ci = 1 if camera.model == "fisheye624" else 2
    fi = [0] if camera.model == "fisheye624" else [0, 1]
    p[fi] *= scale
    p[ci:ci + 2] = scale * (p[ci:ci + 2] - np.asarray(offset) + 0.5) - 0.5
    radius = None if camera.valid_radius_px is None else camera.valid_radius_px * scale
    return replace(camera, params=p, width=int(new_size[0]), height=int(new_size[1]), valid_radius_px=radius)


#: Aria Gen1 RGB: a full-resolution 2880x2880 calibration becomes the usual 1408x1408 image
#: by cropping 32 px on every side and binning 2x2.
ARIA_RGB_FULL = (2880, 2880)
ARIA_RGB_BINNED = (1408, 1408)


def aria_rgb_to_binned(camera: CameraCalibration) -> CameraCalibration:
    """A 2880x2880 Aria RGB calibration rescaled to 1408x1408 (offset 32 px, scale 0.5); others unchanged."""
    if camera.size == ARIA_RGB_BINNED:
        return camera
    if camera.size != ARIA_RGB_FULL:
        raise CalibrationError(f"camera {camera.label!r}: expected a {ARIA_RGB_FULL} or {ARIA_RGB_BINNED} "
                               f"calibration, got {camera.size}")
    return rescale(camera, ARIA_RGB_BINNED, 0.5, (32.0, 32.0))
