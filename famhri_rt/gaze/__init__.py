"""The gaze front end's inputs and geometry: Aria files in, gaze pixels out.

Readers (no dependency beyond numpy): MPS eye gaze of every generation
(:mod:`.eyegaze_csv`), the closed-loop trajectory (:mod:`.trajectory`), online
calibration (:mod:`.online_calibration`), words with timestamps (:mod:`.words`);
VRS device calibration and images through the optional ``projectaria-tools``
(:mod:`.vrs`). Geometry: CPF gaze points (:mod:`.cpf`, :mod:`.gaze_points`,
:mod:`.vergence`), CAD extrinsics (:mod:`.cad`), SE(3) (:mod:`.se3`), cameras
(:mod:`.camera`, :mod:`.fisheye624`, :mod:`.pinhole`) and the reconstruction of
a word window into one reference frame (:mod:`.reconstruct`). Per-row outcomes
are status codes (:mod:`.status`), never exceptions; unreadable files raise
:mod:`.errors`. See ``docs/gaze.md``.
"""

from __future__ import annotations

from .cad import t_device_cpf, t_device_sensor_cad
from .camera import (CameraCalibration, Projection, aria_rgb_to_binned, pinhole_camera, project, rescale,
                     unproject)
from .cpf import gaze_direction, gaze_point
from .errors import CalibrationError, GazeError, GazeFormatError, OptionalDependencyError
from .eyegaze_csv import EyeGazeTable, GazeSchema, read_eyegaze
from .gaze_points import GazePoints, gaze_points
from .online_calibration import CalibrationRecord, closest_record, read_online_calibration, rgb_camera
from .reconstruct import RowProjection, project_rows, reconstruct_window, reexpress
from .status import DepthSource, RowStatus, reason
from .trajectory import PoseQuery, Trajectory, pose_at, poses_at, read_trajectory
from .vergence import Vergence, vergence
from .words import Word, read_aea_speech, read_whisper_json, read_words, read_words_csv

__all__ = [
    "CalibrationError", "CalibrationRecord", "CameraCalibration", "DepthSource", "EyeGazeTable", "GazeError",
    "GazeFormatError", "GazePoints", "GazeSchema", "OptionalDependencyError", "PoseQuery", "Projection",
    "RowProjection", "RowStatus", "Trajectory", "Vergence", "Word", "aria_rgb_to_binned",
    "closest_record", "gaze_direction", "gaze_point", "gaze_points", "pinhole_camera", "pose_at", "poses_at", "project",
    "project_rows", "read_aea_speech", "read_eyegaze", "read_online_calibration", "read_trajectory",
    "read_whisper_json", "read_words", "read_words_csv", "reason", "reconstruct_window", "reexpress", "rescale",
    "rgb_camera", "t_device_cpf", "t_device_sensor_cad", "unproject", "vergence",
]
