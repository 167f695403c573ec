"""``famhri client`` and :mod:`famhri_rt.daemon_client` without a daemon.

The daemon's own tests (a real ``famhri serve`` subprocess) are in
``tests/daemon``; here: argument parsing, token resolution, the event-stream
parser, the messages and exit codes when nothing listens, and, against
:class:`FakeDaemon` (a standard-library HTTP server that answers a few routes
the way the API contract says), what the client sends and prints.
"""

from __future__ import annotations

import json
import socket
import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import pytest

from famhri_rt.cli import build_parser, main
from famhri_rt.commands.client import UsageError, read_plan_text
from famhri_rt.daemon_client import (DEFAULT_URL, DaemonClient, DaemonError, DaemonUnreachable, Event, TokenError,
                                     describe_detail, parse_sse, resolve_token)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


# -- arguments ----------------------------------------------------------------------------------------------------
def test_say_collects_looks_in_order_and_defaults_to_the_synthetic_users_answers() -> None:
    args = build_parser().parse_args(["client", "say", "put this on that plate", "--look", "fruit_1",
                                      "--look", "table:0.4,0.1", "--wait"])
    assert (args.action, args.text, args.look, args.answers, args.wait) == (
        "say", "put this on that plate", ["fruit_1", "table:0.4,0.1"], "user", True)
    assert args.url in (DEFAULT_URL, __import__("os").environ.get("FAMHRI_URL"))


@pytest.mark.parametrize("action", [["status"], ["say", "x", "--look", "a"], ["confirm", "i1", "yes"], ["cancel", "i1"],
                                    ["estop"], ["reset"], ["plan", "p.json"], ["events", "--count", "3"]])
def test_every_action_takes_json(action: list[str]) -> None:
    args = build_parser().parse_args(["client", "--url", "http://127.0.0.1:9", *action, "--json"])
    assert args.json is True and args.url == "http://127.0.0.1:9"


@pytest.mark.parametrize("argv", [["client", "confirm", "i1", "maybe"], ["client", "say", "x", "--answers", "me"],
                                  ["client", "nonsense"], ["client"]])
