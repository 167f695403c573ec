"""Gaze points into camera pixels: at each row's own time, or into one reference frame.

Frames: ``T_a_b`` maps points of frame b into frame a (see :mod:`.se3`). With CPF
gaze point ``p``, device-CPF transform ``T_device_cpf``, RGB extrinsics
``T_device_rgb`` and head poses ``T_world_device(t)``:

- own time (no head pose needed):
  ``p_rgb = T_device_rgb^-1 @ T_device_cpf @ p``, using the online-calibration
  record closest in time to the row;
- into the reference time T of a word window (the paper's re-expression): each
  sample i at time t_i goes to the world with its own head pose and comes back
  through the head pose at T,

      p_rgb_T = T_device_rgb(T)^-1 @ T_world_device(T)^-1 @ T_world_device(t_i) @ T_device_cpf @ p_i,

  with the calibration record closest to T. At t_i = T this is the own-time
  projection. Rows outside the trajectory's time range get ``NO_HEAD_POSE``.

Pixels then follow :func:`famhri_rt.gaze.camera.project`. Everything is vectorised
over rows; :func:`reconstruct_window` is the per-target call of the pipeline
(N samples -> N pixels in one reference camera).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .camera import CameraCalibration, Projection, project
from .online_calibration import CalibrationRecord, closest_record, rgb_camera
from .se3 import inverse, transform_points
from .status import RowStatus
from .trajectory import Trajectory, pose_at, poses_at

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class RowProjection:
    """Per-row result: pixels (N, 2) (NaN if none), ``status`` (N,), record index used (N,)."""

    t_us: NDArray[np.int64]
    uv: FloatArray
    status: NDArray[np.int8]
    record_index: NDArray[np.intp]


def reexpress(points_cpf: ArrayLike, T_world_device: ArrayLike, T_world_device_ref: ArrayLike,
              T_device_cpf: ArrayLike, T_device_camera: ArrayLike) -> FloatArray:
    """Camera-frame points (N, 3) at the reference pose of CPF points (N, 3) seen from poses (N, 4, 4)."""
    T_cam_ref_device = inverse(np.asarray(T_world_device_ref) @ np.asarray(T_device_camera))
    T = T_cam_ref_device @ np.asarray(T_world_device) @ np.asarray(T_device_cpf)
    return transform_points(T, points_cpf)


def reconstruct_window(t_us: ArrayLike, points_cpf: ArrayLike, trajectory: Trajectory, reference_time_us: int,
                       camera: CameraCalibration, T_device_cpf: ArrayLike) -> Projection:
    """N gaze samples of one word window as N pixels of ``camera`` at ``reference_time_us``.

    ``camera.T_device_camera`` is the extrinsics used. When the reference time has no
    head pose, every row is ``NO_HEAD_POSE``.
    """
    t = np.atleast_1d(np.asarray(t_us, dtype=np.int64))
    P = np.atleast_2d(np.asarray(points_cpf, dtype=float))
    status = np.full(t.shape[0], RowStatus.NO_HEAD_POSE, dtype=np.int8)
    uv = np.full((t.shape[0], 2), np.nan)
    T_ref = pose_at(trajectory, int(reference_time_us))
    if T_ref is None:
        return Projection(uv=uv, status=status)
    q = poses_at(trajectory, t)
    rows = np.flatnonzero(q.valid & np.all(np.isfinite(P), axis=1))
    status[q.valid & ~np.all(np.isfinite(P), axis=1)] = RowStatus.INVALID_GAZE
    if rows.size:
        pc = reexpress(P[rows], q.T_world_device[rows], T_ref, T_device_cpf, camera.T_device_camera)
        proj = project(camera, pc)
        uv[rows] = proj.uv
        status[rows] = proj.status
    return Projection(uv=uv, status=status)


def project_rows(t_us: ArrayLike, points_cpf: ArrayLike, records: list[CalibrationRecord], T_device_cpf: ArrayLike,
                 *, image_size: tuple[int, int] = (1408, 1408), T_device_camera: ArrayLike | None = None,
                 trajectory: Trajectory | None = None, reference_time_us: int | None = None) -> RowProjection:
    """Project every row, at its own time or (``reference_time_us`` + ``trajectory``) into one frame.

    ``T_device_camera`` overrides the records' calibrated RGB extrinsics (e.g. the CAD
    pose from :func:`famhri_rt.gaze.cad.t_device_sensor_cad`). Rows with NaN points
    are ``INVALID_GAZE``.
    """
    t = np.atleast_1d(np.asarray(t_us, dtype=np.int64))
    P = np.atleast_2d(np.asarray(points_cpf, dtype=float))
    finite = np.all(np.isfinite(P), axis=1)
    if reference_time_us is not None:
        if trajectory is None:
            raise ValueError("a reference time needs a trajectory")
        k = int(closest_record(records, [reference_time_us])[0])
        cam = _with_extrinsics(rgb_camera(records[k], image_size), T_device_camera)
        proj = reconstruct_window(t, P, trajectory, reference_time_us, cam, T_device_cpf)
        return RowProjection(t_us=t, uv=proj.uv, status=proj.status, record_index=np.full(t.shape[0], k))
    idx = closest_record(records, t)
    uv = np.full((t.shape[0], 2), np.nan)
    status = np.full(t.shape[0], RowStatus.INVALID_GAZE, dtype=np.int8)
    used = np.unique(idx[finite])
    cams = {int(k): _with_extrinsics(rgb_camera(records[int(k)], image_size), T_device_camera) for k in used}
    rows = np.flatnonzero(finite)
    if rows.size:
        slot = np.searchsorted(used, idx[rows])  # row -> position among the records used
        T_cam_cpf = inverse(np.stack([cams[int(k)].T_device_camera for k in used])) @ np.asarray(T_device_cpf)
        params = np.stack([cams[int(k)].params for k in used])
        proj = project(cams[int(used[0])], transform_points(T_cam_cpf[slot], P[rows]), params=params[slot])
        uv[rows] = proj.uv
        status[rows] = proj.status
    return RowProjection(t_us=t, uv=uv, status=status, record_index=idx)


def _with_extrinsics(camera: CameraCalibration, T_device_camera: ArrayLike | None) -> CameraCalibration:
    if T_device_camera is None:
        return camera
    return replace(camera, T_device_camera=np.asarray(T_device_camera, dtype=float))
