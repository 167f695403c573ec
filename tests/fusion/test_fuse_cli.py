"""``famhri fuse`` end to end: one JSON line out per case, errors located, never a traceback."""

from __future__ import annotations

import argparse
import io
import json
import subprocess
import sys

from famhri_rt.commands import fuse

CUPS = [{"id": "cup_1", "box": [80, 80, 120, 120]},
        {"id": "cup_2", "box": [300, 80, 340, 120], "mask": [[300, 80], [340, 80], [340, 120], [300, 120]]}]


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="famhri")
    fuse.register(p.add_subparsers(dest="command", required=True))
    return p


def run_lines(lines: list[str | bytes], *argv: str) -> tuple[int, list[dict]]:
    args = parser().parse_args(["fuse", *argv])
    raw = b"".join(x if isinstance(x, bytes) else (x + "\n").encode() for x in lines)
    out = io.StringIO()
    rc = args.func(args, stdin=io.BytesIO(raw), stdout=out)
    return rc, [json.loads(s) for s in out.getvalue().splitlines()]


def case(gaze, objects=CUPS, **extra) -> str:
    return json.dumps({"gaze": gaze, "objects": objects, **extra})


def test_select_widen_ask_each_give_up() -> None:
    rc, out = run_lines([
        case([[100, 100], [102, 99], [101, 103], [99, 100]]),
        case([]),
        case([[700, 700]], widened=True),
        case([[1, 1]], objects=[]),
    ])
    assert rc == 0
    assert [o["decision"] for o in out] == ["select", "widen", "ask_each", "give_up"]
    assert out[0]["id"] == "cup_1" and out[0]["candidates"] == ["cup_1", "cup_2"] and out[0]["confirm"]
    assert out[2]["id"] is None and out[2]["candidates"] == ["cup_2", "cup_1"]
    assert [o["line"] for o in out] == [1, 2, 3, 4]


def test_method_flag_changes_the_filter() -> None:
    g = [[100, 100]] * 5 + [[320, 100]]
    assert run_lines([case(g)], "--method", "uniform")[1][0]["id"] == "cup_1"
    assert run_lines([case(g)], "--method", "last")[1][0]["id"] == "cup_2"
    assert run_lines([case(g)], "--method", "last")[1][0]["method"] == "last"


def test_px_per_cm_scales_the_c1_threshold() -> None:
    g = [[200, 100]] * 4  # 80 px right of cup_1's box, 100 px left of cup_2's
    assert run_lines([case(g, px_per_cm=10.0)])[1][0]["decision"] == "widen"  # 50 px
    assert run_lines([case(g, px_per_cm=16.0)])[1][0]["decision"] == "select"  # 80 px
    assert run_lines([case(g)], "--select-px", "60")[1][0]["decision"] == "widen"


def test_malformed_lines_are_reported_and_the_rest_continue() -> None:
    rc, out = run_lines([
        "not json",
        case([[1, 2]], objects=[{"id": "a", "box": [1, 2, 3]}]),
        "",
        "   ",
        "[1, 2]",
        b"\xff\xfe{}\n",
        case([[100, 100]]),
    ])
    assert rc == 1
    assert [o["line"] for o in out] == [1, 2, 5, 6, 7]
    assert all(o["decision"] == "error" and o["id"] is None for o in out[:4])
    assert out[0]["error"].startswith("line 1: invalid JSON")
    assert out[1]["where"] == "objects[0].box" and "line 2" in out[1]["error"]
    assert "UTF-8" in out[3]["error"]
    assert out[4]["decision"] == "select"


def test_label_is_echoed() -> None:
    assert run_lines([case([[100, 100]], case="trial-3")])[1][0]["case"] == "trial-3"


def test_famhri_fuse_as_a_process() -> None:
    stdin = case([[320, 100]] * 3) + "\n{bad\n"
    proc = subprocess.run([sys.executable, "-m", "famhri_rt.cli", "fuse", "--method", "full"], input=stdin,
                          capture_output=True, text=True, timeout=60)
    lines = [json.loads(s) for s in proc.stdout.splitlines()]
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    assert lines[0]["id"] == "cup_2" and lines[1]["decision"] == "error" and lines[1]["line"] == 2
