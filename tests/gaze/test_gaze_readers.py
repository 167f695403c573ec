"""Every shared Aria file reads, with the values the files and the official package give."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from famhri_rt.gaze import (GazeSchema, RowStatus, poses_at, read_aea_speech, read_eyegaze,
                            read_online_calibration, read_trajectory, read_words, rgb_camera)
from famhri_rt.gaze.status import DepthSource
from famhri_rt.gaze.gaze_points import gaze_points

EYEGAZE_FILES = {
    "mps_sample_gen1/eye_gaze/eyegaze.csv": (GazeSchema.SINGLE, 123),
    "mps_sample_gen1/eye_gaze/generalized_eye_gaze.csv": (GazeSchema.SINGLE, 123),
    "mps_sample_gen1/eye_gaze_vergence/generalized_gaze.csv": (GazeSchema.GEN1_VERGENCE, 123),
    "mps_sample_gen2/eye_gaze/general_eye_gaze.csv": (GazeSchema.GEN2, 5),
    "mps_sample_gen2/eye_gaze/personalized_eye_gaze.csv": (GazeSchema.GEN2, 5),
    "adt_test/eyegaze.csv": (GazeSchema.SINGLE, 6),
    "adt_test/mps/eye_gaze/general_eye_gaze.csv": (GazeSchema.SINGLE, 6),
    "aea_test/mps/eye_gaze/general_eye_gaze.csv": (GazeSchema.SINGLE, 4),
}


@pytest.mark.parametrize("name", sorted(EYEGAZE_FILES))
def test_every_eyegaze_file_reads(aria: Path, name: str) -> None:
    schema, rows = EYEGAZE_FILES[name]
    g = read_eyegaze(aria / name)
    assert g.schema is schema and len(g) == rows
    assert np.all(np.diff(g.t_us) > 0)
    assert np.all(np.isfinite(g.yaw)) and np.all(np.abs(g.pitch) < 1.0)
    p = gaze_points(g)
    assert np.all(p.valid)
    assert np.allclose(np.linalg.norm(p.points_cpf, axis=1), p.depth_m)


def test_legacy_and_generalized_gen1_agree(gen1: Path) -> None:
    a = read_eyegaze(gen1 / "eye_gaze/eyegaze.csv")
    b = read_eyegaze(gen1 / "eye_gaze/generalized_eye_gaze.csv")
    assert np.array_equal(a.t_us, b.t_us)
    assert np.allclose(a.yaw, b.yaw, atol=1e-9) and np.allclose(a.pitch, b.pitch, atol=1e-9)
    assert a.session_uid is None and b.session_uid is not None and len(set(b.session_uid)) == 1
    assert np.all(np.isnan(a.depth_m))  # depth_m column present but empty: "not available"


def test_missing_and_zero_depth_use_the_default_and_say_so(aria: Path) -> None:
    g = read_eyegaze(aria / "adt_test/eyegaze.csv")  # first row depth_m = 0, others filled
    p = gaze_points(g, default_depth_m=0.8)
    assert p.depth_source[0] == DepthSource.DEFAULT and p.depth_m[0] == 0.8
    assert np.all(p.depth_source[1:] == DepthSource.FILE)
    assert p.depth_m[1] == pytest.approx(0.511755)


def test_gen1_vergence_file_keeps_its_depth_and_combines_the_eyes(gen1: Path) -> None:
    g = read_eyegaze(gen1 / "eye_gaze_vergence/generalized_gaze.csv")
    assert g.depth_m[0] == pytest.approx(1.598123690675182)
    expected = np.arctan(0.5 * (np.tan(0.801510214805603) + np.tan(0.7736955881118774)))
    assert g.yaw[0] == pytest.approx(expected, abs=1e-12)
    assert np.allclose(g.left_origin[:, 0], 0.0315) and np.allclose(g.right_origin[:, 0], -0.0315)


def test_gen2_depth_comes_from_vergence(aria: Path) -> None:
    g = read_eyegaze(aria / "mps_sample_gen2/eye_gaze/general_eye_gaze.csv")
    p = gaze_points(g)
    assert np.all(p.depth_source == DepthSource.VERGENCE)
    assert p.depth_m[0] == pytest.approx(0.587, abs=5e-4)
    assert p.depth_m[0] == pytest.approx(0.5871620178, abs=1e-6)  # the official reader's value


def test_eyegaze_matches_the_official_reader(aria: Path, pat: object) -> None:
    from projectaria_tools.core import mps

    for name in EYEGAZE_FILES:
        ours = read_eyegaze(aria / name)
        theirs = mps.read_eyegaze(str(aria / name))
        assert len(theirs) == len(ours), name
        yaw = np.array([e.yaw for e in theirs])
        depth = np.array([e.depth for e in theirs])
        assert np.allclose(ours.yaw, yaw, atol=2e-6), name  # theirs is float32
        if ours.schema is GazeSchema.GEN2:
            assert np.allclose(gaze_points(ours).depth_m, depth, atol=2e-6), name


@pytest.mark.parametrize("name", ["mps_sample_gen1/trajectory/closed_loop_trajectory.csv", "adt_test/aria_trajectory.csv"])
def test_trajectories_read(aria: Path, name: str) -> None:
    traj = read_trajectory(aria / name)
    assert len(traj) > 5
    R = traj.T_world_device[:, :3, :3]
    assert np.allclose(R @ np.swapaxes(R, 1, 2), np.eye(3), atol=1e-9)


def test_trajectory_matches_the_official_reader_and_interpolates_between_samples(gen1: Path, pat: object) -> None:
    from projectaria_tools.core import mps, sophus

    path = gen1 / "trajectory/closed_loop_trajectory.csv"
    traj = read_trajectory(path)
    theirs = mps.read_closed_loop_trajectory(str(path))
    assert len(theirs) == len(traj) == 11517
    for i in (0, 5000, len(traj) - 1):
        assert np.allclose(theirs[i].transform_world_device.to_matrix(), traj.T_world_device[i], atol=1e-8)
    i = 4000
    t0, t1 = traj.t_us[i], traj.t_us[i + 1]
    t = t0 + (t1 - t0) // 3
    alpha = (t - t0) / (t1 - t0)
    ref = sophus.interpolate(theirs[i].transform_world_device, theirs[i + 1].transform_world_device, alpha)
    assert np.allclose(poses_at(traj, [t]).T_world_device[0], ref.to_matrix(), atol=1e-9)


def test_rows_outside_the_trajectory_are_reported_not_crashed(gen1: Path) -> None:
    traj = read_trajectory(gen1 / "trajectory/closed_loop_trajectory.csv")
    g = read_eyegaze(gen1 / "eye_gaze/generalized_eye_gaze.csv")
    q = poses_at(traj, g.t_us)
    lo, hi = traj.time_range_us
    assert np.array_equal(q.valid, (g.t_us >= lo) & (g.t_us <= hi))
    assert 0 < np.sum(~q.valid) < len(g)  # the MPS sample has gaze before and after the SLAM poses
    assert np.all(np.isnan(q.T_world_device[~q.valid]))
    assert RowStatus.NO_HEAD_POSE != RowStatus.OK


def test_online_calibrations_read_with_their_true_rgb_size(gen1: Path) -> None:
    new = read_online_calibration(gen1 / "trajectory/online_calibration_v1_1_0.jsonl")
    old = read_online_calibration(gen1 / "trajectory/online_calibration.jsonl")
    assert (len(new), len(old)) == (115, 122)
    assert new[0].cameras["camera-rgb"].size == (1408, 1408) and new[0].cameras["camera-rgb"].params[0] == pytest.approx(609.0993, abs=1e-3)
    assert old[0].cameras["camera-rgb"].size == (2880, 2880) and old[0].cameras["camera-rgb"].params[0] == pytest.approx(1220.0194, abs=1e-3)
    assert set(new[0].cameras) == {"camera-slam-left", "camera-slam-right", "camera-rgb"}
    assert rgb_camera(old[0]).size == (1408, 1408)


def test_the_aea_speech_file_reads(aria: Path) -> None:
    words = read_aea_speech(aria / "aea_test/speech.csv")
    assert len(words) == 13
    assert [w.text for w in words[1:7]] == ["what", "is", "there", "like", "looking", "at"]
    assert words[6].raw == "at?" and words[10].text == "masters"
    assert words[1].start_s == pytest.approx(128.657) and words[1].end_s == pytest.approx(129.657)
    assert words[0].confidence == pytest.approx(0.02034984529018402)
    assert read_words(aria / "aea_test/speech.csv") == words


VRS_FILES = ["adt_test/video.vrs", "aea_test/recording.vrs"]


@pytest.mark.parametrize("name", VRS_FILES)
def test_vrs_device_calibration_and_rgb_frames(aria: Path, pat: object, name: str) -> None:
    from famhri_rt.gaze.vrs import read_device_calibration, read_images

    dc = read_device_calibration(aria / name)
    assert dc.subtype in ("DVT-S", "DVT-L") and dc.generation == "Gen1"
    rgb = dc.cameras["camera-rgb"]
    assert rgb.size == (1408, 1408) and rgb.max_angle_rad == 1.0 and rgb.valid_radius_px == pytest.approx(707.5)
    from famhri_rt.gaze.cad import t_device_cpf, t_device_sensor_cad

    assert np.allclose(dc.T_device_cpf, t_device_cpf(dc.subtype), atol=1e-9)  # Gen1 CPF is the CAD one
    assert np.allclose(dc.cad_T_device_camera["camera-rgb"], t_device_sensor_cad("camera-rgb", dc.subtype), atol=1e-9)
    frames = read_images(aria / name, "camera-rgb")
    assert len(frames) in (3, 8)
    assert frames[0].image.shape == (1408, 1408, 3) and frames[0].image.dtype == np.uint8
    assert all(b.t_ns > a.t_ns for a, b in zip(frames, frames[1:]))


@pytest.mark.parametrize("name,stream,dtype", [("adt_test/segmentations.vrs", "400-1", np.uint64),
                                               ("adt_test/depth_images.vrs", "345-1", None)])
def test_adt_ground_truth_image_streams(aria: Path, pat: object, name: str, stream: str, dtype: object) -> None:
    from famhri_rt.gaze.vrs import read_images

    frames = read_images(aria / name, stream)
    assert len(frames) == 2 and frames[0].image.shape[:2] == (1408, 1408)
    if dtype is not None:
        assert frames[0].image.dtype == dtype
