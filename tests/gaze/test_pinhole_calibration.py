"""Online calibration with a ``Pinhole`` RGB camera (the simulated glasses): read as written, never halved."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from famhri_rt.gaze import CalibrationError, GazeFormatError, project, read_online_calibration, rgb_camera, unproject
from famhri_rt.gaze.camera import pinhole_camera
from famhri_rt.gaze.se3 import rot_to_quat, so3_exp

FX, FY, CX, CY = 492.9, 493.1, 703.5, 703.25
SIZE = (1408, 1408)


def _camera(name: str = "Pinhole", params: list[float] | None = None) -> dict:
    R = so3_exp(np.array([0.1, -0.2, 0.05]))
    x, y, z, w = rot_to_quat(R)
    return {"Label": "camera-rgb", "SerialNumber": "sim",
            "Projection": {"Name": name, "Params": params if params is not None else [FX, FY, CX, CY]},
            "T_Device_Camera": {"Translation": [0.05, 0.007, 0.013], "UnitQuaternion": [w, [x, y, z]]}}


def _write(tmp_path: Path, cams: list[dict], sizes: list[list[int]] | None) -> Path:
    rec = {"tracking_timestamp_us": 1000, "CameraCalibrations": cams}
    if sizes is not None:
        rec["ImageSizes"] = sizes
    p = tmp_path / "online_calibration.jsonl"
    p.write_text(json.dumps(rec) + "\n", encoding="utf-8")
    return p


def test_pinhole_params_are_fx_fy_cx_cy_at_the_file_size(tmp_path: Path) -> None:
    cam = read_online_calibration(_write(tmp_path, [_camera()], [list(SIZE)]))[0].cameras["camera-rgb"]
    assert cam.model == "pinhole" and cam.size == SIZE
    np.testing.assert_array_equal(cam.params, [FX, FY, CX, CY])
    np.testing.assert_allclose(cam.principal_point, [CX, CY])
    np.testing.assert_allclose(cam.T_device_camera[:3, :3], so3_exp(np.array([0.1, -0.2, 0.05])), atol=1e-12)
    np.testing.assert_allclose(cam.T_device_camera[:3, 3], [0.05, 0.007, 0.013])


def test_rgb_camera_returns_a_matching_pinhole_unchanged(tmp_path: Path) -> None:
    rec = read_online_calibration(_write(tmp_path, [_camera()], [list(SIZE)]))[0]
    assert rgb_camera(rec) is rec.cameras["camera-rgb"]  # the default size 1408: no crop, no halving
    assert rgb_camera(rec, SIZE) is rec.cameras["camera-rgb"]


def test_pinhole_projection_is_the_plain_formula(tmp_path: Path) -> None:
    cam = rgb_camera(read_online_calibration(_write(tmp_path, [_camera()], [list(SIZE)]))[0])
    pts = np.array([[0.1, -0.05, 0.6], [0.0, 0.0, 1.0], [-0.3, 0.2, 0.5]])
    out = project(cam, pts)
    assert out.ok.all()
    np.testing.assert_allclose(out.uv, np.column_stack([FX * pts[:, 0] / pts[:, 2] + CX, FY * pts[:, 1] / pts[:, 2] + CY]))
    rays = unproject(cam, out.uv)
    np.testing.assert_allclose(rays, pts / np.linalg.norm(pts, axis=1, keepdims=True), atol=1e-12)


def test_pinhole_corners_are_in_view_only_the_image_bounds_decide(tmp_path: Path) -> None:
    """A 110 deg pinhole's corners are 64 deg off axis, beyond the fisheye's 1.0 rad limit."""
    f = 0.5 * SIZE[1] / np.tan(np.radians(55.0))
    p = _write(tmp_path, [_camera(params=[f, f, 703.5, 703.5])], [list(SIZE)])
    cam = rgb_camera(read_online_calibration(p)[0])
    corner = np.array([[-703.0 / f, -703.0 / f, 1.0]])
    assert np.degrees(np.arctan(np.hypot(*corner[0, :2]))) > 60.0
    assert project(cam, corner).ok.all()
    assert not project(cam, [[0.0, 0.0, -1.0]]).ok.any()  # behind the camera


def test_pinhole_matches_the_simulated_glasses_camera(tmp_path: Path) -> None:
    ref = pinhole_camera("camera-rgb", 1408, 1408, 110.0)
    p = _write(tmp_path, [_camera(params=ref.params.tolist())], [list(SIZE)])
    cam = rgb_camera(read_online_calibration(p)[0])
    pts = np.array([[0.2, 0.3, 0.7], [-0.5, 0.4, 0.6]])
    np.testing.assert_allclose(project(cam, pts).uv, project(ref, pts).uv)


def test_pinhole_without_image_sizes_is_an_error_not_a_2880_camera(tmp_path: Path) -> None:
    with pytest.raises(GazeFormatError, match="Pinhole camera needs 'ImageSizes'"):
        read_online_calibration(_write(tmp_path, [_camera()], None))


def test_pinhole_with_a_wrong_param_count_names_the_line(tmp_path: Path) -> None:
    with pytest.raises(GazeFormatError, match=r":1: camera 'camera-rgb': expected 4 Pinhole"):
        read_online_calibration(_write(tmp_path, [_camera(params=[FX, FY, CX])], [list(SIZE)]))


def test_pinhole_scales_to_images_of_the_same_aspect(tmp_path: Path) -> None:
    rec = read_online_calibration(_write(tmp_path, [_camera()], [list(SIZE)]))[0]
    half = rgb_camera(rec, (704, 704))
    assert half.size == (704, 704)
    np.testing.assert_allclose(half.params, [FX / 2, FY / 2, (CX + 0.5) / 2 - 0.5, (CY + 0.5) / 2 - 0.5])
    with pytest.raises(CalibrationError, match="another aspect"):
        rgb_camera(rec, (1408, 704))


def test_fisheye_and_pinhole_cameras_in_one_record(tmp_path: Path) -> None:
    fish = {"Label": "camera-slam-left", "Projection": {"Name": "FisheyeRadTanThinPrism", "Params": [240.0] + [320.0, 240.0] + [0.0] * 12},
            "T_Device_Camera": {"Translation": [0.0, 0.0, 0.0], "UnitQuaternion": [1.0, [0.0, 0.0, 0.0]]}}
    other = {"Label": "camera-et-left", "Projection": {"Name": "KannalaBrandtK3", "Params": [1.0] * 8},
             "T_Device_Camera": {"Translation": [0.0, 0.0, 0.0], "UnitQuaternion": [1.0, [0.0, 0.0, 0.0]]}}
    rec = read_online_calibration(_write(tmp_path, [fish, _camera(), other], [[640, 480], list(SIZE), [640, 480]]))[0]
    assert rec.cameras["camera-slam-left"].model == "fisheye624"
    assert rec.cameras["camera-rgb"].model == "pinhole"
    assert "camera-et-left" not in rec.cameras  # a model this runtime does not project with: skipped
