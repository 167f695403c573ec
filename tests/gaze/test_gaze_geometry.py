"""The geometry: CPF formula, CAD transforms, SE(3), vergence, FISHEYE624 and pinhole."""

from __future__ import annotations

import numpy as np
import pytest

from famhri_rt.gaze import CameraCalibration, RowStatus, gaze_point, pinhole_camera, project, unproject, vergence
from famhri_rt.gaze import se3
from famhri_rt.gaze.cad import t_device_cpf, t_device_sensor_cad
from famhri_rt.gaze.cpf import combined_yaw, gaze_direction, yaw_pitch
from famhri_rt.gaze.pinhole import params_from_fov

README_CPF_DVT_S = np.array([
    [-0.03186013725398906, -0.9986295320622571, -0.04152095070292611, 0.0049529584653817404],
    [0.7933534010715846, 1.7481547320841173e-09, -0.6087613497982192, -0.04914836817050788],
    [0.6079270619591686, -0.05233600761538676, 0.7922661356164198, -0.04918546136427321],
    [0, 0, 0, 1]])
README_CPF_DVT_L_T = [0.004993020020503572, -0.05146009007281111, -0.04994988069828615]

# An ADT (DVT-L) RGB calibration, 1408x1408, from adt_test/video.vrs.
ADT_RGB = np.array([610.941, 715.115, 716.715, 0.406036, -0.489948, 0.174565, 1.13298, -1.70164, 0.651156,
                    0.000621147, 1.9322e-05, -1.48553e-05, 0.000260123, -0.000658211, 3.7614e-05])


def rgb(**kw: object) -> CameraCalibration:
    return CameraCalibration(label="camera-rgb", model="fisheye624", params=ADT_RGB, width=1408, height=1408, **kw)


def test_formula_check_from_the_official_tests() -> None:
    p = gaze_point(-0.10291049, -0.28885189, 1.17952664)
    assert np.allclose(p, [-0.11620133, -0.33435595, 1.12516063], atol=1e-7)


def test_direction_is_normalized_tangents_and_inverts() -> None:
    d = gaze_direction([0.3, -0.2], [0.1, 0.5])
    assert np.allclose(np.linalg.norm(d, axis=1), 1.0)
    assert np.allclose(d[0] / d[0, 2], [np.tan(0.3), np.tan(0.1), 1.0])
    y, p = yaw_pitch(d)
    assert np.allclose(y, [0.3, -0.2]) and np.allclose(p, [0.1, 0.5])
    assert combined_yaw(0.2, 0.2) == pytest.approx(0.2)


def test_cad_cpf_matrices_match_the_readme() -> None:
    assert np.allclose(t_device_cpf("DVT-S"), README_CPF_DVT_S, atol=1e-12)
    L = t_device_cpf("DVT-L")
    assert np.allclose(L[:3, :3], README_CPF_DVT_S[:3, :3], atol=1e-12)
    assert np.allclose(L[:3, 3], README_CPF_DVT_L_T, atol=1e-12)
    rgb_cad = t_device_sensor_cad("camera-rgb", "DVT-L")  # the official DVT-L CAD pose of the RGB camera
    assert np.allclose(rgb_cad[:3, 3], [-0.00454122, -0.01261083, -0.00533096], atol=1e-8)


def test_se3_exp_log_round_trip_and_interpolation_endpoints() -> None:
    rng = np.random.default_rng(0)
    xi = np.concatenate([rng.normal(size=(50, 3)), rng.uniform(-3.0, 3.0, size=(50, 3))], 1)
    xi[:5, 3:] *= 1e-9  # tiny rotations take the Taylor branch
    T = se3.se3_exp(xi)
    assert np.allclose(se3.se3_exp(se3.se3_log(T)), T, atol=1e-9)
    assert np.allclose(se3.inverse(T) @ T, np.eye(4), atol=1e-12)
    A, B = T[:-1], T[1:]
    assert np.allclose(se3.interpolate(A, B, np.zeros(49)), A, atol=1e-9)
    assert np.allclose(se3.interpolate(A, B, np.ones(49)), B, atol=1e-9)
    # half way twice = once all the way, on the geodesic
    H = se3.interpolate(A, B, np.full(49, 0.5))
    assert np.allclose(se3.interpolate(A, H, np.full(49, 2.0)), B, atol=1e-8)


def test_quaternion_conversion_round_trips_near_pi() -> None:
    w = np.array([[np.pi - 1e-7, 0, 0], [0, 0, np.pi], [1.0, 2.0, -0.5]])
    R = se3.so3_exp(w)
    assert np.allclose(se3.quat_to_rot(se3.rot_to_quat(R)), R, atol=1e-12)
    assert np.allclose(se3.so3_exp(se3.so3_log(R)), R, atol=1e-9)


