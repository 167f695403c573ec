"""``famhri command`` and ``famhri plan`` with the embedded backend: inputs, outputs, errors, exit codes."""

from __future__ import annotations

import io
import json

from famhri_rt.cli import main


def run(argv, stdin, monkeypatch, capsys):
    monkeypatch.setattr("sys.stdin", io.StringIO(stdin))
    code = main(argv)
    return code, capsys.readouterr()


def test_text_prints_a_table_and_json_with_the_synthetic_times(monkeypatch, capsys):
    code, out = run(["command", "--text", "put this on that plate"], "", monkeypatch, capsys)
    assert code == 0 and "plate" in out.out and "0.70-0.95" in out.out
    code, out = run(["command", "--text", "put this on that plate", "--json"], "", monkeypatch, capsys)
    d = json.loads(out.out)
    assert d["backend"] == "embedded" and d["latency_ms"] >= 0
    assert d["targets"][0] == {"word": "this", "index": 1, "start": 0.7, "end": 0.95, "noun": None,
                               "category": "stuff", "kind": "object", "same_as": None}


def test_stdin_lines_go_on_past_a_bad_line_and_exit_1(monkeypatch, capsys):
    lines = "\n".join([
        json.dumps({"text": "show me the mug", "words": [{"word": w, "start": 0.4 + k, "end": 0.8 + k}
                                                         for k, w in enumerate("show me the mug".split())]}),
        "{not json",
        json.dumps({"words": "nope"}),
        json.dumps({"text": "pick up the mango"}),
    ])
    code, out = run(["command"], lines, monkeypatch, capsys)
    rows = [json.loads(x) for x in out.out.splitlines()]
    assert code == 1 and len(rows) == 4
    assert rows[0]["targets"][0]["category"] == "cup" and rows[0]["targets"][0]["start"] == 3.4
    assert rows[1]["error"].startswith("line 2: invalid JSON") and rows[2]["error"].startswith("line 3")
    assert rows[3]["targets"][0]["noun"] == "mango"


def test_words_file_in_the_papers_csv(tmp_path, monkeypatch, capsys):
    f = tmp_path / "words.csv"
    f.write_text("word,start,end\nput,0.1,0.3\nthe,0.3,0.4\nglass,0.4,0.7\nthere,0.9,1.2\n")
    code, out = run(["command", "--words", str(f), "--json"], "", monkeypatch, capsys)
    d = json.loads(out.out)
    assert code == 0 and [(t["word"], t["category"], t["start"]) for t in d["targets"]] == [
        ("glass", "cup", 0.4), ("there", "table", 0.9)]
    code, out = run(["command", "--words", str(tmp_path / "missing.csv")], "", monkeypatch, capsys)
    assert code == 2 and "missing.csv" in out.err


def test_plan_lines_verified_failed_and_unreadable(monkeypatch, capsys):
    _, out = run(["command", "--text", "put the mango on the plate", "--json"], "", monkeypatch, capsys)
    targets = json.loads(out.out)["targets"]
    good = {"text": "put the mango on the plate", "targets": targets, "referred": ["fruit_1", "plate_2"]}
    unknown = {**good, "referred": ["fruit_9", "plate_2"]}
    wrong_count = {**good, "referred": ["fruit_1"]}
    stdin = "\n".join(json.dumps(x) for x in (good, unknown, wrong_count))
    code, out = run(["plan", "--scene", "examples/scene.json", "--no-kinematic"], stdin, monkeypatch, capsys)
    rows = [json.loads(x) for x in out.out.splitlines()]
    assert code == 1 and len(rows) == 3
    assert rows[0]["verified"] and rows[0]["attempts"] == 1
    assert [s["action"] for s in rows[0]["plan"]["steps"]] == ["open_gripper", "pick", "close_gripper", "put", "open_gripper"]
    assert rows[1]["plan"] is None and rows[1]["failure"] == "no executable plan" and rows[1]["attempts"] == 4
    assert any(d["code"] == "FAM101" for d in rows[1]["diagnostics"])
    assert "referred has 1 items" in rows[2]["error"]


def test_plan_needs_a_readable_scene(tmp_path, monkeypatch, capsys):
    bad = tmp_path / "scene.json"
    bad.write_text("{")
    code, out = run(["plan", "--scene", str(bad)], "", monkeypatch, capsys)
    assert code == 2 and "scene.json" in out.err
