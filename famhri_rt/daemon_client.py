"""A small typed client of the ``famhri serve`` HTTP API (standard library only).

    client = DaemonClient("http://127.0.0.1:8765", token=resolve_token(None))
    client.status()["state"]                      # "idle", "interacting", ...
    run = client.plan({"steps": [...]})           # {"verified": true, "run": "r1"} or the diagnostics
    for event in client.events():                 # the server-sent events, as Event(type, data)
        ...

One :class:`DaemonClient` holds one keep-alive HTTP/1.1 connection
(:mod:`http.client`) and reopens it when the daemon closed it; it is not
thread-safe, so give each thread its own client. The event stream opens a
connection of its own.

Errors (never a bare traceback of the transport):

- the daemon answered with a status of 400 or more: :class:`DaemonError` with
  that status and the body's ``detail`` (the daemon's errors are JSON
  ``{"detail": ...}``; another body is kept as text);
- the daemon could not be reached, or did not answer within the timeout:
  :class:`DaemonUnreachable` (a :class:`DaemonError` of status 0) whose message
  says where it tried and that ``famhri serve`` starts the daemon.

Token: :func:`resolve_token` reads ``--token-file`` first, else the environment
variable ``FAMHRI_TOKEN``; with a token every request carries
``Authorization: Bearer TOKEN``.
"""

from __future__ import annotations

import http.client
import json
import os
import socket
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from urllib.parse import quote, urlsplit

#: Where ``famhri serve`` listens unless told otherwise.
DEFAULT_URL = "http://127.0.0.1:8765"
#: The environment variable that holds the token when no token file is given.
TOKEN_ENV = "FAMHRI_TOKEN"
#: Seconds a request may take before the daemon counts as not answering.
DEFAULT_TIMEOUT_S = 10.0


class DaemonError(Exception):
    """The daemon refused a request (``status`` >= 400) or could not be reached (``status`` 0)."""

    def __init__(self, status: int, detail: Any) -> None:
        self.status = status
        self.detail = detail
        super().__init__(f"{status}: {describe_detail(detail)}" if status else describe_detail(detail))


class DaemonUnreachable(DaemonError):
    """No answer from the daemon: nothing listens at the URL, the connection broke, or it timed out."""

    def __init__(self, url: str, reason: str) -> None:
        self.url = url
        self.reason = reason
        super().__init__(0, f"cannot reach the daemon at {url} ({reason}); `famhri serve` starts it")


class TokenError(ValueError):
    """The token file cannot be read or holds no token."""


def describe_detail(detail: Any) -> str:
    """A ``detail`` as one readable line: a string as it is; FastAPI's list of field errors as ``field: message``."""
    if isinstance(detail, str):
        return detail
    if isinstance(detail, list) and all(isinstance(d, dict) for d in detail):
        parts = []
        for d in detail:
            loc = ".".join(str(x) for x in d.get("loc", []) if x != "body")
            parts.append(f"{loc}: {d.get('msg', d)}" if loc else str(d.get("msg", d)))
        return "; ".join(parts)
    return json.dumps(detail)


def resolve_token(token_file: str | Path | None, environ: Mapping[str, str] | None = None) -> str | None:
    """The bearer token: the first line of ``token_file`` if given (it wins), else ``$FAMHRI_TOKEN``, else ``None``.

    Surrounding whitespace is dropped. Raises :class:`TokenError` naming the
    file when it cannot be read or is empty; an empty variable counts as unset.
    """
    if token_file is not None:
        try:
            text = Path(token_file).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise TokenError(f"cannot read the token file {str(token_file)!r}: {exc}") from None
        token = text.strip().splitlines()[0].strip() if text.strip() else ""
        if not token:
            raise TokenError(f"the token file {str(token_file)!r} is empty")
        return token
    value = (os.environ if environ is None else environ).get(TOKEN_ENV, "").strip()
    return value or None


@dataclass(frozen=True)
class Event:
    """One server-sent event: its ``event:`` type (``message`` when none is given) and its decoded ``data:`` JSON."""

    type: str
    data: Any


def parse_sse(lines: Iterable[str]) -> Iterator[Event]:
    """Server-sent events from the stream's lines (with or without line ends).

    An event is ``event:`` and ``data:`` fields ended by a blank line; several
    ``data:`` lines join with newlines; ``:`` lines are comments (keep-alives);
    ``id:`` and ``retry:`` are ignored. Data that is not JSON is kept as text.
    """
    kind, data = "", []
    for raw in lines:
        line = raw.rstrip("\r\n")
        if not line:
            if data:
                text = "\n".join(data)
                try:
                    value: Any = json.loads(text)
                except ValueError:
                    value = text
                yield Event(kind or "message", value)
            kind, data = "", []
            continue
        if line.startswith(":"):
            continue
        name, _, value_text = line.partition(":")
        value_text = value_text[1:] if value_text.startswith(" ") else value_text
        if name == "event":
            kind = value_text
        elif name == "data":
            data.append(value_text)


