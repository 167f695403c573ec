"""The ``openai`` backend against a fake OpenAI service on 127.0.0.1, through the real agents.

Every test runs the real :class:`CommandAgent` / :class:`PlanningAgent` (static
checks only) over :class:`OpenAIBackend`, and checks both what the agent made of
the answers and what the client sent (model, messages, strict response format).
"""

from __future__ import annotations

import json
import socket
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # fake_openai_server, whatever pytest's import mode

from fake_openai_server import FakeOpenAIServer, Reply  # noqa: E402

from famhri_rt.agents import AgentRequest, CommandAgent, PlanningAgent, PlanOutcome, PlanRequest, make_backend, request_of  # noqa: E402
from famhri_rt.agents.backends.openai_backend import OpenAIBackend, OpenAISettings  # noqa: E402
from famhri_rt.agents.command_answer import read_analysis  # noqa: E402
from famhri_rt.agents.errors import AgentConfigError  # noqa: E402
from famhri_rt.agents.prompt_messages import prompt_text  # noqa: E402
from famhri_rt.agents.text_words import words_from_text  # noqa: E402
from famhri_rt.dsl.analysis import analyse  # noqa: E402
from famhri_rt.dsl.schema import plan_schema  # noqa: E402
from famhri_rt.dsl.scene_io import load_scene  # noqa: E402

SCENE = load_scene(Path(__file__).resolve().parents[2] / "examples" / "scene.json")
CATEGORIES = sorted({o.category for o in SCENE.objects})
KEY = "sk-test-SECRET-0123456789abcdef"

COMMAND = "put this on that plate"
TARGETS = {"targets": [
    {"word": "this", "index": 1, "noun": None, "category": "stuff", "kind": "object", "same_as": None},
    {"word": "plate", "index": 4, "noun": "plate", "category": "plate", "kind": "object", "same_as": None}]}
AUTHORS = {"words": ["this", "plate"], "object_name": ["other object", "plate"], "lexeme": ["object", "object"]}

OPEN, CLOSE = {"action": "open_gripper"}, {"action": "close_gripper"}
GOOD = [OPEN, {"action": "pick", "target": "fruit_1"}, CLOSE, {"action": "put", "target": "plate_2"}, OPEN]
NO_RELEASE = GOOD[:-1]  # FAM209: the put is never followed by open_gripper
NOT_OPEN = GOOD[1:]  # FAM201: a pick without an open gripper
UNKNOWN = [OPEN, {"action": "pick", "target": "mango_1"}, CLOSE, {"action": "put", "target": "plate_2"}, OPEN]  # FAM101
PAPER = ('[{"OpenGripper": []}, {"pick": [[622, 296]]}, {"CloseGripper": []}, {"MoveXYZ": [[0.1, 0, 0]]}, '
         '{"put": [[416, 460]]}, {"OpenGripper": []}]')


def plan_text(steps: list[dict[str, Any]]) -> str:
    return json.dumps({"steps": steps})


def command_request() -> Any:
    return request_of(words_from_text(COMMAND), CATEGORIES)


def plan_request() -> PlanRequest:
    text = "put the fruit on the plate"
    analysis = read_analysis(json.dumps({"targets": [
        {"word": "fruit", "index": 2, "noun": "fruit", "category": "fruit", "kind": "object", "same_as": None},
        {"word": "plate", "index": 5, "noun": "plate", "category": "plate", "kind": "object", "same_as": None}]}),
        words_from_text(text), CATEGORIES)
    assert not isinstance(analysis, str)
    return PlanRequest(text=text, analysis=analysis, referred=["fruit_1", "plate_2"], scene=SCENE)


@pytest.fixture
def server() -> Iterator[FakeOpenAIServer]:
    with FakeOpenAIServer() as srv:
        yield srv


def backend(srv: FakeOpenAIServer, **options: Any) -> OpenAIBackend:
    settings = {"base_url": srv.base_url, "model": "test-model", "api_key": KEY, "timeout_s": 5.0, "max_retries": 0}
    return OpenAIBackend(OpenAISettings(**(settings | options)))


def plan(srv: FakeOpenAIServer, *answers: str | Reply, **options: Any) -> PlanOutcome:
    srv.push(*answers)
    return PlanningAgent(backend(srv, **options), kinematic=False).plan(plan_request())


def strict_everywhere(schema: Any) -> bool:
    """Every object schema lists all its properties as required and forbids others."""
    if isinstance(schema, dict):
        if "properties" in schema and (set(schema.get("required", ())) != set(schema["properties"])
                                       or schema.get("additionalProperties") is not False):
            return False
        return all(strict_everywhere(v) for v in schema.values())
    return all(strict_everywhere(v) for v in schema) if isinstance(schema, list) else True