def test_vergence_of_two_rays_meeting_straight_ahead() -> None:
    # eyes 64 mm apart looking at (0, 0, 0.5): each yaw is atan(0.032 / 0.5) inward
    a = np.arctan2(0.032, 0.5)
    v = vergence([[0.032, 0, 0]], [-a], [0.0], [[-0.032, 0, 0]], [a], [0.0])
    assert v.valid[0] and np.allclose(v.point[0], [0, 0, 0.5], atol=1e-12) and v.depth_m[0] == pytest.approx(0.5)
    parallel = vergence([[0.032, 0, 0]], [0.0], [0.0], [[-0.032, 0, 0]], [0.0], [0.0])
    diverging = vergence([[0.032, 0, 0]], [0.1], [0.0], [[-0.032, 0, 0]], [-0.1], [0.0])
    assert not parallel.valid[0] and not diverging.valid[0] and np.isnan(diverging.depth_m[0])


def test_fisheye_unproject_inverts_project() -> None:
    rng = np.random.default_rng(1)
    dirs = gaze_direction(rng.uniform(-0.7, 0.7, 200), rng.uniform(-0.7, 0.7, 200))
    proj = project(rgb(), dirs * rng.uniform(0.3, 3.0, (200, 1)))
    ok = proj.ok
    assert ok.sum() > 150
    rays = unproject(rgb(), proj.uv[ok])
    assert np.allclose(rays, dirs[ok], atol=1e-9)
    assert np.allclose(unproject(rgb(), [ADT_RGB[1:3]])[0], [0, 0, 1])


def test_fisheye_projection_matches_the_official_model(pat: object) -> None:
    from projectaria_tools.core import calibration, sophus

    rng = np.random.default_rng(2)
    pts = np.column_stack([rng.uniform(-1.5, 1.5, 400), rng.uniform(-1.5, 1.5, 400), rng.uniform(-0.3, 1.5, 400)])
    cam = calibration.CameraCalibration("camera-rgb", calibration.CameraModelType.FISHEYE624, ADT_RGB,
                                        sophus.SE3.from_matrix(np.eye(4)), 1408, 1408, None, 1.0, "")
    ours = project(rgb(), pts)
    n_ok = 0
    for p, uv, st in zip(pts, ours.uv, ours.status):
        ref = cam.project(p)
        assert (ref is None) == (st != RowStatus.OK)
        if ref is not None:
            n_ok += 1
            assert np.allclose(uv, ref, atol=1e-8)
            assert np.allclose(unproject(rgb(), [uv])[0] * np.linalg.norm(p), p, atol=1e-7)
    assert n_ok > 100


def test_validity_rules_cone_image_and_radius() -> None:
    cam = rgb()
    behind = project(cam, [[0.0, 0.0, -1.0]])
    off_axis = project(cam, [[np.tan(1.01), 0.0, 1.0], [np.tan(0.99) * np.cos(0.785), np.tan(0.99) * np.sin(0.785), 1.0]])
    assert behind.status[0] == RowStatus.OUTSIDE_FIELD_OF_VIEW
    assert off_axis.status[0] == RowStatus.OUTSIDE_FIELD_OF_VIEW and off_axis.status[1] == RowStatus.OK
    small = CameraCalibration(label="c", model="fisheye624", params=ADT_RGB, width=900, height=900)
    corner = project(small, [[np.tan(0.9), 0.0, 1.0]])
    assert corner.status[0] == RowStatus.OUTSIDE_IMAGE and np.all(np.isnan(corner.uv))
    circle = project(rgb(valid_radius_px=100.0), [[0.3, 0.0, 1.0], [0.05, 0.0, 1.0]])
    assert list(circle.status) == [RowStatus.OUTSIDE_VALID_RADIUS, RowStatus.OK]


def test_pixel_range_bounds_are_inclusive_at_half_pixel() -> None:
    cam = CameraCalibration(label="pin", model="pinhole", params=np.array([100.0, 100.0, 49.5, 49.5]), width=100, height=100)
    edge = project(cam, [[-0.5, 0.0, 1.0], [0.505, 0.0, 1.0], [0.499, 0.0, 1.0]])  # u = -0.5, 100.0, 99.4
    assert list(edge.status) == [RowStatus.OK, RowStatus.OUTSIDE_IMAGE, RowStatus.OK]


def test_pinhole_for_the_simulated_glasses() -> None:
    params = params_from_fov(1408, 1408, 90.0)
    assert params[0] == pytest.approx(704.0) and params[2] == pytest.approx(703.5)
    cam = pinhole_camera("sim", 1408, 1408, 90.0)
    assert np.allclose(cam.params, params)
    proj = project(cam, [[0.1, -0.2, 1.0], [0.0, 0.0, 1.0]])
    assert np.allclose(proj.uv, [[703.5 + 70.4, 703.5 - 140.8], [703.5, 703.5]])
    assert np.allclose(unproject(cam, proj.uv[:1])[0], np.array([0.1, -0.2, 1.0]) / np.linalg.norm([0.1, -0.2, 1.0]))
    corner = project(cam, [[1.0, 1.0, 1.0], [1.1, 0.0, 1.0]])  # 54.7 degrees off axis but in the image; then outside
    assert list(corner.status) == [RowStatus.OK, RowStatus.OUTSIDE_IMAGE]
