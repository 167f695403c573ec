"""``famhri gaze project`` end to end on the real MPS sample."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from famhri_rt.cli import main


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["gaze", "project", *map(str, args)])
    out = capsys.readouterr()
    return code, out.out, out.err


def rows(out: str) -> dict[int, tuple[str, str]]:
    lines = out.strip().splitlines()
    assert lines[0] == "tracking_timestamp_us,u,v"
    return {int(t): (u, v) for t, u, v in (ln.split(",") for ln in lines[1:])}


def test_projects_every_row_at_its_own_time(gen1: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "--eyegaze", gen1 / "eye_gaze/generalized_eye_gaze.csv",
                         "--calibration", gen1 / "trajectory/online_calibration_v1_1_0.jsonl")
    assert code == 0
    r = rows(out)
    assert len(r) == 123
    u, v = r[154902622]
    assert len(u.split(".")[1]) >= 4 and abs(float(u) - 934.400) < 0.01 and abs(float(v) - 794.822) < 0.01
    assert "123 of 123 rows had no depth: used 1.0 m" in err


def test_reference_time_with_trajectory_reports_rows_without_pose(gen1: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "--eyegaze", gen1 / "eye_gaze/eyegaze.csv",
                         "--calibration", gen1 / "trajectory/online_calibration_v1_1_0.jsonl",
                         "--trajectory", gen1 / "trajectory/closed_loop_trajectory.csv",
                         "--reference-time-us", "154902622", "--depth", "0.7")
    assert code == 0
    r = rows(out)
    assert r[148502622] == ("", "") and r[160702622] == ("", "")
    assert "eyegaze.csv:2: t=148502622 us: no head pose" in err
    assert r[154902622][0] != ""
    empty = [t for t, uv in r.items() if uv == ("", "")]
    assert len(empty) == err.count(" us: ")


def test_reference_time_needs_trajectory_and_a_pose(gen1: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "--eyegaze", gen1 / "eye_gaze/eyegaze.csv",
                       "--calibration", gen1 / "trajectory/online_calibration_v1_1_0.jsonl", "--reference-time-us", "5")
    assert code == 2 and "--reference-time-us needs --trajectory" in err and "usage:" in err
    code, _, err = run(capsys, "--eyegaze", gen1 / "eye_gaze/eyegaze.csv",
                       "--calibration", gen1 / "trajectory/online_calibration_v1_1_0.jsonl",
                       "--trajectory", gen1 / "trajectory/closed_loop_trajectory.csv", "--reference-time-us", "5")
    assert code == 2 and "has no head pose" in err


def test_malformed_input_is_exit_2_with_file_and_line(tmp_path: Path, gen1: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "gaze.csv"
    bad.write_text("tracking_timestamp_us,yaw_rads_cpf,pitch_rads_cpf\n1,0.1,0.2\n2,x,0.2\n")
    code, out, err = run(capsys, "--eyegaze", bad, "--calibration", gen1 / "trajectory/online_calibration_v1_1_0.jsonl")
    assert code == 2 and out == "" and f"{bad}:3:" in err


def test_old_calibration_and_gen2_need_nothing_else_or_say_so(gen1: Path, aria: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "--eyegaze", gen1 / "eye_gaze/eyegaze.csv",
                       "--calibration", gen1 / "trajectory/online_calibration.jsonl")
    assert code == 0 and abs(float(rows(out)[154902622][0]) - 934.4) < 2.0  # 2880 record rescaled to 1408
    code, _, err = run(capsys, "--eyegaze", aria / "mps_sample_gen2/eye_gaze/general_eye_gaze.csv",
                       "--calibration", gen1 / "trajectory/online_calibration_v1_1_0.jsonl")
    assert code == 2 and "--vrs" in err


def test_console_entry_point(gen1: Path) -> None:
    proc = subprocess.run([sys.executable, "-m", "famhri_rt.cli", "gaze", "project",
                           "--eyegaze", str(gen1 / "eye_gaze/generalized_eye_gaze.csv"),
                           "--calibration", str(gen1 / "trajectory/online_calibration_v1_1_0.jsonl"),
                           "--extrinsics", "cad"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0
    r = rows(proc.stdout)
    u, v = (float(x) for x in r[154902622])
    assert 3.0 < ((u - 934.400) ** 2 + (v - 794.822) ** 2) ** 0.5 < 40.0  # CAD extrinsics: a different pixel