# -- the command agent ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("wrap", ["{}", "Sure, here are the targets:\n{}\nHope this helps.", "```json\n{}\n```"],
                         ids=["json", "prose", "fence"])
def test_command_answer_is_read_bare_in_prose_or_fenced(server: FakeOpenAIServer, wrap: str) -> None:
    server.push(wrap.replace("{}", json.dumps(TARGETS)))
    out = CommandAgent(backend(server)).analyse(command_request())
    assert out.ok and out.attempts == 1 and len(out.calls) == 1
    assert [(t.word, t.index, t.category, t.kind) for t in out.analysis.targets] == [
        ("this", 1, "stuff", "object"), ("plate", 4, "plate", "object")]
    assert out.analysis.targets[1].start == command_request().words[4].start  # the window comes from the words
    rec = out.calls[0]
    assert rec.backend == "openai" and rec.agent == "command" and rec.error is None and rec.retries == 0
    assert rec.prompt_tokens and rec.completion_tokens and rec.latency_ms > 0


def test_command_request_carries_model_prompt_words_and_strict_schema(server: FakeOpenAIServer) -> None:
    server.push(json.dumps(TARGETS))
    CommandAgent(backend(server)).analyse(command_request())
    body = server.requests[0]
    assert body["model"] == "test-model" and body["temperature"] == 0.0
    system, user = body["messages"]
    assert system == {"role": "system", "content": prompt_text("command")} and user["role"] == "user"
    sent = json.loads(user["content"].split("\n\n", 1)[1])
    assert sent["command"] == COMMAND and sent["categories"] == CATEGORIES
    assert sent["words"][4] == {"index": 4, "word": "plate", "start": 1.6, "end": 1.85}
    fmt = body["response_format"]
    assert fmt["type"] == "json_schema" and fmt["json_schema"]["name"] == "command_analysis"
    assert fmt["json_schema"]["strict"] is True and strict_everywhere(fmt["json_schema"]["schema"])
    target = fmt["json_schema"]["schema"]["$defs"]["CommandTarget"]
    assert set(target["properties"]) == {"word", "index", "noun", "category", "kind", "same_as"}
    assert target["properties"]["category"]["enum"] == [*CATEGORIES, "stuff", "table"]
    assert {"type": "null"} in target["properties"]["same_as"]["anyOf"]


def test_command_answer_in_the_authors_shape(server: FakeOpenAIServer) -> None:
    server.push(json.dumps(AUTHORS))
    out = CommandAgent(backend(server)).analyse(command_request())
    assert out.ok and [(t.word, t.index, t.category) for t in out.analysis.targets] == [("this", 1, "stuff"),
                                                                                         ("plate", 4, "plate")]


def test_unreadable_command_answer_is_asked_again_with_what_was_wrong(server: FakeOpenAIServer) -> None:
    server.push('{"targets": [{"word": "spoon", "index": 0}]}', json.dumps(TARGETS))
    out = CommandAgent(backend(server)).analyse(command_request())
    assert out.ok and out.attempts == 2 and len(server.requests) == 2
    messages = server.requests[1]["messages"]
    assert messages[2] == {"role": "assistant", "content": '{"targets": [{"word": "spoon", "index": 0}]}'}
    assert messages[3]["role"] == "user" and "ANSWER" in messages[3]["content"] and "spoon" in messages[3]["content"]


# -- the planning agent ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("wrap", ["{}", "Here is the plan: {} Done.", "```json\n{}\n```"], ids=["json", "prose", "fence"])
def test_plan_is_verified_bare_in_prose_or_fenced(server: FakeOpenAIServer, wrap: str) -> None:
    out = plan(server, wrap.replace("{}", plan_text(GOOD)))
    assert out.verified and out.attempts == 1 and out.plan == {"steps": GOOD} and out.typed is not None
    assert len(out.calls) == 1 and out.calls[0].agent == "plan" and out.calls[0].error is None


