"""``famhri-lint PLAN [--scene SCENE] [--format text|json|sarif]``: formats, locations, exit codes.

Text: ``file:LINE:COL: CODE severity [pointer]: message`` with the 1-based line
and column of the offending JSON value; ``json``: one object per line; SARIF
2.1.0. Exit 0 without errors (warnings allowed), 1 with errors (an unreadable
plan is one), 2 for usage or I/O errors (a scene that cannot be read or
validated included, with a message naming file:line:col).
"""

from __future__ import annotations

import contextlib
import io
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from dsl_cases import CLOSE, OPEN, doc, paper_shape, pick, put, rotate, scene_dict

from famhri_rt import cli
from famhri_rt.dsl.lint import main

TEXT_LINE = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<col>\d+): (?P<code>FAM\d{3}) (?P<sev>error|warning|note) \[(?P<ptr>[^\]]*)\]: (?P<msg>.+)$")
REQUIRED = {"code", "severity", "message", "pointer", "step", "line", "column"}


def run(args: list[str], stdin: str | None = None, monkeypatch: pytest.MonkeyPatch | None = None) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    if stdin is not None:
        assert monkeypatch is not None
        monkeypatch.setattr(sys, "stdin", io.StringIO(stdin))
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(args)
    return rc, out.getvalue(), err.getvalue()


def line_col(text: str, needle: str) -> tuple[int, int]:
    """1-based line and column where the unique ``needle`` starts in ``text``."""
    assert text.count(needle) == 1, needle
    k = text.index(needle)
    return text.count("\n", 0, k) + 1, k - (text.rfind("\n", 0, k) + 1) + 1


@pytest.fixture()
def scene_file(tmp_path: Path) -> Path:
    p = tmp_path / "scene.json"
    p.write_text(json.dumps(scene_dict(), indent=1), encoding="utf-8")
    return p


BAD = """{"steps": [
  {"action": "open_gripper"},
  {"action": "pick", "target": "apple_1"},
  {"action": "close_gripper"},
  {"action": "put", "target": "mug_2"},
  {"action": "open_gripper"},
  {"action": "pick", "target": "plate_1"},
  {"action": "close_gripper"},
  {"action": "move", "offset": {"up": -0.30, "right": 0.0, "forward": 0.0}},
  {"action": "rotate", "degrees": 270}
]}
"""

#: code, pointer, the text where the offending value starts
BAD_EXPECTED = [
    ("FAM101", "/steps/3/target", '"mug_2"'),
    ("FAM105", "/steps/5/target", '"plate_1"'),
    ("FAM302", "/steps/7/offset", '{"up": -0.30'),
    ("FAM305", "/steps/8/degrees", "270"),
]


def test_text_format_and_locations(tmp_path: Path, scene_file: Path) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text(BAD, encoding="utf-8")
    rc, out, err = run([str(plan), "--scene", str(scene_file)])
    assert rc == 1 and err == ""
    rows = [TEXT_LINE.match(line) for line in out.splitlines()]
    assert all(rows), out
    found = {(m["code"], m["ptr"]): m for m in rows if m}
    for code, pointer, needle in BAD_EXPECTED:
        m = found[(code, pointer)]
        assert m["file"] == str(plan) and m["sev"] == "error"
        assert (int(m["line"]), int(m["col"])) == line_col(BAD, needle), (code, m.group(0))
    m = found[("FAM101", "/steps/3/target")]
    assert 'unknown object "mug_2"' in m["msg"] and "apple_1" in m["msg"] and "plate_2" in m["msg"]


def test_text_lines_are_in_document_order(tmp_path: Path, scene_file: Path) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text(BAD, encoding="utf-8")
    _, out, _ = run([str(plan), "--scene", str(scene_file)])
    places = [(int(m["line"]), int(m["col"])) for m in map(TEXT_LINE.match, out.splitlines()) if m]
    assert places == sorted(places)


