"""The ``replay`` backend: record through the ``openai`` backend against the fake service, replay, same outcomes."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # fake_openai_server, whatever pytest's import mode

from fake_openai_server import FakeOpenAIServer, Reply  # noqa: E402

from famhri_rt.agents import AgentRequest, CommandAgent, PlanningAgent, PlanRequest, make_backend, request_of  # noqa: E402
from famhri_rt.agents.backend import Answer, Backend  # noqa: E402
from famhri_rt.agents.backends.openai_backend import OpenAIBackend, OpenAISettings  # noqa: E402
from famhri_rt.agents.backends.replay import ReplayBackend, write_recording  # noqa: E402
from famhri_rt.agents.command_answer import read_analysis  # noqa: E402
from famhri_rt.agents.contracts import CallRecord  # noqa: E402
from famhri_rt.agents.errors import AgentConfigError  # noqa: E402
from famhri_rt.agents.text_words import words_from_text  # noqa: E402
from famhri_rt.dsl.scene_io import load_scene  # noqa: E402

SCENE = load_scene(Path(__file__).resolve().parents[2] / "examples" / "scene.json")
CATEGORIES = sorted({o.category for o in SCENE.objects})
TEXT = "put the fruit on the plate"
TARGETS = {"targets": [
    {"word": "fruit", "index": 2, "noun": "fruit", "category": "fruit", "kind": "object", "same_as": None},
    {"word": "plate", "index": 5, "noun": "plate", "category": "plate", "kind": "object", "same_as": None}]}
OPEN, CLOSE = {"action": "open_gripper"}, {"action": "close_gripper"}
GOOD = {"steps": [OPEN, {"action": "pick", "target": "fruit_1"}, CLOSE, {"action": "put", "target": "plate_2"}, OPEN]}
NO_RELEASE = {"steps": GOOD["steps"][:-1]}


def command_request() -> Any:
    return request_of(words_from_text(TEXT), CATEGORIES)


def plan_request(referred: list[Any]) -> PlanRequest:
    analysis = read_analysis(json.dumps(TARGETS), words_from_text(TEXT), CATEGORIES)
    assert not isinstance(analysis, str)
    return PlanRequest(text=TEXT, analysis=analysis, referred=referred, scene=SCENE)


def session(backend: Backend) -> list[dict[str, Any]]:
    """One command, then two plans (one regenerated after FAM209, one after a timeout): what the agents concluded."""
    command = CommandAgent(backend).analyse(command_request())
    planner = PlanningAgent(backend, kinematic=False)
    plans = [planner.plan(plan_request(["fruit_1", "plate_2"])), planner.plan(plan_request(["fruit_1", {"table": [0.5, 0.1]}]))]
    out = [{"analysis": command.analysis, "attempts": command.attempts, "errors": [c.error for c in command.calls]}]
    for p in plans:
        out.append({k: v for k, v in p.to_json().items() if k != "latency_ms"}
                   | {"failure": p.failure, "errors": [c.error for c in p.calls]})
    return out


def test_a_recorded_session_replays_to_identical_outcomes(tmp_path: Path) -> None:
    rec = tmp_path / "logs" / "session.jsonl"
    table = {"steps": [OPEN, {"action": "pick", "target": "fruit_1"}, CLOSE, {"action": "put", "target": {"table": [0.5, 0.1]}}, OPEN]}
    script = [json.dumps(TARGETS), json.dumps(NO_RELEASE), json.dumps(GOOD),
              Reply(content=json.dumps(table), delay_s=1.0), json.dumps(table)]
    with FakeOpenAIServer(script) as srv:
        live = OpenAIBackend(OpenAISettings(base_url=srv.base_url, model="test-model", timeout_s=0.4, max_retries=0,
                                            record_to=rec))
        recorded = session(live)
        assert len(srv.requests) == 5
    assert recorded[1]["attempts"] == 2 and recorded[1]["verified"]
    assert recorded[2]["errors"][0] == "timeout after 0.4 s" and recorded[2]["verified"]
    lines = [json.loads(x) for x in rec.read_text().splitlines()]
    assert len(lines) == 5 and lines[3]["answer"] is None and lines[3]["error"] == "timeout after 0.4 s"
    assert lines[2]["request"]["attempt"] == 2 and lines[2]["request"]["feedback"][0]["code"] == "FAM208"
    replay = ReplayBackend(rec)
    assert len(replay) == 5
    assert session(replay) == recorded
    assert session(make_backend("replay", path=rec)) == recorded


def _req(attempt: int = 1) -> AgentRequest:
    return AgentRequest("command", command_request(), attempt)


def _answer(text: str | None, error: str | None = None) -> Answer:
    return Answer(text=text, record=CallRecord(backend="openai", agent="command", latency_ms=1.0, error=error))


def test_identical_requests_are_answered_in_recorded_order(tmp_path: Path) -> None:
    rec = tmp_path / "r.jsonl"
    for text in ("first", "second"):
        write_recording(rec, _req(), _answer(text))
    write_recording(rec, _req(2), _answer(None, "HTTP 503 from there: overloaded"))
    b = ReplayBackend(rec)
    assert [b.answer(_req()).text for _ in range(3)] == ["first", "second", "second"]  # then the last again
    failed = b.answer(_req(2))
    assert failed.text is None and failed.error == "HTTP 503 from there: overloaded" and failed.record.backend == "replay"


def test_an_unmatched_request_is_an_answer_without_text(tmp_path: Path) -> None:
    rec = tmp_path / "r.jsonl"
    write_recording(rec, _req(), _answer("first"))
    b = ReplayBackend(rec)
    miss = b.answer(_req(3))
    assert miss.text is None and miss.error == f"no recorded answer for this command request (attempt 3) in {rec}"
    plan_miss = b.answer(AgentRequest("plan", plan_request(["fruit_1", "plate_2"])))
    assert plan_miss.error.startswith("no recorded answer for this plan request (attempt 1)")
    out = CommandAgent(b).analyse(request_of(words_from_text("pick up the cup"), CATEGORIES))
    assert not out.ok and out.attempts == 4 and "no recorded answer" in out.error


def test_lines_with_a_key_instead_of_the_request(tmp_path: Path) -> None:
    rec = tmp_path / "k.jsonl"
    rec.write_text("\n" + json.dumps({"key": _req().key(), "answer": json.dumps(TARGETS)}) + "\n\n")
    out = CommandAgent(ReplayBackend(rec)).analyse(command_request())
    assert out.ok and [t.word for t in out.analysis.targets] == ["fruit", "plate"]


@pytest.mark.parametrize("line, what", [
    ("{not json", "invalid JSON"),
    ("[1, 2]", "expected a JSON object"),
    ('{"answer": "x"}', "needs 'request'"),
    ('{"request": {"agent": "command"}}', "needs 'answer'"),
    ('{"request": {"agent": "command"}, "answer": 3}', "'answer' must be a string or null"),
    ('{"request": [], "answer": "x"}', "'request' must be an object"),
])
def test_a_malformed_line_is_a_config_error_naming_file_and_line(tmp_path: Path, line: str, what: str) -> None:
    rec = tmp_path / "bad.jsonl"
    rec.write_text(json.dumps({"request": _req().payload(), "answer": "ok"}) + "\n" + line + "\n")
    with pytest.raises(AgentConfigError, match=f"{rec}:2: .*{what}"):
        ReplayBackend(rec)


def test_an_unreadable_file_is_a_config_error(tmp_path: Path) -> None:
    with pytest.raises(AgentConfigError, match="cannot read the replay file .*missing.jsonl"):
        ReplayBackend(tmp_path / "missing.jsonl")
    (tmp_path / "bin.jsonl").write_bytes(b"\xff\xfe\x00")
    with pytest.raises(AgentConfigError, match="bin.jsonl"):
        make_backend("replay", path=tmp_path / "bin.jsonl")