def test_plan_request_carries_targets_scene_and_exactly_the_plan_schema(server: FakeOpenAIServer) -> None:
    plan(server, plan_text(GOOD))
    body = server.requests[0]
    assert body["model"] == "test-model" and body["messages"][0]["content"] == prompt_text("plan")
    user = body["messages"][1]["content"]
    sent = json.loads(user.split("\n\n", 1)[1])
    assert sent["command"] == "put the fruit on the plate"
    assert [(t["word"], t["refers_to"]) for t in sent["targets"]] == [("fruit", "fruit_1"), ("plate", "plate_2")]
    assert [o["id"] for o in sent["scene"]["objects"]] == [o.id for o in SCENE.objects]
    assert sent["scene"]["objects"][4]["receptacle"] is True and sent["scene"]["workspace"]["max"] == [0.8, 0.5, 0.6]
    expected = {k: v for k, v in plan_schema().items() if k != "$schema"}
    assert body["response_format"] == {"type": "json_schema",
                                       "json_schema": {"name": "plan", "strict": True, "schema": expected}}


def test_paper_one_key_steps_are_read(server: FakeOpenAIServer) -> None:
    out = plan(server, PAPER)
    assert out.verified and out.attempts == 1
    assert out.plan["steps"][3] == {"action": "move", "offset": {"up": 0.1, "right": 0.0, "forward": 0.0}}
    assert out.plan["steps"][1] == {"action": "pick", "target": {"pixel": [622.0, 296.0]}}


@pytest.mark.parametrize("bad, code", [(NO_RELEASE, "FAM209"), (NOT_OPEN, "FAM201"), (UNKNOWN, "FAM101")])
def test_a_flawed_plan_is_regenerated_with_its_diagnostics(server: FakeOpenAIServer, bad: list, code: str) -> None:
    out = plan(server, plan_text(bad), plan_text(GOOD))
    assert out.verified and out.attempts == 2 and len(out.calls) == 2 and out.plan == {"steps": GOOD}
    first, second = server.requests
    assert len(first["messages"]) == 2 and len(second["messages"]) == 4
    assert second["messages"][:2] == first["messages"]
    assert second["messages"][2] == {"role": "assistant", "content": plan_text(bad)}
    feedback = second["messages"][3]["content"]
    findings = analyse(plan_text(bad), SCENE).diagnostics
    assert code in {d.code for d in findings}
    for d in findings:
        assert d.code in feedback and d.message in feedback and d.pointer in feedback


def test_a_server_that_never_answers_well_gives_no_executable_plan_after_four_calls(server: FakeOpenAIServer) -> None:
    out = plan(server, "I'd rather not.", plan_text(NOT_OPEN), plan_text(UNKNOWN), plan_text(NO_RELEASE), plan_text(GOOD))
    assert (out.plan, out.verified, out.failure, out.attempts) == (None, False, "no executable plan", 4)
    assert len(out.calls) == 4 and len(server.requests) == 4 and len(server.script) == 1  # the 5th was never asked
    assert "FAM209" in {d["code"] for d in out.diagnostics}
    assert "FAM101" in server.requests[3]["messages"][3]["content"]


# -- transport: retries, timeouts, errors, fallback --------------------------------------------------------------

def test_a_500_is_retried_by_the_sdk_inside_one_call(server: FakeOpenAIServer) -> None:
    out = plan(server, Reply(status=500, headers={"retry-after-ms": "10"}), plan_text(GOOD), max_retries=2)
    assert out.verified and out.attempts == 1 and len(out.calls) == 1
    assert out.calls[0].retries == 1 and out.calls[0].error is None and len(server.requests) == 2


def test_retries_of_a_call_that_fails_in_the_end_are_counted(server: FakeOpenAIServer) -> None:
    busy = Reply(status=429, message="slow down", headers={"retry-after-ms": "10"})
    server.push(busy, busy, busy)
    answer = backend(server, max_retries=2).answer(AgentRequest("command", command_request()))
    assert answer.text is None and answer.record.retries == 2 and len(server.requests) == 3
    assert answer.error == f"HTTP 429 from {server.base_url}: slow down (after 2 retries)"


def test_a_timeout_is_an_answer_with_an_error_and_the_agent_goes_on(server: FakeOpenAIServer) -> None:
    out = plan(server, Reply(content=plan_text(GOOD), delay_s=1.5), plan_text(GOOD), timeout_s=0.5)
    assert out.verified and out.attempts == 2
    assert out.calls[0].error == "timeout after 0.5 s" and out.calls[0].retries == 0 and out.calls[1].error is None
    assert len(server.requests[1]["messages"]) == 2  # nothing to correct: no answer came


def test_failures_end_as_the_typed_failure(server: FakeOpenAIServer) -> None:
    out = plan(server, Reply(status=503, message="overloaded"), Reply(content=""), Reply(status=401, message="no"),
               Reply(status=404, message="no such model"))
    assert out.failure == "no executable plan" and out.attempts == 4
    errors = [c.error for c in out.calls]
    assert errors[0].startswith("HTTP 503") and "overloaded" in errors[0]
    assert errors[1].startswith("empty answer") and errors[3].startswith("HTTP 404")
    assert out.diagnostics[0]["code"] == "LLM" and "no such model" in out.diagnostics[0]["message"]