def test_json_format(tmp_path: Path, scene_file: Path) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text(BAD, encoding="utf-8")
    rc, out, _ = run([str(plan), "--scene", str(scene_file), "--format", "json"])
    assert rc == 1
    rows = [json.loads(line) for line in out.splitlines()]
    assert rows and all(REQUIRED <= set(r) for r in rows)
    by = {(r["code"], r["pointer"]): r for r in rows}
    for code, pointer, needle in BAD_EXPECTED:
        r = by[(code, pointer)]
        assert r["severity"] == "error" and r["step"] == int(pointer.split("/")[2])
        assert (r["line"], r["column"]) == line_col(BAD, needle)


def test_json_pointer_into_a_bare_list_as_written(tmp_path: Path, scene_file: Path) -> None:
    steps = [OPEN, pick("apple_1"), CLOSE, pick("banana_1"), CLOSE]
    text = "[" + ",\n ".join(json.dumps(s) for s in paper_shape(steps)) + "]"
    plan = tmp_path / "plan.json"
    plan.write_text(text, encoding="utf-8")
    rc, out, _ = run([str(plan), "--scene", str(scene_file), "--format", "json"])
    rows = [json.loads(line) for line in out.splitlines()]
    (second_pick,) = [r for r in rows if r["code"] == "FAM202"]
    assert rc == 1 and second_pick["step"] == 3 and second_pick["pointer"] == "/3/Pick"
    assert (second_pick["line"], second_pick["column"]) == line_col(text, '"banana_1"')

def test_json_whole_document_findings_have_a_null_step(tmp_path: Path) -> None:
    plan = tmp_path / "plan.txt"
    text = 'one: [{"OpenGripper": []}]\ntwo: [{"CloseGripper": []}]\n'
    plan.write_text(text, encoding="utf-8")
    rc, out, _ = run([str(plan), "--format", "json"])
    (row,) = [json.loads(line) for line in out.splitlines()]
    assert rc == 1 and row["code"] == "FAM003" and row["step"] is None and row["pointer"] == ""
    assert (row["line"], row["column"]) == line_col(text, '[{"CloseGripper"')  # the second payload


def test_sarif_format(tmp_path: Path, scene_file: Path) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text(BAD, encoding="utf-8")
    rc, out, _ = run([str(plan), "--scene", str(scene_file), "--format", "sarif"])
    _, json_out, _ = run([str(plan), "--scene", str(scene_file), "--format", "json"])
    rows = [json.loads(line) for line in json_out.splitlines()]
    log = json.loads(out)
    assert rc == 1 and log["version"] == "2.1.0" and "sarif" in log["$schema"]
    (run0,) = log["runs"]
    driver = run0["tool"]["driver"]
    assert driver["name"] == "famhri-lint" and driver["version"]
    rule_ids = [r["id"] for r in driver["rules"]]
    assert sorted(rule_ids) == sorted({r["code"] for r in rows})
    results = run0["results"]
    assert len(results) == len(rows)
    for res, row in zip(results, rows):
        assert res["ruleId"] == row["code"] and rule_ids[res["ruleIndex"]] == row["code"]
        assert res["level"] == row["severity"] and res["level"] in ("error", "warning", "note")
        assert res["message"]["text"].startswith(row["message"])
        (loc,) = res["locations"]
        region = loc["physicalLocation"]["region"]
        assert loc["physicalLocation"]["artifactLocation"]["uri"] == str(plan)
        assert (region["startLine"], region["startColumn"]) == (row["line"], row["column"])


def test_exit_0_with_warnings_only(tmp_path: Path, scene_file: Path) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text(doc([OPEN, pick("apple_1"), CLOSE]), encoding="utf-8")
    rc, out, _ = run([str(plan), "--scene", str(scene_file)])
    assert rc == 0 and " FAM208 warning " in out


def test_exit_0_and_silent_for_a_clean_plan(tmp_path: Path, scene_file: Path) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text(doc([OPEN, pick("apple_1"), CLOSE, put("plate_1"), OPEN, rotate(10)]), encoding="utf-8")
    assert run([str(plan), "--scene", str(scene_file)]) == (0, "", "")


