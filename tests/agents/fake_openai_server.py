"""A fake OpenAI chat-completions service for the backend tests: a real HTTP server on 127.0.0.1.

It stands in for a remote LLM service. :class:`FakeOpenAIServer` listens on a
port the OS picks, speaks the chat-completions wire format at
``POST /v1/chat/completions`` and answers from a script, one item per request:

- a string: a 200 answer with that assistant content (usage counts words);
- :class:`Reply`: content, HTTP status (an error body for status >= 400),
  a delay (s) before answering, extra headers.

``reject_response_format=True`` makes it answer HTTP 400 "response_format is not
supported" to every request that carries ``response_format``, without using a
script item, as some local servers do. When the script is used up it answers
HTTP 400 "script exhausted". Every request body (parsed JSON) and its headers
are kept in :attr:`FakeOpenAIServer.requests` and :attr:`FakeOpenAIServer.headers`.
"""

from __future__ import annotations

import json
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any


@dataclass(frozen=True)
class Reply:
    """One scripted answer: assistant content, or an HTTP error, after an optional delay."""

    content: str | None = None
    status: int = 200
    delay_s: float = 0.0
    headers: dict[str, str] = field(default_factory=dict)
    message: str = "fake server error"


def _completion(body: dict[str, Any], content: str | None, n: int) -> dict[str, Any]:
    prompt = sum(len(str(m.get("content", "")).split()) for m in body.get("messages", []))
    completion = len((content or "").split())
    return {"id": f"chatcmpl-fake-{n}", "object": "chat.completion", "created": int(time.time()),
            "model": body.get("model", "?"),
            "choices": [{"index": 0, "message": {"role": "assistant", "content": content, "refusal": None},
                         "finish_reason": "stop", "logprobs": None}],
            "usage": {"prompt_tokens": prompt, "completion_tokens": completion, "total_tokens": prompt + completion}}


def _error(message: str, param: str | None = None) -> dict[str, Any]:
    return {"error": {"message": message, "type": "invalid_request_error", "param": param, "code": None}}


class FakeOpenAIServer:
    """The fake service (see the module docstring); use as a context manager."""

    def __init__(self, script: list[str | Reply] | None = None, *, reject_response_format: bool = False) -> None:
        self.script: deque[str | Reply] = deque(script or [])
        self.reject_response_format = reject_response_format
        self.requests: list[dict[str, Any]] = []
        self.headers: list[dict[str, str]] = []
        self._lock = threading.Lock()
        self._httpd = ThreadingHTTPServer(("127.0.0.1", 0), self._handler())
        self._httpd.daemon_threads = True
        self._httpd.block_on_close = False
        self._thread = threading.Thread(target=self._httpd.serve_forever, kwargs={"poll_interval": 0.02},
                                        name="fake-openai-server", daemon=True)

    @property
    def port(self) -> int:
        """The port the OS picked."""
        return int(self._httpd.server_address[1])

    @property
    def base_url(self) -> str:
        """What the client's ``base_url`` is."""
        return f"http://127.0.0.1:{self.port}/v1"

    def push(self, *items: str | Reply) -> None:
        """Append answers to the script."""
        with self._lock:
            self.script.extend(items)

    def __enter__(self) -> FakeOpenAIServer:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._httpd.shutdown()
        self._httpd.server_close()

    def _next(self, body: dict[str, Any], headers: dict[str, str]) -> tuple[Reply, int]:
        with self._lock:
            self.requests.append(body)
            self.headers.append(headers)
            n = len(self.requests)
            if self.reject_response_format and "response_format" in body:
                return Reply(status=400, message="response_format json_schema is not supported by this server"), n
            if not self.script:
                return Reply(status=400, message="fake server: script exhausted"), n
            item = self.script.popleft()
        return (Reply(content=item) if isinstance(item, str) else item), n

    def _handler(self) -> type[BaseHTTPRequestHandler]:
        server = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, format: str, *args: Any) -> None:  # quiet
                pass

            def _send(self, status: int, payload: dict[str, Any], headers: dict[str, str]) -> None:
                data = json.dumps(payload).encode()
                try:
                    self.send_response(status)
                    self.send_header("Content-Type", "application/json")
                    self.send_header("Content-Length", str(len(data)))
                    for k, v in headers.items():
                        self.send_header(k, v)
                    self.end_headers()
                    self.wfile.write(data)
                except (BrokenPipeError, ConnectionResetError):  # the client gave up (timeout)
                    pass

            def do_POST(self) -> None:
                length = int(self.headers.get("Content-Length", "0"))
                raw = self.rfile.read(length)
                if self.path.rstrip("/") != "/v1/chat/completions":
                    self._send(404, _error(f"no route {self.path}"), {})
                    return
                body = json.loads(raw or b"{}")
                reply, n = server._next(body, {k.lower(): v for k, v in self.headers.items()})
                if reply.delay_s:
                    time.sleep(reply.delay_s)
                if reply.status >= 400:
                    param = "response_format" if "response_format" in reply.message else None
                    self._send(reply.status, _error(reply.message, param), reply.headers)
                else:
                    self._send(200, _completion(body, reply.content, n), reply.headers)

        return Handler