def test_an_unreachable_server_is_a_connection_error() -> None:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    b = OpenAIBackend(OpenAISettings(base_url=f"http://127.0.0.1:{port}/v1", timeout_s=1.0, max_retries=0))
    out = CommandAgent(b, max_calls=1).analyse(command_request())
    assert not out.ok and "cannot connect" in out.calls[0].error


def test_a_server_rejecting_response_format_is_asked_without_it(server: FakeOpenAIServer) -> None:
    server.reject_response_format = True
    b = backend(server)
    server.push(json.dumps(TARGETS), "The plan:\n```json\n" + plan_text(GOOD) + "\n```")
    command = CommandAgent(b).analyse(command_request())
    assert command.ok and command.attempts == 1 and b.structured is False
    assert ["response_format" in r for r in server.requests] == [True, False]
    out = PlanningAgent(b, kinematic=False).plan(plan_request())
    assert out.verified and out.attempts == 1 and "response_format" not in server.requests[2]


def test_the_api_key_never_leaks(server: FakeOpenAIServer, tmp_path: Path) -> None:
    settings = OpenAISettings(base_url=server.base_url, api_key=KEY, timeout_s=5.0, max_retries=0,
                              record_to=tmp_path / "calls.jsonl")
    b = OpenAIBackend(settings)
    server.push(Reply(status=401, message=f"Incorrect API key provided: {KEY}"), plan_text(GOOD))
    out = PlanningAgent(b, kinematic=False).plan(plan_request())
    assert out.verified and server.headers[0]["authorization"] == f"Bearer {KEY}"  # the key is used ...
    shown = [repr(settings), str(settings), settings.model_dump_json(), repr(b), repr(out), json.dumps(out.to_json()),
             *(c.model_dump_json() for c in out.calls), (tmp_path / "calls.jsonl").read_text()]
    assert all(KEY not in s for s in shown)  # ... and never shown
    assert out.calls[0].error.startswith("HTTP 401") and "***" in out.calls[0].error


# -- settings ---------------------------------------------------------------------------------------------------

_VARS = ("FAMHRI_LLM_BASE_URL", "OPENAI_BASE_URL", "FAMHRI_LLM_MODEL", "FAMHRI_LLM_API_KEY", "OPENAI_API_KEY",
         "FAMHRI_LLM_TIMEOUT_S", "FAMHRI_LLM_MAX_RETRIES", "FAMHRI_LLM_TEMPERATURE")


def test_settings_from_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    for v in _VARS:
        monkeypatch.delenv(v, raising=False)
    s = OpenAISettings.from_env()
    assert (s.base_url, s.model, s.api_key.get_secret_value(), s.timeout_s, s.max_retries, s.structured) == (
        None, "gpt-4o", "not-needed", 20.0, 2, True)
    monkeypatch.setenv("OPENAI_BASE_URL", "http://fallback/v1")
    monkeypatch.setenv("OPENAI_API_KEY", "sk-fallback")
    assert OpenAISettings.from_env().base_url == "http://fallback/v1"
    monkeypatch.setenv("FAMHRI_LLM_BASE_URL", "http://localhost:8000/v1")
    monkeypatch.setenv("FAMHRI_LLM_API_KEY", KEY)
    monkeypatch.setenv("FAMHRI_LLM_MODEL", "llama-3.3-70b")
    monkeypatch.setenv("FAMHRI_LLM_TIMEOUT_S", "7.5")
    monkeypatch.setenv("FAMHRI_LLM_MAX_RETRIES", "0")
    s = OpenAISettings.from_env(model=None, timeout_s=None, max_retries=3)
    assert (s.base_url, s.model, s.api_key.get_secret_value(), s.timeout_s, s.max_retries) == (
        "http://localhost:8000/v1", "llama-3.3-70b", KEY, 7.5, 3)
    b = make_backend("openai", model="m2", structured=False)
    assert isinstance(b, OpenAIBackend) and b.settings.model == "m2" and not b.structured


def test_bad_settings_are_config_errors(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FAMHRI_LLM_TIMEOUT_S", "soon")
    with pytest.raises(AgentConfigError, match=r"\$FAMHRI_LLM_TIMEOUT_S"):
        OpenAISettings.from_env()
    with pytest.raises(AgentConfigError, match="unknown openai backend option"):
        OpenAISettings.from_env(timeout_s=1.0, modle="x")