@pytest.mark.parametrize("text", ["", "no plan here", '{"steps": [', "[1, 2]", '{"steps": [{"action": "fly"}]}'])
def test_exit_1_for_an_unreadable_plan(tmp_path: Path, scene_file: Path, text: str) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text(text, encoding="utf-8")
    rc, out, _ = run([str(plan), "--scene", str(scene_file)])
    assert rc == 1 and " error " in out


def test_exit_2_for_a_missing_plan_file(tmp_path: Path) -> None:
    rc, out, err = run([str(tmp_path / "nope.json")])
    assert rc == 2 and out == "" and "nope.json" in err


def test_exit_2_for_a_missing_scene_file(tmp_path: Path) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text("[]", encoding="utf-8")
    rc, out, err = run([str(plan), "--scene", str(tmp_path / "none.json")])
    assert rc == 2 and out == "" and "none.json" in err


def test_exit_2_for_scene_json_that_does_not_parse_says_where(tmp_path: Path) -> None:
    scene = tmp_path / "scene.json"
    text = '{"table_height": 0.0,\n "workspace": {"min": [0.2, -0.5, 0.0], "max": [0.8, 0.5, 0.6]},\n "objects": [}\n'
    scene.write_text(text, encoding="utf-8")
    plan = tmp_path / "plan.json"
    plan.write_text("[]", encoding="utf-8")
    rc, out, err = run([str(plan), "--scene", str(scene)])
    line, col = line_col(text, "}\n")
    assert rc == 2 and out == "" and f"{scene}:{line}:{col}:" in err


def test_exit_2_for_an_invalid_scene_says_where(tmp_path: Path) -> None:
    d = scene_dict()
    d["objects"][2]["size"] = [0.055, -0.055, 0.055]
    text = json.dumps(d, indent=1)
    scene = tmp_path / "scene.json"
    scene.write_text(text, encoding="utf-8")
    plan = tmp_path / "plan.json"
    plan.write_text("[]", encoding="utf-8")
    rc, out, err = run([str(plan), "--scene", str(scene)])
    assert rc == 2 and out == ""
    line, col = line_col(text, "-0.055")
    assert f"{scene}:{line}:{col}:" in err and "/objects/2/size/1" in err


def test_exit_2_for_a_scene_whose_workspace_is_inverted(tmp_path: Path) -> None:
    d = scene_dict()
    d["workspace"] = {"min": [0.8, -0.5, 0.0], "max": [0.2, 0.5, 0.6]}
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(d, indent=1), encoding="utf-8")
    plan = tmp_path / "plan.json"
    plan.write_text("[]", encoding="utf-8")
    rc, _, err = run([str(plan), "--scene", str(scene)])
    assert rc == 2 and re.search(re.escape(str(scene)) + r":\d+:\d+: \[/workspace\]", err)