class DaemonClient:
    """Typed calls of the daemon's routes over one keep-alive connection (see the module docstring)."""

    def __init__(self, url: str = DEFAULT_URL, token: str | None = None, timeout_s: float = DEFAULT_TIMEOUT_S) -> None:
        parts = urlsplit(url)
        if parts.scheme not in ("http", "https") or not parts.hostname:
            raise ValueError(f"--url {url!r}: expected http://HOST:PORT")
        try:
            port = parts.port
        except ValueError:
            raise ValueError(f"--url {url!r}: the port is not a number in 0-65535") from None
        self.url = url.rstrip("/")
        self.token = token
        self.timeout_s = timeout_s
        self._https = parts.scheme == "https"
        self._host = parts.hostname
        self._port = port
        self._prefix = parts.path.rstrip("/")
        self._conn: http.client.HTTPConnection | None = None

    # -- transport ---------------------------------------------------------------------------------------------
    def _connect(self, timeout_s: float | None) -> http.client.HTTPConnection:
        cls = http.client.HTTPSConnection if self._https else http.client.HTTPConnection
        return cls(self._host, self._port, timeout=timeout_s)

    def _headers(self, body: bytes | None) -> dict[str, str]:
        headers = {"Accept": "application/json"}
        if body is not None:
            headers["Content-Type"] = "application/json"
        if self.token:
            headers["Authorization"] = f"Bearer {self.token}"
        return headers

    def request(self, method: str, path: str, body: Any = None, raw: bytes | None = None) -> Any:
        """``method path`` with ``body`` as JSON (``None``: no body) or ``raw`` JSON bytes; returns the decoded answer.

        Raises :class:`DaemonError` for a status >= 400 and :class:`DaemonUnreachable`
        when there is no answer. A request on a connection the daemon had closed
        while idle is sent once more on a new one.
        """
        data = raw if raw is not None else (None if body is None else json.dumps(body).encode("utf-8"))
        for attempt in (0, 1):
            fresh = self._conn is None
            if self._conn is None:
                self._conn = self._connect(self.timeout_s)
            try:
                self._conn.request(method, self._prefix + path, body=data, headers=self._headers(data))
                response = self._conn.getresponse()
                raw = response.read()
            except (http.client.RemoteDisconnected, ConnectionResetError, BrokenPipeError) as exc:
                self.close()
                if attempt == 0 and not fresh:
                    continue  # the idle keep-alive connection was closed by the daemon
                raise DaemonUnreachable(self.url, f"the connection broke: {exc or type(exc).__name__}") from None
            except (TimeoutError, socket.timeout):
                self.close()
                raise DaemonUnreachable(self.url, f"no answer within {self.timeout_s:g} s") from None
            except ConnectionRefusedError:
                self.close()
                raise DaemonUnreachable(self.url, "connection refused") from None
            except (OSError, http.client.HTTPException) as exc:
                self.close()
                raise DaemonUnreachable(self.url, str(exc) or type(exc).__name__) from None
            if response.will_close:
                self.close()
            return _decode(response.status, raw)
        raise AssertionError("unreachable")  # pragma: no cover

    def close(self) -> None:
        """Close the keep-alive connection (the next request opens a new one)."""
        if self._conn is not None:
            self._conn.close()
            self._conn = None

    def __enter__(self) -> DaemonClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- routes ------------------------------------------------------------------------------------------------
    def status(self) -> dict[str, Any]:
        """``GET /status``: state, e-stop, current interaction and run, tick statistics, last fault, e-stops."""
        return self.request("GET", "/status")

    def scene(self) -> dict[str, Any]:
        """``GET /scene``: the daemon's current scene JSON (ids, categories, poses)."""
        return self.request("GET", "/scene")

    def say(self, text: str, look: list[str], answers: str = "user", user_seed: int = 0) -> str:
        """``POST /interactions`` for the synthetic user; returns the interaction's id."""
        body = {"say": text, "look": list(look), "answers": answers, "user_seed": user_seed}
        return str(self.request("POST", "/interactions", body)["id"])

    def replay_recording(self, path: str) -> str:
        """``POST /interactions`` from a recording or episode folder on the daemon's disk; returns the id."""
        return str(self.request("POST", "/interactions", {"recording": path})["id"])

    def interaction(self, interaction_id: str) -> dict[str, Any]:
        """``GET /interactions/{id}``: the interaction's report so far, ``state``, ``done`` and ``question``."""
        return self.request("GET", f"/interactions/{_segment(interaction_id)}")

    def confirm(self, interaction_id: str, answer: str) -> Any:
        """``POST /interactions/{id}/confirm`` with ``yes`` or ``no``."""
        if answer not in ("yes", "no"):
            raise ValueError(f"answer {answer!r}: expected yes or no")
        return self.request("POST", f"/interactions/{_segment(interaction_id)}/confirm", {"answer": answer})

    def cancel(self, interaction_id: str) -> Any:
        """``POST /interactions/{id}/cancel``: stop the interaction (the arm brakes to rest)."""
        return self.request("POST", f"/interactions/{_segment(interaction_id)}/cancel")

    def plan(self, document: Any) -> dict[str, Any]:
        """``POST /plans``: ``{"verified": true, "run": id}`` or ``{"verified": false, "diagnostics": [...]}``."""
        return self.request("POST", "/plans", document)

    def plan_text(self, text: str) -> dict[str, Any]:
        """``POST /plans`` with the plan's JSON text as it is (diagnostics' lines and columns are then the file's)."""
        return self.request("POST", "/plans", raw=text.encode("utf-8"))

    def run(self, run_id: str) -> dict[str, Any]:
        """``GET /runs/{id}``: a plan run's state, steps done, faults and metrics."""
        return self.request("GET", f"/runs/{_segment(run_id)}")

    def estop(self) -> dict[str, Any]:
        """``POST /estop``: ``{"estopped": true, "received_tick": N}``."""
        return self.request("POST", "/estop")

    def reset(self) -> Any:
        """``POST /reset``: clear the e-stop (409 while the arm still moves)."""
        return self.request("POST", "/reset")

    def scene_reset(self, scenario: str | None = None, seed: int | None = None) -> Any:
        """``POST /scene/reset``: rebuild the scenario and seed (the daemon's own when left out)."""
        body = {k: v for k, v in (("scenario", scenario), ("seed", seed)) if v is not None}
        return self.request("POST", "/scene/reset", body)

    def episodes(self) -> list[Any]:
        """``GET /episodes``: the complete stored episodes."""
        return list(self.request("GET", "/episodes").get("episodes", []))

    def episode(self, episode_id: str) -> dict[str, Any]:
        """``GET /episodes/{id}``."""
        return self.request("GET", f"/episodes/{_segment(episode_id)}")

    def events(self, timeout_s: float | None = None) -> Iterator[Event]:
        """``GET /events`` as :class:`Event` values, on a connection of its own, until the daemon ends the stream.

        ``timeout_s`` bounds the wait for each chunk (``None``: wait forever; the
        daemon sends tick statistics once a second). Closing the iterator closes
        the connection.
        """
        conn = self._connect(timeout_s if timeout_s is not None else self.timeout_s)
        try:
            try:
                headers = self._headers(None)
                headers["Accept"] = "text/event-stream"
                conn.request("GET", self._prefix + "/events", headers=headers)
                response = conn.getresponse()
            except ConnectionRefusedError:
                raise DaemonUnreachable(self.url, "connection refused") from None
            except (OSError, http.client.HTTPException) as exc:
                raise DaemonUnreachable(self.url, str(exc) or type(exc).__name__) from None
            if response.status >= 400:
                _decode(response.status, response.read())
            if conn.sock is not None:
                conn.sock.settimeout(timeout_s)
            try:
                yield from parse_sse(line.decode("utf-8", "replace") for line in response)
            except (TimeoutError, socket.timeout):
                raise DaemonUnreachable(self.url, f"no event within {timeout_s:g} s") from None
            except (OSError, http.client.HTTPException) as exc:
                raise DaemonUnreachable(self.url, f"the event stream broke: {exc or type(exc).__name__}") from None
        finally:
            conn.close()


def _segment(value: str) -> str:
    """An id as one path segment (``/`` and other reserved characters escaped)."""
    return quote(str(value), safe="")


def _decode(status: int, raw: bytes) -> Any:
    """The JSON body of an answer; raises :class:`DaemonError` for a status >= 400."""
    text = raw.decode("utf-8", "replace")
    try:
        body: Any = json.loads(text) if text.strip() else None
    except ValueError:
        body = text
    if status >= 400:
        detail = body.get("detail", body) if isinstance(body, dict) else (body or f"HTTP {status}")
        raise DaemonError(status, detail)
    return body
