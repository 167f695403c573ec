"""MPS online calibration (``online_calibration*.jsonl``): one device calibration per line.

Each line is a JSON object with ``tracking_timestamp_us`` (device time, us) and
``CameraCalibrations``: a list of cameras, each with ``Label`` (``camera-rgb``,
``camera-slam-left``, ...), ``Projection`` (``Name`` ``FisheyeRadTanThinPrism``
with 15 ``Params`` = FISHEYE624, or ``Pinhole`` with 4 ``Params`` ``[fx, fy, cx, cy]``
in the order of :mod:`.pinhole`, pixel centres at integers: the simulated glasses) and
``T_Device_Camera`` (``Translation`` in m and ``UnitQuaternion`` ``[w, [x, y, z]]``),
the calibrated extrinsics. Cameras of other models are skipped.

The resolution trap: newer files (``online_calibration_v1_1_0.jsonl``) carry
``ImageSizes`` (one ``[w, h]`` per camera, same order), and their RGB camera is
1408x1408 (f about 609 px). Older files have no ``ImageSizes``, and their RGB
camera is the full sensor, 2880x2880 (f about 1220 px). Using a 2880 calibration on
1408 images puts every pixel about 2x off. This reader records the true size of
each camera (``ImageSizes``, else the Aria sizes by label: RGB 2880x2880,
SLAM/ET 640x480); :func:`rgb_camera` then returns the RGB camera at the size the
caller's images have (1408 by default), cropping 32 px and halving when needed.
A pinhole camera has no Aria default size: it must come with ``ImageSizes`` (else a
:class:`GazeFormatError`), and :func:`rgb_camera` returns it unchanged when the sizes
match, or scaled (``f' = s f``, ``c' = s (c + 0.5) - 0.5``) for images of the same
aspect at another resolution. Its cone limit is just under 90 degrees off axis, so
only the image bounds decide whether a pixel exists (as :func:`.camera.pinhole_camera`).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from famhri_rt.dsl import json_limits

from . import pinhole
from .csv_table import INT64_MAX, INT64_MIN
from .camera import ARIA_RGB_BINNED, ARIA_RGB_FULL, CameraCalibration, aria_rgb_to_binned, rescale
from .errors import CalibrationError, GazeFormatError

RGB_LABEL = "camera-rgb"
_FISHEYE624_NAMES = {"FisheyeRadTanThinPrism", "Fisheye624", "FISHEYE624"}
_PINHOLE_NAMES = {"Pinhole", "PINHOLE", "pinhole"}
#: Largest off-axis angle of a pinhole ray: just under 90 degrees (the image bounds decide).
PINHOLE_MAX_ANGLE_RAD = 0.5 * math.pi - 1e-6
#: Longest image side (px) a calibration may state: far beyond any camera (Aria's RGB is 2880), and small
#: enough that the scale arithmetic of :func:`rgb_camera` stays in float range.
MAX_IMAGE_SIDE = 100_000
#: Image sizes by label when a record does not say (Aria Gen1 sensor sizes).
DEFAULT_SIZES: dict[str, tuple[int, int]] = {RGB_LABEL: ARIA_RGB_FULL}
DEFAULT_SIZE = (640, 480)
#: Largest off-axis angle of a valid ray, by label (the official tools' values).
MAX_ANGLE_RAD: dict[str, float] = {RGB_LABEL: 1.0, "camera-slam-left": 1.4, "camera-slam-right": 1.4}
DEFAULT_MAX_ANGLE_RAD = 0.75


@dataclass(frozen=True)
class CalibrationRecord:
    """One online calibration: its time (us), the 1-based line it came from, cameras by label."""

    t_us: int
    line: int
    cameras: dict[str, CameraCalibration]


def read_online_calibration(path: str | Path) -> list[CalibrationRecord]:
    """Read an MPS online-calibration JSONL file; records sorted by time."""
    p = str(path)
    try:
        text = Path(p).read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise GazeFormatError(p, None, f"cannot read online calibration: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise GazeFormatError(p, None, f"not a UTF-8 text file ({exc.reason} at byte {exc.start})") from None
    records: list[CalibrationRecord] = []
    for n, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            obj = json_limits.loads(line)
        except json.JSONDecodeError as exc:
            raise GazeFormatError(p, n, f"not valid JSON ({exc.msg} at column {exc.colno})") from None
        records.append(_record(p, n, obj))
    if not records:
        raise GazeFormatError(p, None, "no online calibration records")
    records.sort(key=lambda r: r.t_us)
    return records


def _record(path: str, line: int, obj: object) -> CalibrationRecord:
    if not isinstance(obj, dict):
        raise GazeFormatError(path, line, "expected a JSON object per line")
    t = obj.get("tracking_timestamp_us")
    if not isinstance(t, (int, float)) or isinstance(t, bool) or (isinstance(t, float) and not math.isfinite(t)):
        raise GazeFormatError(path, line, "missing or non-numeric 'tracking_timestamp_us'")
    if not INT64_MIN <= t <= INT64_MAX:  # compared exactly: an int of 400 digits is not converted to float
        raise GazeFormatError(path, line, "'tracking_timestamp_us' is outside the 64-bit integer range")
    cams = obj.get("CameraCalibrations")
    if not isinstance(cams, list):
        raise GazeFormatError(path, line, "missing 'CameraCalibrations' list")
    sizes = obj.get("ImageSizes")
    if sizes is not None and (not isinstance(sizes, list) or len(sizes) != len(cams)):
        raise GazeFormatError(path, line, "'ImageSizes' must list one [w, h] per camera")
    cameras: dict[str, CameraCalibration] = {}
    for i, cam in enumerate(cams):
        size = None if sizes is None else sizes[i]
        calib = _camera(path, line, i, cam, size)
        if calib is not None:
            cameras[calib.label] = calib
    return CalibrationRecord(t_us=int(t), line=line, cameras=cameras)


def _pose(q_xyzw: NDArray[np.float64], t: NDArray[np.float64]) -> NDArray[np.float64]:
    """``T_device_camera`` (4, 4) from one quaternion (x, y, z, w; normalised here) and translation (m).

    The matrix of :func:`.se3.quat_to_rot`, written for one quaternion in plain floats: a file holds
    thousands of cameras, and the vectorised form costs about 20x more per single call.
    """
    x, y, z, w = (float(v) for v in q_xyzw / math.sqrt(float(q_xyzw @ q_xyzw)))
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), float(t[0])],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w), float(t[1])],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y), float(t[2])],
        [0.0, 0.0, 0.0, 1.0],
    ])


def _camera(path: str, line: int, i: int, cam: object, size: object) -> CameraCalibration | None:
    where = f"camera {i}"
    try:
        label = str(cam["Label"])  # type: ignore[index]
        where = f"camera {label!r}"
        proj = cam["Projection"]  # type: ignore[index]
        name, params = str(proj["Name"]), np.asarray(proj["Params"], dtype=float)
        ext = cam["T_Device_Camera"]  # type: ignore[index]
        trans = np.asarray(ext["Translation"], dtype=float)
        w, xyz = ext["UnitQuaternion"]
        quat = np.array([*np.asarray(xyz, dtype=float), float(w)])
        if size is None:
            width, height = DEFAULT_SIZES.get(label, DEFAULT_SIZE)
        else:
            width, height = (int(v) for v in size)  # type: ignore[union-attr]
    except (KeyError, TypeError, ValueError, OverflowError) as exc:  # OverflowError: an integer beyond float range
        raise GazeFormatError(path, line, f"{where}: malformed calibration ({type(exc).__name__}: {exc})") from None
    if name in _FISHEYE624_NAMES:
        model, n_params, max_angle = "fisheye624", 15, MAX_ANGLE_RAD.get(label, DEFAULT_MAX_ANGLE_RAD)
    elif name in _PINHOLE_NAMES:
        model, n_params, max_angle = "pinhole", pinhole.NUM_PARAMS, PINHOLE_MAX_ANGLE_RAD
        if size is None:
            raise GazeFormatError(path, line, f"{where}: a Pinhole camera needs 'ImageSizes' (a pinhole has no "
                                              "default image size)")
    else:
        return None  # a model this runtime does not project with; the camera is skipped
    if params.shape != (n_params,) or trans.shape != (3,) or quat.shape != (4,) or not np.all(np.isfinite(params)):
        raise GazeFormatError(path, line, f"{where}: expected {n_params} {name} projection params, a 3-vector "
                                          "and a quaternion")
    if not (np.all(np.isfinite(trans)) and np.all(np.isfinite(quat)) and 1e-9 < np.linalg.norm(quat) < np.inf):
        raise GazeFormatError(path, line, f"{where}: T_Device_Camera needs a finite translation and a non-zero "
                                          "finite quaternion")
    if not (0 < width <= MAX_IMAGE_SIDE and 0 < height <= MAX_IMAGE_SIDE):  # ints: compared exactly, any size
        raise GazeFormatError(path, line, f"{where}: image size {_side(width)}x{_side(height)} must be positive and "
                                          f"at most {MAX_IMAGE_SIDE} px a side")
    T = _pose(quat, trans)
    return CameraCalibration(label=label, model=model, params=params, width=width, height=height,
                             T_device_camera=T, max_angle_rad=max_angle,
                             serial=str(cam.get("SerialNumber", "")))  # type: ignore[union-attr]


def record_times(records: list[CalibrationRecord]) -> NDArray[np.int64]:
    """The records' times (us), sorted."""
    return np.array([r.t_us for r in records], dtype=np.int64)


