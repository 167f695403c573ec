"""Device calibration and images inside Aria VRS files, through optional ``projectaria-tools``.

VRS is a binary container; only Meta's ``projectaria-tools`` (PyPI, tested with
2.3.0) reads it, so this module imports it lazily and raises
:class:`OptionalDependencyError` with the install line when it is absent. What it
returns is this runtime's own data (numpy arrays and dataclasses), so nothing
downstream depends on the package.

- :func:`read_device_calibration`: the factory calibration in the file: every
  FISHEYE624 camera (intrinsics at the size of the recorded images, calibrated
  ``T_device_camera``, max angle and valid radius), ``T_device_cpf`` (Gen1: the CAD
  CPF of the frame size the file records; Gen2: as the file provides), the CAD
  ``T_device_sensor`` of each camera and the device subtype (``DVT-S``/``DVT-L``).
- :func:`read_images`: frames of one stream (by label such as ``camera-rgb`` or by
  stream id such as ``214-1``; ADT's ``segmentations.vrs`` has ``400-1``, whose
  frames are uint64 instance ids) with capture times in nanoseconds of device time.
  Images are as recorded (Aria RGB is rotated 90 degrees from upright).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .camera import CameraCalibration
from .errors import GazeFormatError, OptionalDependencyError

INSTALL_HINT = "pip install projectaria-tools==2.3.0"


@dataclass(frozen=True)
class DeviceCalibration:
    """A VRS factory calibration: cameras by label, ``T_device_cpf`` (4, 4), CAD poses, subtype."""

    subtype: str
    generation: str
    T_device_cpf: NDArray[np.float64]
    cameras: dict[str, CameraCalibration]
    cad_T_device_camera: dict[str, NDArray[np.float64]]


@dataclass(frozen=True)
class VrsImage:
    """One frame: ``t_ns`` capture time (device time, ns) and the pixel array as stored."""

    t_ns: int
    image: NDArray[Any]


def _package() -> tuple[ModuleType, ModuleType]:
    try:
        from projectaria_tools.core import calibration, data_provider
    except ImportError as exc:  # pragma: no cover - exercised only without the package
        raise OptionalDependencyError(f"reading VRS files needs projectaria-tools ({INSTALL_HINT})") from exc
    return calibration, data_provider


def _provider(path: str | Path) -> Any:
    _, data_provider = _package()
    p = str(path)
    if not Path(p).is_file():
        raise GazeFormatError(p, None, "no such VRS file")
    provider = data_provider.create_vrs_data_provider(p)
    if provider is None:
        raise GazeFormatError(p, None, "not a readable VRS file")
    return provider


def read_device_calibration(path: str | Path) -> DeviceCalibration:
    """The device calibration stored in a VRS file (see the module docstring)."""
    calibration, _ = _package()
    dc = _provider(path).get_device_calibration()
    if dc is None:
        raise GazeFormatError(str(path), None, "the VRS file has no device calibration")
    cameras: dict[str, CameraCalibration] = {}
    cad: dict[str, NDArray[np.float64]] = {}
    for label in dc.get_camera_labels():
        cam = dc.get_camera_calib(label)
        if cam is None or cam.get_model_name() != calibration.CameraModelType.FISHEYE624:
            continue
        w, h = (int(v) for v in cam.get_image_size())
        radius = cam.get_valid_radius()
        cameras[label] = CameraCalibration(
            label=label, model="fisheye624", params=np.asarray(cam.get_projection_params(), dtype=float),
            width=w, height=h, T_device_camera=np.asarray(cam.get_transform_device_camera().to_matrix(), dtype=float),
            max_angle_rad=float(cam.get_max_solid_angle()), valid_radius_px=None if radius is None else float(radius),
            serial=str(cam.get_serial_number()))
        pose = dc.get_transform_device_sensor(label, True)
        if pose is not None:
            cad[label] = np.asarray(pose.to_matrix(), dtype=float)
    return DeviceCalibration(subtype=str(dc.get_device_subtype()), generation=str(dc.get_device_version().name),
                             T_device_cpf=np.asarray(dc.get_transform_device_cpf().to_matrix(), dtype=float),
                             cameras=cameras, cad_T_device_camera=cad)


def stream_ids(path: str | Path) -> dict[str, str]:
    """Stream ids of the file (``"214-1"``) with their labels (``""`` when unlabelled)."""
    provider = _provider(path)
    return {str(s): provider.get_label_from_stream_id(s) or "" for s in provider.get_all_streams()}


def read_images(path: str | Path, stream: str = "camera-rgb", indices: list[int] | None = None) -> list[VrsImage]:
    """Frames of one image stream, by label or stream id, all or the given indices."""
    provider = _provider(path)
    sid = None
    for s in provider.get_all_streams():
        if str(s) == stream or provider.get_label_from_stream_id(s) == stream:
            sid = s
            break
    if sid is None:
        raise GazeFormatError(str(path), None, f"no stream {stream!r}; streams: {sorted(stream_ids(path))}")
    count = provider.get_num_data(sid)
    wanted = range(count) if indices is None else indices
    frames: list[VrsImage] = []
    for i in wanted:
        if not 0 <= i < count:
            raise GazeFormatError(str(path), None, f"stream {stream!r} has {count} frames; no frame {i}")
        data, record = provider.get_image_data_by_index(sid, i)
        frames.append(VrsImage(t_ns=int(record.capture_timestamp_ns), image=np.array(data.to_numpy_array())))
    return frames
