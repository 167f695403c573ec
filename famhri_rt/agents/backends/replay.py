"""The ``replay`` backend: answers recorded earlier, matched by request.

A recording is a JSONL file, one call per line::

    {"request": <AgentRequest.payload()>, "answer": "<text>" | null, "error": "...", "record": {...}}

``error`` (why a recorded call gave no text) and ``record`` (the recorded
:class:`~famhri_rt.agents.contracts.CallRecord`) are optional; a line may carry
``"key"`` (the canonical JSON of the request) too, or instead of ``request``.
:func:`write_recording` appends such lines; the ``openai`` backend uses it for
its ``record_to`` option.

A request is matched by :meth:`~famhri_rt.agents.backend.AgentRequest.key`
(the agent, the input with the scene, the attempt and the feedback). Identical
requests recorded several times are answered in recorded order; once they are
used up, the last one is given again. An unmatched request is an
:class:`~famhri_rt.agents.backend.Answer` with ``text=None`` and an error
naming the file; :meth:`ReplayBackend.answer` never raises.

A file that cannot be read, or a line that is not such an object, raises
:class:`~famhri_rt.agents.errors.AgentConfigError` naming the file and line,
when the backend is built.
"""

from __future__ import annotations

import json
import threading
import time
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..backend import AgentRequest, Answer
from ..contracts import CallRecord
from ..errors import AgentConfigError

_WRITE_LOCK = threading.Lock()


def canonical_key(payload: Any) -> str:
    """Canonical JSON of a request payload, as :meth:`AgentRequest.key` writes it."""
    return json.dumps(payload, sort_keys=True, separators=(",", ":"))


def recording_line(request: AgentRequest, answer: Answer) -> dict[str, Any]:
    """The JSON object of one recorded call."""
    line: dict[str, Any] = {"request": request.payload(), "answer": answer.text}
    if answer.error is not None:
        line["error"] = answer.error
    line["record"] = answer.record.model_dump(mode="json")
    return line


def write_recording(path: str | Path, request: AgentRequest, answer: Answer) -> None:
    """Append the call ``request`` -> ``answer`` to the JSONL file ``path`` (created with its folder)."""
    p = Path(path)
    text = json.dumps(recording_line(request, answer), ensure_ascii=False, separators=(",", ":")) + "\n"
    with _WRITE_LOCK:
        p.parent.mkdir(parents=True, exist_ok=True)
        with p.open("a", encoding="utf-8") as f:
            f.write(text)


@dataclass(frozen=True)
class Recorded:
    """One recorded answer: its text (or ``None``), the recorded error, and the line it came from."""

    text: str | None
    error: str | None
    line: int


def _entry(value: Any, where: str, line: int) -> tuple[str, Recorded]:
    if not isinstance(value, dict):
        raise AgentConfigError(f"{where}: expected a JSON object with 'request' and 'answer'")
    if "request" in value:
        if not isinstance(value["request"], dict):
            raise AgentConfigError(f"{where}: 'request' must be an object (an AgentRequest payload)")
        key = canonical_key(value["request"])
    elif isinstance(value.get("key"), str):
        key = value["key"]
    else:
        raise AgentConfigError(f"{where}: the line needs 'request' (an AgentRequest payload) or 'key'")
    if "answer" not in value:
        raise AgentConfigError(f"{where}: the line needs 'answer' (a string, or null for a failed call)")
    text, error = value["answer"], value.get("error")
    if text is not None and not isinstance(text, str):
        raise AgentConfigError(f"{where}: 'answer' must be a string or null, got {type(text).__name__}")
    if error is not None and not isinstance(error, str):
        raise AgentConfigError(f"{where}: 'error' must be a string, got {type(error).__name__}")
    return key, Recorded(text, error, line)


def read_recording(path: str | Path) -> dict[str, list[Recorded]]:
    """The recorded answers of ``path`` by request key, in file order; raises :class:`AgentConfigError`."""
    p = Path(path)
    try:
        lines = p.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise AgentConfigError(f"cannot read the replay file {p}: {exc}") from None
    out: dict[str, list[Recorded]] = defaultdict(list)
    for n, raw in enumerate(lines, start=1):
        if not raw.strip():
            continue
        where = f"{p}:{n}"
        try:
            value = json.loads(raw)
        except json.JSONDecodeError as exc:
            raise AgentConfigError(f"{where}: invalid JSON at column {exc.colno}: {exc.msg}") from None
        key, rec = _entry(value, where, n)
        out[key].append(rec)
    return dict(out)


class ReplayBackend:
    """Answers from a recording (see the module docstring); never raises in :meth:`answer`."""

    name = "replay"

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._answers = read_recording(self.path)
        self._next: dict[str, int] = defaultdict(int)
        self._lock = threading.Lock()

    def __len__(self) -> int:
        """How many recorded answers the file holds."""
        return sum(len(v) for v in self._answers.values())

    def answer(self, request: AgentRequest) -> Answer:
        """The next recorded answer to ``request``, or ``text=None`` saying that none was recorded."""
        t0 = time.perf_counter()
        key = request.key()
        with self._lock:
            found = self._answers.get(key)
            rec = None
            if found:
                i = self._next[key]
                rec = found[min(i, len(found) - 1)]
                self._next[key] = i + 1
        if rec is None:
            error: str | None = (f"no recorded answer for this {request.agent} request (attempt {request.attempt}) "
                                 f"in {self.path}")
            text = None
        else:
            text = rec.text
            error = None if text is not None else (rec.error or f"the recorded call at {self.path}:{rec.line} gave no answer")
        record = CallRecord(backend=self.name, agent=request.agent, latency_ms=(time.perf_counter() - t0) * 1e3,
                            error=error)
        return Answer(text=text, record=record, extra={"line": rec.line} if rec else {})