def closest_record(records: list[CalibrationRecord], t_us: ArrayLike) -> NDArray[np.intp]:
    """Index of the record closest in time to each query (ties go to the earlier record)."""
    times = record_times(records)
    t = np.atleast_1d(np.asarray(t_us, dtype=np.int64))
    hi = np.clip(np.searchsorted(times, t, side="left"), 0, len(times) - 1)
    lo = np.maximum(hi - 1, 0)
    return np.where(np.abs(t - times[lo]) <= np.abs(times[hi] - t), lo, hi)


def _side(n: int) -> str:
    """An image side for a message: the number, or its first digits and length when it is huge."""
    text = str(n)
    return text if len(text) <= 12 else f"{text[:6]}...({len(text)} digits)"


def rgb_camera(record: CalibrationRecord, image_size: tuple[int, int] = ARIA_RGB_BINNED,
               label: str = RGB_LABEL) -> CameraCalibration:
    """The record's RGB camera for images of ``image_size`` (1408 or 2880 square for Aria's fisheye).

    A camera calibrated at ``image_size`` comes back unchanged (no crop, no halving); a pinhole
    camera of the same aspect is scaled to it; anything else raises :class:`CalibrationError`.
    """
    cam = record.cameras.get(label)
    if cam is None:
        raise CalibrationError(f"calibration record at {record.t_us} us (line {record.line}) has no {label!r}")
    if tuple(image_size) == cam.size:
        return cam
    if cam.model == "pinhole":
        scale = image_size[0] / cam.width
        if abs(cam.height * scale - image_size[1]) > 1e-6:
            raise CalibrationError(f"pinhole {label!r} is calibrated at {cam.size}; images of {tuple(image_size)} "
                                   "have another aspect")
        return rescale(cam, (int(image_size[0]), int(image_size[1])), scale)
    if tuple(image_size) == ARIA_RGB_BINNED:
        return aria_rgb_to_binned(cam)
    raise CalibrationError(f"{label!r} is calibrated at {cam.size}; cannot serve images of {tuple(image_size)}")