def test_bad_arguments_are_a_usage_error(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(argv)
    assert exc.value.code == 2
    assert "famhri client" in capsys.readouterr().err


def test_say_without_looks_is_refused_before_any_connection(capsys: pytest.CaptureFixture[str]) -> None:
    port = _free_port()  # nothing listens: a connection attempt would say "cannot reach"
    assert main(["client", "--url", f"http://127.0.0.1:{port}", "say", "put this on that plate"]) == 2
    err = capsys.readouterr().err
    assert "--look" in err and "cannot reach" not in err


# -- token --------------------------------------------------------------------------------------------------------
def test_the_token_file_wins_over_the_environment(tmp_path: Path) -> None:
    f = tmp_path / "token"
    f.write_text("  s3cret\n")
    assert resolve_token(f, {"FAMHRI_TOKEN": "from-env"}) == "s3cret"
    assert resolve_token(None, {"FAMHRI_TOKEN": " from-env "}) == "from-env"
    assert resolve_token(None, {"FAMHRI_TOKEN": ""}) is None
    assert resolve_token(None, {}) is None


def test_an_unreadable_or_empty_token_file_is_named(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    empty = tmp_path / "empty"
    empty.write_text("\n  \n")
    with pytest.raises(TokenError, match="empty"):
        resolve_token(empty)
    with pytest.raises(TokenError, match="missing"):
        resolve_token(tmp_path / "missing")
    assert main(["client", "--token-file", str(tmp_path / "missing"), "status"]) == 2
    assert "missing" in capsys.readouterr().err


# -- no daemon ----------------------------------------------------------------------------------------------------
def test_connection_refused_says_where_it_tried_and_how_to_start_the_daemon(capsys: pytest.CaptureFixture[str]) -> None:
    url = f"http://127.0.0.1:{_free_port()}"
    with pytest.raises(DaemonUnreachable) as exc:
        DaemonClient(url).status()
    assert exc.value.status == 0 and url in str(exc.value) and "famhri serve" in str(exc.value)
    for action in (["status"], ["estop"], ["events", "--count", "1"], ["confirm", "i1", "no"]):
        assert main(["client", "--url", url, *action]) == 2
        err = capsys.readouterr().err
        assert url in err and "connection refused" in err and "famhri serve" in err and "Traceback" not in err


@pytest.mark.parametrize("url", ["127.0.0.1:8765", "ftp://host:1", "http://host:99999"])
def test_a_bad_url_is_a_usage_error(url: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["client", "--url", url, "status"]) == 2
    assert url in capsys.readouterr().err


# -- event stream and details -------------------------------------------------------------------------------------
def test_parse_sse_reads_types_multiline_data_comments_and_text() -> None:
    lines = [": keep-alive", "event: state", 'data: {"state": "idle"}', "", "event: ticks", "data: [1,", "data: 2]", "",
             "data: plain words\r\n", "\r\n", "event: empty", ""]
    assert list(parse_sse(lines)) == [Event("state", {"state": "idle"}), Event("ticks", [1, 2]),
                                      Event("message", "plain words")]


def test_describe_detail_names_the_fields_of_a_validation_error() -> None:
    detail = [{"loc": ["body", "look", 0], "msg": "Input should be a valid string"}, {"loc": [], "msg": "bad"}]
    assert describe_detail(detail) == "look.0: Input should be a valid string; bad"
    assert describe_detail("busy") == "busy"


def test_a_plan_file_may_be_an_llm_answer_and_bad_json_is_located(tmp_path: Path) -> None:
    answer = tmp_path / "answer.txt"
    answer.write_text('Here is the plan:\n```json\n{"steps": [{"action": "open_gripper"}]}\n```\n')
    assert json.loads(read_plan_text(str(answer))) == {"steps": [{"action": "open_gripper"}]}
    bad = tmp_path / "bad.json"
    bad.write_text('{"steps": [\n  {"action": "open_gripper",}\n]}')
    with pytest.raises(UsageError, match=r"bad\.json:2:"):
        read_plan_text(str(bad))
    with pytest.raises(UsageError, match="cannot read"):
        read_plan_text(str(tmp_path / "nope.json"))


# -- against a fake daemon ----------------------------------------------------------------------------------------
class FakeDaemon:
    """A standard-library HTTP server answering a few routes of the API contract; records what it received."""

    def __init__(self, token: str | None = None) -> None:
        self.token = token
        self.received: list[tuple[str, str, Any, str | None]] = []
        self.polls = 0
        fake = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, *args: Any) -> None:
                pass

            def _answer(self, status: int, body: Any, ctype: str = "application/json") -> None:
                data = (json.dumps(body) if ctype == "application/json" else body).encode()
                self.send_response(status)
                self.send_header("Content-Type", ctype)
                self.send_header("Content-Length", str(len(data)))
                self.end_headers()
                self.wfile.write(data)

            def _handle(self, method: str) -> None:
                n = int(self.headers.get("Content-Length") or 0)
                body = json.loads(self.rfile.read(n)) if n else None
                auth = self.headers.get("Authorization")
                fake.received.append((method, self.path, body, auth))
                if fake.token and self.path != "/status" and auth != f"Bearer {fake.token}":
                    return self._answer(401, {"detail": "missing or wrong bearer token"})
                self._answer(*fake.route(method, self.path, body))

            def do_GET(self) -> None:
                if self.path == "/events":
                    data = ('event: state\ndata: {"state": "idle"}\n\n: ping\n\n'
                            'event: ticks\ndata: {"count": 5}\n\n')
                    return self._answer(200, data, "text/event-stream")
                self._handle("GET")

            def do_POST(self) -> None:
                self._handle("POST")

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.server.server_address[1]}"
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)

    def route(self, method: str, path: str, body: Any) -> tuple[int, Any]:
        if (method, path) == ("GET", "/status"):
            return 200, {"state": "idle", "estopped": False, "interaction": None, "run": None, "scenario": "S3",
                         "seed": 1, "tick": 10, "ticks": {"count": 10, "missed_deadlines": 0}, "last_fault": None,
                         "estops": [{"received_tick": 3, "brake_tick": 4, "ticks": 1}], "uptime_s": 0.5}
        if (method, path) == ("POST", "/interactions"):
            return 202, {"id": "i1"}
        if (method, path) == ("GET", "/interactions/i1"):
            self.polls += 1
            stages = [{"name": "command", "ms": 12.5}, {"name": "fusion", "ms": 3.0, "target": 0}][: self.polls]
            question = {"text": "this one?", "object": "fruit_1", "target": 0} if self.polls == 2 else None
            done = self.polls >= 3
            if done:  # the final report's stages: one more, not at the end
                stages = [{"name": "command", "ms": 12.5}, {"name": "frames", "ms": 9.0, "target": 0},
                          {"name": "fusion", "ms": 3.0, "target": 0}]
            return 200, {"id": "i1", "state": "idle" if done else "confirming", "done": done, "question": question,
                         "stages": stages, "referred": ["fruit_1", "plate_2"], "confirmations": [], "plan": None,
                         "faults": [], "failure": None}
        if (method, path) == ("POST", "/interactions/i1/confirm"):
            return 409, {"detail": "no question is pending for interaction i1"}
        if (method, path) == ("POST", "/plans"):
            return 200, {"verified": False, "diagnostics": [{"code": "FAM101", "severity": "error",
                                                             "pointer": "/steps/0",
                                                             "message": "unknown object", "line": 1, "column": 12}]}
        return 404, {"detail": f"no route {method} {path}"}

    def __enter__(self) -> FakeDaemon:
        self.thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.server.shutdown()
        self.server.server_close()