@pytest.mark.parametrize("args", [[], ["plan.json", "--format", "xml"], ["plan.json", "--margin", "-0.1"], ["plan.json", "--margin", "nan"], ["--bogus"]])
def test_exit_2_for_usage_errors(args: list[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "plan.json").write_text("[]", encoding="utf-8")
    rc, out, err = run(args)
    assert rc == 2 and out == "" and err


def test_stdin(scene_file: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    rc, out, err = run(["-", "--scene", str(scene_file)], stdin=BAD, monkeypatch=monkeypatch)
    assert rc == 1
    first = out.splitlines()[0]
    assert first.startswith("<stdin>:5:31: FAM101 error [/steps/3/target]: ")
    assert (5, 31) == line_col(BAD, '"mug_2"')


def test_without_scene_a_note_on_stderr_and_scene_free_checks_only(tmp_path: Path) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text(BAD, encoding="utf-8")
    rc, out, err = run([str(plan)])
    assert "note" in err and "--scene" in err
    codes = {m["code"] for m in map(TEXT_LINE.match, out.splitlines()) if m}
    assert codes == {"FAM305"}  # the rotate range; ids, graspability and the table need the scene
    assert rc == 1


def test_byte_order_mark_does_not_shift_columns(tmp_path: Path, scene_file: Path) -> None:
    plan = tmp_path / "plan.json"
    plan.write_bytes(b"\xef\xbb\xbf" + BAD.encode("utf-8"))
    rc, out, _ = run([str(plan), "--scene", str(scene_file), "--format", "json"])
    rows = {r["code"]: r for r in map(json.loads, out.splitlines())}
    assert rc == 1 and (rows["FAM101"]["line"], rows["FAM101"]["column"]) == line_col(BAD, '"mug_2"')


def test_schema_flag(tmp_path: Path) -> None:
    rc, out, _ = run(["--schema"])
    assert rc == 0 and json.loads(out)["type"] == "object"


def test_margin_flag(tmp_path: Path) -> None:
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(scene_dict(gripper={"state": "open", "holding": None}, tcp=[0.45, 0.0, 0.17])), encoding="utf-8")
    plan = tmp_path / "plan.json"
    plan.write_text(doc([{"action": "move", "offset": {"forward": 0.05}}]), encoding="utf-8")
    assert run([str(plan), "--scene", str(scene)])[0] == 0
    rc, out, _ = run([str(plan), "--scene", str(scene), "--margin", "0.1"])
    assert rc == 1 and "FAM304" in out


def test_famhri_lint_subcommand_is_the_same_linter(tmp_path: Path, scene_file: Path) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text(BAD, encoding="utf-8")
    expected = run([str(plan), "--scene", str(scene_file), "--format", "json"])
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = cli.main(["lint", str(plan), "--scene", str(scene_file), "--format", "json"])
    assert (rc, out.getvalue(), err.getvalue()) == expected


def test_console_script(tmp_path: Path, scene_file: Path) -> None:
    exe = shutil.which("famhri-lint")
    if exe is None:
        pytest.skip("famhri-lint is not on PATH")
    plan = tmp_path / "plan.json"
    plan.write_text(BAD, encoding="utf-8")
    p = subprocess.run([exe, str(plan), "--scene", str(scene_file)], capture_output=True, text=True, timeout=60)
    assert p.returncode == 1 and p.stdout.strip() == run([str(plan), "--scene", str(scene_file)])[1].strip()
    p = subprocess.run([exe, "-"], input=BAD, capture_output=True, text=True, timeout=60)
    assert p.returncode == 1 and "note" in p.stderr


def test_the_examples(repo_root: Path) -> None:
    """examples/: the good plans lint clean (warnings allowed), the bad_* ones have errors."""
    scene = repo_root / "examples" / "scene.json"
    plans = sorted((repo_root / "examples" / "plans").glob("*"))
    assert scene.exists() and plans
    for plan in plans:
        rc, out, err = run([str(plan), "--scene", str(scene)])
        assert rc == (1 if plan.name.startswith("bad_") else 0), (plan.name, out, err)


def test_text_lines_are_exactly_the_json_fields(tmp_path: Path, scene_file: Path) -> None:
    """``file:LINE:COL: CODE severity [pointer]: message``, nothing else (hints are in json and SARIF)."""
    plan = tmp_path / "plan.json"
    plan.write_text(BAD, encoding="utf-8")
    _, text_out, _ = run([str(plan), "--scene", str(scene_file)])
    _, json_out, _ = run([str(plan), "--scene", str(scene_file), "--format", "json"])
    rows = [json.loads(line) for line in json_out.splitlines()]
    assert any(r["hint"] for r in rows)
    expected = [f"{plan}:{r['line']}:{r['column']}: {r['code']} {r['severity']} [{r['pointer']}]: {r['message']}" for r in rows]
    assert text_out.splitlines() == expected


def test_whole_document_pointer_is_empty(tmp_path: Path) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text('{"robot": "panda"}', encoding="utf-8")
    rc, out, _ = run([str(plan)])
    assert rc == 1 and out.strip() == f"{plan}:1:1: FAM004 error []: the document is not a plan"
