"""Writers of the Aria/MPS files a real recording has, for the synthetic user (the readers' inverses).

| file | reader | written |
|---|---|---|
| MPS eye gaze CSV (Gen1 ``generalized_eye_gaze.csv`` columns) | :func:`famhri_rt.gaze.read_eyegaze` (schema ``single``) | ``tracking_timestamp_us`` (us), ``yaw/pitch_rads_cpf`` and their ``_low``/``_high`` bounds (rad, CPF), ``depth_m`` (m), ``session_uid`` |
| ``closed_loop_trajectory.csv`` | :func:`famhri_rt.gaze.read_trajectory` | ``T_world_device`` (m, unit quaternion x y z w), device-frame linear (m/s) and angular (rad/s) velocities by finite differences, gravity in the world (z up: (0, 0, -9.81)) |
| ``online_calibration.jsonl`` | :func:`famhri_rt.gaze.read_online_calibration` | one record: each camera's ``Projection`` (``Pinhole`` ``[fx, fy, cx, cy]`` or ``FisheyeRadTanThinPrism``), ``T_Device_Camera`` (``UnitQuaternion`` ``[w, [x, y, z]]``), always with ``ImageSizes`` |
| ``words.csv`` | :func:`famhri_rt.gaze.read_words_csv` | header ``word,start,end``, seconds |

Numbers carry more digits than MPS writes (angles 1e-9 rad, positions 1e-9 m,
quaternions 1e-12), so what is read back equals what was simulated to well under a
pixel. Every writer creates or overwrites its file and returns its path.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from famhri_rt.gaze.camera import CameraCalibration
from famhri_rt.gaze.se3 import rot_to_quat, so3_log
from famhri_rt.gaze.words import Word

GRAVITY_WORLD = (0.0, 0.0, -9.81)
_GAZE_COLUMNS = ("tracking_timestamp_us", "yaw_rads_cpf", "pitch_rads_cpf", "yaw_low_rads_cpf", "pitch_low_rads_cpf",
                 "yaw_high_rads_cpf", "pitch_high_rads_cpf", "depth_m", "session_uid")
_TRAJ_COLUMNS = ("graph_uid", "tracking_timestamp_us", "utc_timestamp_ns", "tx_world_device", "ty_world_device",
                 "tz_world_device", "qx_world_device", "qy_world_device", "qz_world_device", "qw_world_device",
                 "device_linear_velocity_x_device", "device_linear_velocity_y_device",
                 "device_linear_velocity_z_device", "angular_velocity_x_device", "angular_velocity_y_device",
                 "angular_velocity_z_device", "gravity_x_world", "gravity_y_world", "gravity_z_world", "quality_score")
_MODEL_NAMES = {"pinhole": "Pinhole", "fisheye624": "FisheyeRadTanThinPrism"}


def write_eyegaze_csv(path: str | Path, t_us: np.ndarray, yaw: np.ndarray, pitch: np.ndarray, depth_m: np.ndarray,
                      half_width_rad: np.ndarray, session_uid: str) -> Path:
    """MPS eye gaze rows; ``half_width_rad`` (N,) sets the low/high bounds ``yaw -+ w``, ``pitch -+ w``.
    A NaN angle is written as ``nan`` (the readers report such a row as invalid gaze)."""
    p = Path(path)
    lines = [",".join(_GAZE_COLUMNS)]
    for t, y, q, d, w in zip(np.asarray(t_us, dtype=np.int64), yaw, pitch, depth_m, half_width_rad):
        lines.append(f"{int(t)},{y:.9f},{q:.9f},{y - w:.9f},{q - w:.9f},{y + w:.9f},{q + w:.9f},{d:.6f},{session_uid}")
    p.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return p


def write_trajectory_csv(path: str | Path, t_us: np.ndarray, T_world_device: np.ndarray, graph_uid: str) -> Path:
    """MPS closed-loop trajectory rows (times must increase; see the module table for the columns)."""
    p = Path(path)
    t = np.asarray(t_us, dtype=np.int64)
    T = np.asarray(T_world_device, dtype=float)
    R, x = T[:, :3, :3], T[:, :3, 3]
    q = rot_to_quat(R)
    v_dev = np.zeros_like(x)
    w_dev = np.zeros_like(x)
    if len(t) > 1:
        dt = np.diff(t).astype(float) * 1e-6
        v_world = np.diff(x, axis=0) / dt[:, None]
        v = np.einsum("nji,nj->ni", R[:-1], v_world)  # R^T v: world -> device
        w = so3_log(np.einsum("nji,njk->nik", R[:-1], R[1:])) / dt[:, None]  # body rates
        v_dev[:-1], w_dev[:-1] = v, w
        v_dev[-1], w_dev[-1] = v[-1], w[-1]
    g = ",".join(f"{c:.6f}" for c in GRAVITY_WORLD)
    lines = [",".join(_TRAJ_COLUMNS)]
    for i in range(len(t)):
        lines.append(f"{graph_uid},{int(t[i])},-1,{x[i, 0]:.9f},{x[i, 1]:.9f},{x[i, 2]:.9f},"
                     f"{q[i, 0]:.12f},{q[i, 1]:.12f},{q[i, 2]:.12f},{q[i, 3]:.12f},"
                     f"{v_dev[i, 0]:.6f},{v_dev[i, 1]:.6f},{v_dev[i, 2]:.6f},"
                     f"{w_dev[i, 0]:.6f},{w_dev[i, 1]:.6f},{w_dev[i, 2]:.6f},{g},1.0")
    p.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return p


def camera_json(camera: CameraCalibration) -> dict:
    """One ``CameraCalibrations`` entry of an online calibration record."""
    if camera.model not in _MODEL_NAMES:
        raise ValueError(f"camera {camera.label!r}: cannot write model {camera.model!r}")
    x, y, z, w = (float(v) for v in rot_to_quat(camera.T_device_camera[:3, :3]))
    return {"Calibrated": True, "Label": camera.label, "SerialNumber": camera.serial,
            "Projection": {"Name": _MODEL_NAMES[camera.model], "Params": [float(v) for v in camera.params],
                           "Description": "simulated glasses" if camera.model == "pinhole" else ""},
            "T_Device_Camera": {"Translation": [float(v) for v in camera.T_device_camera[:3, 3]],
                                "UnitQuaternion": [w, [x, y, z]]}}


def write_online_calibration(path: str | Path, t_us: int, cameras: list[CameraCalibration]) -> Path:
    """One online calibration record at ``t_us`` with ``ImageSizes`` (one ``[w, h]`` per camera)."""
    p = Path(path)
    rec = {"utc_timestamp_ns": -1, "tracking_timestamp_us": int(t_us),
           "ImageSizes": [[c.width, c.height] for c in cameras],
           "CameraCalibrations": [camera_json(c) for c in cameras]}
    p.write_text(json.dumps(rec) + "\n", encoding="utf-8")
    return p


def write_words_csv(path: str | Path, words: list[Word]) -> Path:
    """The paper's word CSV: ``word,start,end`` (s, 6 decimals); the word as ``raw`` (else ``text``)."""
    p = Path(path)
    with open(p, "w", newline="", encoding="utf-8") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(["word", "start", "end"])
        for w in words:
            out.writerow([w.raw or w.text, f"{w.start_s:.6f}", f"{w.end_s:.6f}"])
    return p