@pytest.fixture
def fake() -> Iterator[FakeDaemon]:
    with FakeDaemon(token="t0ken") as daemon:
        yield daemon


def test_the_token_travels_as_a_bearer_header_on_one_connection(fake: FakeDaemon, monkeypatch: pytest.MonkeyPatch,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setenv("FAMHRI_TOKEN", "t0ken")
    assert main(["client", "--url", fake.url, "say", "put this on that plate", "--look", "fruit_1", "--look", "plate_2",
                 "--answers", "api", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == {"id": "i1"}
    method, path, body, auth = fake.received[-1]
    assert (method, path, auth) == ("POST", "/interactions", "Bearer t0ken")
    assert body == {"say": "put this on that plate", "look": ["fruit_1", "plate_2"], "answers": "api", "user_seed": 0}


def test_a_refusal_prints_the_detail_and_exits_1(fake: FakeDaemon, monkeypatch: pytest.MonkeyPatch,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.delenv("FAMHRI_TOKEN", raising=False)
    assert main(["client", "--url", fake.url, "estop"]) == 1
    assert "refused (401): missing or wrong bearer token" in capsys.readouterr().err
    monkeypatch.setenv("FAMHRI_TOKEN", "t0ken")
    assert main(["client", "--url", fake.url, "confirm", "i1", "yes"]) == 1
    assert "refused (409): no question is pending" in capsys.readouterr().err
    with pytest.raises(DaemonError) as exc:
        DaemonClient(fake.url, token="t0ken").request("GET", "/nowhere")
    assert exc.value.status == 404 and "no route" in str(exc.value)


def test_say_wait_prints_each_stage_once_and_the_question(fake: FakeDaemon, monkeypatch: pytest.MonkeyPatch,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr("famhri_rt.commands.client.POLL_S", 0.0)
    monkeypatch.setenv("FAMHRI_TOKEN", "t0ken")
    assert main(["client", "--url", fake.url, "say", "put this on that plate", "--look", "fruit_1", "--look",
                 "plate_2", "--answers", "api", "--wait"]) == 0
    out = capsys.readouterr().out
    assert out.count("command") == 1 and out.count("fusion") == 1 and out.count("frames") == 1
    assert "question: this one? [fruit_1] -> famhri client confirm i1 yes|no" in out
    assert "SUCCESS" in out


def test_a_plan_that_does_not_verify_prints_its_diagnostics(fake: FakeDaemon, tmp_path: Path,
                                                            monkeypatch: pytest.MonkeyPatch,
                                                            capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setenv("FAMHRI_TOKEN", "t0ken")
    plan = tmp_path / "p.json"
    plan.write_text('{"steps": [{"action": "pick", "target": "ghost"}]}')
    assert main(["client", "--url", fake.url, "plan", str(plan)]) == 1
    assert f"{plan}:1:12: FAM101 error [/steps/0]: unknown object" in capsys.readouterr().out
    assert fake.received[-1][2] == {"steps": [{"action": "pick", "target": "ghost"}]}


def test_status_works_without_a_token_and_events_stop_after_count(fake: FakeDaemon, monkeypatch: pytest.MonkeyPatch,
                                                                  capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.delenv("FAMHRI_TOKEN", raising=False)
    assert main(["client", "--url", fake.url, "status"]) == 0
    out = capsys.readouterr().out
    assert "state idle" in out and "worst 1 ticks" in out
    monkeypatch.setenv("FAMHRI_TOKEN", "t0ken")
    assert main(["client", "--url", fake.url, "events", "--count", "2", "--json"]) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert lines == [{"event": "state", "data": {"state": "idle"}}, {"event": "ticks", "data": {"count": 5}}]


def test_an_event_stream_that_ends_before_count_is_reported(fake: FakeDaemon,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["client", "--url", fake.url, "events", "--count", "5"]) == 2
    captured = capsys.readouterr()
    assert captured.out.splitlines()[0].startswith("state") and "after 2 of 5 events" in captured.err
