"""Inputs the fuzzer found, each once a traceback or a hang, now an answer or a clear error naming where."""

from __future__ import annotations

import io
import json

import pytest

from famhri_rt.dsl import json_limits
from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.lint import main as lint_main
from famhri_rt.dsl.scene_io import SceneError, load_scene_text
from famhri_rt.gaze.errors import GazeFormatError
from famhri_rt.gaze.online_calibration import read_online_calibration
from famhri_rt.gaze.trajectory import read_trajectory
from famhri_rt.gaze.words import read_words
from famhri_rt.agents.command_input import MAX_WORDS, CommandInputError, read_command_line
from famhri_rt.fuzz import corpus

DEEP = "[" * 5000 + "]" * 5000


def test_json_limits_depth_100_reads_and_101_says_where() -> None:
    assert json_limits.loads("[" * 100 + "]" * 100)  # 100 levels: read
    with pytest.raises(json.JSONDecodeError) as exc:
        json_limits.loads('{"a":' * 101 + "1" + "}" * 101)
    assert "nested deeper than 100 levels" in exc.value.msg and exc.value.pos == 500 and exc.value.colno == 501


def test_json_limits_huge_integers_are_infinite_like_1e999() -> None:
    assert json_limits.loads("[" + "9" * 5000 + ", -" + "9" * 5000 + ", 12]") == [float("inf"), float("-inf"), 12]


def test_lint_on_an_array_5000_deep_is_fam001_with_line_and_column(tmp_path, capsys) -> None:
    f = tmp_path / "deep.json"
    f.write_text(DEEP)
    assert lint_main([str(f), "--format", "json"]) == 1
    row = json.loads(capsys.readouterr().out.splitlines()[0])
    assert row["code"] == "FAM001" and "nested deeper than 100" in row["message"] and (row["line"], row["column"]) == (1, 101)


@pytest.mark.parametrize("text", [DEEP, "see " + DEEP, "```json\n" + DEEP + "\n```", '{"steps": [' + "[" * 3000])
def test_deep_plans_anywhere_in_the_text_are_one_diagnostic(text: str) -> None:
    result = analyse(text)
    assert [d.code for d in result.diagnostics] == ["FAM001"]


def test_an_integer_of_5000_digits_is_not_finite() -> None:
    result = analyse('[{"action": "rotate", "degrees": ' + "9" * 5000 + "}]")
    assert [d.code for d in result.diagnostics] == ["FAM307"] and result.diagnostics[0].pointer == "/0/degrees"


def test_a_megabyte_action_name_is_unknown_without_a_guess() -> None:
    d = analyse('[{"action": "' + "move" * 250_000 + '"}]').diagnostics[0]
    assert d.code == "FAM006" and not d.hint.startswith("did you mean")


def test_scene_too_deep_is_a_scene_error() -> None:
    with pytest.raises(SceneError, match=r"scene.json:1:101: invalid JSON: nested deeper"):
        load_scene_text(DEEP, "scene.json")


def test_words_files_that_are_not_utf8_name_the_file(tmp_path) -> None:
    for name in ("words.csv", "words.json"):
        f = tmp_path / name
        f.write_bytes(b"word,start,end\nput,0.1,0.3\n\xff\xfe\n")
        with pytest.raises(GazeFormatError, match="not a UTF-8 text file"):
            read_words(f)


def test_whisper_json_too_deep_or_with_huge_times(tmp_path) -> None:
    f = tmp_path / "w.json"
    f.write_text(DEEP)
    with pytest.raises(GazeFormatError, match="nested deeper"):
        read_words(f)
    f.write_text('[{"words": [{"word": "a", "start": ' + "9" * 400 + ', "end": 1}]}]')
    with pytest.raises(GazeFormatError, match="segment 0, word 0"):
        read_words(f)


def test_timestamps_beyond_int64_name_the_line(tmp_path) -> None:
    f = tmp_path / "closed_loop_trajectory.csv"
    lines = corpus.TRAJECTORY.splitlines()
    lines[2] = lines[2].replace("2000", "99999999999999999999", 1)
    f.write_text("\n".join(lines))
    with pytest.raises(GazeFormatError, match=r":3: column 'tracking_timestamp_us': .* outside the 64-bit integer range"):
        read_trajectory(f)


def test_calibration_with_a_zero_quaternion_or_a_huge_param(tmp_path) -> None:
    f = tmp_path / "online_calibration.jsonl"
    f.write_text(corpus.CALIBRATION.replace("[0.94, [0.33, 0.01, 0.02]]", "[0, [0, 0, 0]]"))
    with pytest.raises(GazeFormatError, match=r":1: camera 'camera-rgb': T_Device_Camera needs"):
        read_online_calibration(f)
    f.write_text(corpus.CALIBRATION.replace("1220.0", "9" * 400))
    with pytest.raises(GazeFormatError, match=r":1: camera 'camera-rgb': malformed calibration"):
        read_online_calibration(f)
    f.write_bytes(b"\xff" + corpus.CALIBRATION.encode())
    with pytest.raises(GazeFormatError, match="not a UTF-8 text file"):
        read_online_calibration(f)


