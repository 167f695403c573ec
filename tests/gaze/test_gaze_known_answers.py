"""The README's known answers on the real files, the 2880 trap, the ADT fork, re-expression."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from famhri_rt.gaze import (RowStatus, gaze_points, project, project_rows, read_eyegaze, read_online_calibration,
                            read_trajectory, reconstruct_window, rgb_camera, t_device_cpf)
from famhri_rt.gaze.cad import t_device_sensor_cad
from famhri_rt.gaze.se3 import inverse, transform_points

KNOWN = [  # tracking_timestamp_us, u, v, calibration record used (us)
    (149202622, 737.853, 1127.494, 149302610),
    (154902622, 934.400, 794.822, 154902610),
    (160502622, 799.050, 705.608, 160502610),
]


@pytest.fixture(scope="module")
def sample(gen1: Path):
    g = read_eyegaze(gen1 / "eye_gaze/generalized_eye_gaze.csv")
    return (g, gaze_points(g, default_depth_m=1.0),
            read_online_calibration(gen1 / "trajectory/online_calibration_v1_1_0.jsonl"),
            read_trajectory(gen1 / "trajectory/closed_loop_trajectory.csv"))


def test_readme_pixels_within_a_hundredth_of_a_pixel(sample) -> None:
    g, pts, recs, _ = sample
    out = project_rows(pts.t_us, pts.points_cpf, recs, t_device_cpf("DVT-S"))
    for t, u, v, rec_t in KNOWN:
        i = int(np.flatnonzero(g.t_us == t)[0])
        assert out.status[i] == RowStatus.OK
        assert abs(out.uv[i, 0] - u) < 0.01 and abs(out.uv[i, 1] - v) < 0.01
        assert recs[out.record_index[i]].t_us == rec_t
    assert np.all(out.status == RowStatus.OK)  # no head pose needed at the row's own time


def test_cad_extrinsics_and_frame_size_move_the_pixel(sample) -> None:
    g, pts, recs, _ = sample
    i = int(np.flatnonzero(g.t_us == KNOWN[1][0])[0])
    base = project_rows(pts.t_us[i:i + 1], pts.points_cpf[i:i + 1], recs, t_device_cpf("DVT-S")).uv[0]
    cad = project_rows(pts.t_us[i:i + 1], pts.points_cpf[i:i + 1], recs, t_device_cpf("DVT-S"),
                       T_device_camera=t_device_sensor_cad("camera-rgb", "DVT-S")).uv[0]
    large = project_rows(pts.t_us[i:i + 1], pts.points_cpf[i:i + 1], recs, t_device_cpf("DVT-L")).uv[0]
    assert 3.0 < np.linalg.norm(cad - base) < 40.0  # the README: about 10 px, 15-25 px near the edge
    assert 0.5 < np.linalg.norm(large - base) < 10.0


def test_the_2880_calibration_is_rescaled_not_mixed_up(gen1: Path, sample) -> None:
    g, pts, recs, _ = sample
    old = read_online_calibration(gen1 / "trajectory/online_calibration.jsonl")
    cam_old = old[0].cameras["camera-rgb"]
    assert cam_old.size == (2880, 2880)
    scaled = rgb_camera(old[0])
    # crop 32 px then halve, in the pixel-centre convention of the official tools
    assert scaled.params[0] == pytest.approx(cam_old.params[0] / 2)
    assert scaled.params[1] == pytest.approx((cam_old.params[1] - 32 + 0.5) * 0.5 - 0.5)
    a = project_rows(pts.t_us, pts.points_cpf, old, t_device_cpf("DVT-S")).uv
    b = project_rows(pts.t_us, pts.points_cpf, recs, t_device_cpf("DVT-S")).uv
    ok = np.all(np.isfinite(a) & np.isfinite(b), axis=1)
    assert ok.sum() > 100
    assert np.median(np.linalg.norm(a[ok] - b[ok], axis=1)) < 2.0  # two calibration versions, same image size
    # the trap: the unscaled 2880 model lands pixels about twice as far from the principal point
    p_cam = transform_points(inverse(cam_old.T_device_camera) @ t_device_cpf("DVT-S"), pts.points_cpf)
    raw = project(cam_old, p_cam).uv
    assert np.median(np.linalg.norm(raw[ok] - b[ok], axis=1)) > 300.0


def test_official_rescale_agrees(gen1: Path, pat: object) -> None:
    from projectaria_tools.core import mps

    old = read_online_calibration(gen1 / "trajectory/online_calibration.jsonl")
    theirs = mps.read_online_calibration(str(gen1 / "trajectory/online_calibration.jsonl"))[0].get_camera_calib("camera-rgb")
    ref = theirs.rescale(np.array([1408, 1408]), 0.5, np.array([32.0, 32.0]))
    assert np.allclose(rgb_camera(old[0]).params, ref.get_projection_params(), atol=1e-9)


def test_reference_time_equal_to_the_row_time_is_the_plain_projection(sample) -> None:
    g, pts, recs, traj = sample
    plain = project_rows(pts.t_us, pts.points_cpf, recs, t_device_cpf("DVT-S"))
    for t, *_ in KNOWN:
        i = int(np.flatnonzero(g.t_us == t)[0])
        re = project_rows(pts.t_us[i:i + 1], pts.points_cpf[i:i + 1], recs, t_device_cpf("DVT-S"),
                          trajectory=traj, reference_time_us=int(t))
        assert np.allclose(re.uv[0], plain.uv[i], atol=1e-6)


def test_reexpression_into_a_window_reference_frame(sample) -> None:
    g, pts, recs, traj = sample
    T_ref = 154902622
    out = project_rows(pts.t_us, pts.points_cpf, recs, t_device_cpf("DVT-S"), trajectory=traj, reference_time_us=T_ref)
    lo, hi = traj.time_range_us
    inside = (g.t_us >= lo) & (g.t_us <= hi)
    assert np.all(out.status[~inside] == RowStatus.NO_HEAD_POSE)
    assert np.all(np.isnan(out.uv[~inside]))
    assert np.all(recs[int(out.record_index[0])].t_us == 154902610)
    # the head turns through the sample: re-expressed rows differ from their own-time pixels
    plain = project_rows(pts.t_us, pts.points_cpf, recs, t_device_cpf("DVT-S"))
    both = (out.status == RowStatus.OK) & inside
    assert np.max(np.linalg.norm(out.uv[both] - plain.uv[both], axis=1)) > 50.0
    j = int(np.flatnonzero(g.t_us == T_ref)[0])
    assert np.allclose(out.uv[j], plain.uv[j], atol=1e-6)


def test_window_reconstruction_of_a_static_point_is_stable(sample) -> None:
    """A fixed world point, looked at from moving head poses, lands on one pixel in the reference frame."""
    _, _, recs, traj = sample
    cam = rgb_camera(recs[50])
    T_cpf = t_device_cpf("DVT-S")
    t_ref = int(traj.t_us[3000])
    times = traj.t_us[3000:3300:10]
    from famhri_rt.gaze import poses_at

    Tw = poses_at(traj, times).T_world_device
    T_ref = poses_at(traj, [t_ref]).T_world_device[0]
    world = transform_points(T_ref @ cam.T_device_camera, [0.05, -0.02, 0.7])  # 0.7 m ahead of the camera
    p_cpf = transform_points(inverse(Tw @ T_cpf), world)
    out = reconstruct_window(times, p_cpf, traj, t_ref, cam, T_cpf)
    assert np.all(out.status == RowStatus.OK)
    assert np.allclose(out.uv, out.uv[0], atol=1e-6)


def test_adt_frame0_gaze_lands_on_the_fork(aria: Path, pat: object) -> None:
    import csv

    import cv2

    from famhri_rt.gaze.vrs import read_device_calibration, read_images

    adt = aria / "adt_test"
    dc = read_device_calibration(adt / "video.vrs")
    assert dc.subtype == "DVT-L"
    cam = dc.cameras["camera-rgb"]  # calibrated extrinsics, 1408x1408
    g = read_eyegaze(adt / "eyegaze.csv")
    pts = gaze_points(g)  # row 0 has depth 0 -> 1.0 m
    uv = project(cam, transform_points(inverse(cam.T_device_camera) @ dc.T_device_cpf, pts.points_cpf[:1])).uv[0]
    assert np.allclose(uv, [1026.146, 713.529], atol=0.01)  # the official package's pixel
    seg = read_images(adt / "segmentations.vrs", "400-1", [0])[0].image
    names = {int(k): v for k, v in json.loads((adt / "instances.json").read_text()).items()}
    u, v = int(round(uv[0])), int(round(uv[1]))
    hit = names[int(seg[v, u])]
    assert hit["category"] == "fork" and hit["instance_name"] == "WoodenFork"
    t0 = None
    boxes = []
    with open(adt / "2d_bounding_box.csv") as f:
        for r in csv.DictReader(f):
            if r["stream_id"] != "214-1":
                continue
            t0 = int(r["timestamp[ns]"]) if t0 is None else t0
            if int(r["timestamp[ns]"]) == t0 and float(r["x_min[pixel]"]) <= uv[0] <= float(r["x_max[pixel]"]) \
                    and float(r["y_min[pixel]"]) <= uv[1] <= float(r["y_max[pixel]"]):
                boxes.append(names[int(r["object_uid"])]["category"])
    assert sorted(boxes) == ["bowl", "fork", "shelter", "table"]  # the conflict case: four boxes at once

    def boundary_distance(category: str) -> float:
        uid = next(k for k, n in names.items() if n["category"] == category and np.any(seg == k))
        mask = (seg == uid).astype(np.uint8)
        inside = bool(mask[v, u])
        return float(cv2.distanceTransform(mask if inside else 1 - mask, cv2.DIST_L2, 5)[v, u])

    assert 8.0 < boundary_distance("fork") < 13.0 and 8.0 < boundary_distance("bowl") < 13.0
