"""Malformed files raise one clear error naming the file and line; per-row problems never raise."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from famhri_rt.gaze import (GazeFormatError, RowStatus, gaze_points, project_rows, read_eyegaze,
                            read_online_calibration, read_trajectory, t_device_cpf)

HEADER = "tracking_timestamp_us,yaw_rads_cpf,pitch_rads_cpf,depth_m\n"


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize("body,line,words", [
    ("100,0.1,0.2,\n200,abc,0.2,\n", 3, "not a number"),
    ("100,0.1,0.2,\n200,0.1\n", 3, "expected 4 fields"),
    ("100,0.1,0.2,\n200,,0.2,1.0\n", 3, "'yaw_rads_cpf' is empty"),
    ("100,0.1,0.2,-1\n", 2, "negative"),
    ("1e2x,0.1,0.2,\n", 2, "tracking_timestamp_us"),
])
def test_eyegaze_errors_name_file_and_line(tmp_path: Path, body: str, line: int, words: str) -> None:
    p = write(tmp_path, "gaze.csv", HEADER + body)
    with pytest.raises(GazeFormatError) as err:
        read_eyegaze(p)
    assert err.value.line == line and words in str(err.value)
    assert str(err.value).startswith(f"{p}:{line}: ")


def test_not_an_eyegaze_file_and_empty_file(tmp_path: Path) -> None:
    with pytest.raises(GazeFormatError, match="not an MPS eye-gaze file"):
        read_eyegaze(write(tmp_path, "a.csv", "tracking_timestamp_us,foo\n1,2\n"))
    with pytest.raises(GazeFormatError, match="empty file"):
        read_eyegaze(write(tmp_path, "b.csv", "\n"))
    with pytest.raises(GazeFormatError, match="cannot read"):
        read_eyegaze(tmp_path / "missing.csv")


def test_trajectory_errors(tmp_path: Path) -> None:
    head = "tracking_timestamp_us,tx_world_device,ty_world_device,tz_world_device,qx_world_device,qy_world_device,qz_world_device,qw_world_device\n"
    with pytest.raises(GazeFormatError) as err:
        read_trajectory(write(tmp_path, "t.csv", head + "10,0,0,0,0,0,0,1\n5,0,0,0,0,0,0,1\n"))
    assert err.value.line == 3 and "increase" in err.value.message
    with pytest.raises(GazeFormatError) as err:
        read_trajectory(write(tmp_path, "q.csv", head + "10,0,0,0,0,0,0,2\n"))
    assert err.value.line == 2 and "quaternion" in err.value.message
    with pytest.raises(GazeFormatError, match="missing column"):
        read_trajectory(write(tmp_path, "m.csv", "tracking_timestamp_us,tx_world_device\n1,2\n"))


def test_online_calibration_errors_name_the_line(tmp_path: Path) -> None:
    good = '{"tracking_timestamp_us": 5, "CameraCalibrations": []}'
    with pytest.raises(GazeFormatError) as err:
        read_online_calibration(write(tmp_path, "c.jsonl", good + "\n{not json\n"))
    assert err.value.line == 2 and "JSON" in err.value.message
    bad_cam = '{"tracking_timestamp_us": 5, "CameraCalibrations": [{"Label": "camera-rgb", "Projection": {"Name": "FisheyeRadTanThinPrism", "Params": [1, 2]}, "T_Device_Camera": {"Translation": [0, 0, 0], "UnitQuaternion": [1, [0, 0, 0]]}}]}'
    with pytest.raises(GazeFormatError) as err:
        read_online_calibration(write(tmp_path, "d.jsonl", good + "\n\n" + bad_cam + "\n"))
    assert err.value.line == 3 and "camera-rgb" in err.value.message
    with pytest.raises(GazeFormatError, match="tracking_timestamp_us"):
        read_online_calibration(write(tmp_path, "e.jsonl", '{"CameraCalibrations": []}\n'))


def test_unprojectable_rows_are_reported_per_row(gen1: Path, tmp_path: Path) -> None:
    recs = read_online_calibration(gen1 / "trajectory/online_calibration_v1_1_0.jsonl")
    # forward, far off axis (yaw 1.2 rad), and straight ahead
    p = write(tmp_path, "g.csv", HEADER + "149302610,0.0,0.0,\n149302611,1.2,0.0,0.5\n149302612,0.0,-0.1,0\n")
    g = read_eyegaze(p)
    pts = gaze_points(g)
    out = project_rows(pts.t_us, pts.points_cpf, recs, t_device_cpf("DVT-S"))
    assert out.status[0] == RowStatus.OK and out.status[2] == RowStatus.OK
    assert out.status[1] in (RowStatus.OUTSIDE_FIELD_OF_VIEW, RowStatus.OUTSIDE_IMAGE)
    assert np.all(np.isnan(out.uv[1])) and np.all(np.isfinite(out.uv[[0, 2]]))