def test_calibration_with_an_image_side_of_400_digits_names_the_camera(tmp_path) -> None:
    """Once an OverflowError in ``rgb_camera``'s scale arithmetic (issue 12's 10^5-input run)."""
    f = tmp_path / "online_calibration.jsonl"
    f.write_text(corpus.CALIBRATION.replace('"ImageSizes": [[1408, 1408]', '"ImageSizes": [[1408, ' + "9" * 400 + "]"))
    with pytest.raises(GazeFormatError, match=r":2: camera 'camera-rgb': image size 1408x999999\.\.\.\(400 digits\) "
                                              r"must be positive and at most 100000 px a side"):
        read_online_calibration(f)


@pytest.mark.parametrize(("raw", "message"), [
    (b"\xff{}", "line 4: not UTF-8 text"),
    (DEEP.encode(), "line 4: invalid JSON: nested deeper than 100 levels"),
    (b'{"words": [{"word": "a", "start": NaN, "end": 1}]}', "line 4: words[0].start: expected a finite number"),
    (b'{"words": [{"word": "a", "start": 2, "end": 1}]}', "line 4: words[0]: ends (1 s) before it starts (2 s)"),
    (b'{"words": [{"word": "a", "start": ' + b"9" * 5000 + b', "end": 1}]}', "line 4: words[0].start: expected a finite"),
    (b'{"words": [3]}', "line 4: words[0]: expected {word, start, end}"),
    (b'{"words": []}', "line 4: words: the command has no words"),
    (json.dumps({"text": "go " * (MAX_WORDS + 1)}).encode(), f"line 4: text: {MAX_WORDS + 1} words; at most {MAX_WORDS}"),
])
def test_command_lines_that_cannot_be_read(raw: bytes, message: str) -> None:
    with pytest.raises(CommandInputError) as exc:
        read_command_line(raw, 4)
    assert str(exc.value).startswith(message)


def test_fuse_case_label_nan_is_an_error_naming_case_not_an_internal_error() -> None:
    """Once "internal error: Out of range float values are not JSON compliant" (issue 12's 10^5-input run)."""
    from famhri_rt.commands.fuse import fuse_line
    from famhri_rt.fusion import DEFAULT_METHOD, FusionParams

    row = fuse_line('{"gaze": [], "objects": [], "case": NaN}', 2, DEFAULT_METHOD, FusionParams())
    assert row["decision"] == "error" and row["where"] == "case" and "internal" not in row["error"]
    assert row["error"].startswith("line 2: case: expected a finite number")


def test_fuse_line_too_deep_is_an_error_line() -> None:
    import argparse

    from famhri_rt.commands.fuse import run
    from famhri_rt.fusion import DEFAULT_METHOD

    out = io.StringIO()
    args = argparse.Namespace(method=DEFAULT_METHOD, px_per_cm=None, select_px=None, select_cm=5.0)
    code = run(args, stdin=io.BytesIO(DEEP.encode() + b"\n" + corpus.FUSE_CASES[0].encode() + b"\n"), stdout=out)
    rows = [json.loads(x) for x in out.getvalue().splitlines()]
    assert code == 1 and rows[0]["decision"] == "error" and "nested deeper" in rows[0]["error"]
    assert rows[1]["decision"] != "error"


def test_a_lone_surrogate_key_prints_as_utf8() -> None:
    from famhri_rt.dsl.render import to_text

    result = analyse('[{"action": "open_gripper", "\\udfff": 1}]')
    text = to_text(result.diagnostics, "plan.json")
    assert "\\udfff" in text and text.encode("utf-8")


def test_lone_surrogates_in_words_are_refused_where_they_are(tmp_path) -> None:
    with pytest.raises(CommandInputError, match=r"line 2: words\[0\].word: not valid Unicode"):
        read_command_line(b'{"words": [{"word": "\\ud800", "start": 0.1, "end": 0.2}]}', 2)
    with pytest.raises(CommandInputError, match=r"line 2: text: not valid Unicode"):
        read_command_line(b'{"text": "pick \\udfff up"}', 2)
    f = tmp_path / "w.json"
    f.write_text('[{"words": [{"word": "\\ud800", "start": 0.1, "end": 0.2}]}]')
    with pytest.raises(GazeFormatError, match="segment 0, word 0: word '\\\\ud800' is not valid Unicode"):
        read_words(f)


@pytest.mark.parametrize("t", ["9" * 400, "99999999999999999999"])
def test_calibration_time_beyond_int64_names_the_line(tmp_path, t: str) -> None:
    f = tmp_path / "online_calibration.jsonl"
    f.write_text(corpus.CALIBRATION.replace('"tracking_timestamp_us": 2000', f'"tracking_timestamp_us": {t}'))
    with pytest.raises(GazeFormatError, match=r":2: 'tracking_timestamp_us' is outside the 64-bit integer range"):
        read_online_calibration(f)
