"""One interface for every language backend: a request in, an answer's text out.

The agents (:mod:`.command_agent`, :mod:`.planning_agent`) own the parsing,
the verification and the regeneration; a backend only answers. So the same
code path reads what GPT-4o, a local vLLM server, the embedded offline agent
or a recorded replay wrote:

- :class:`AgentRequest`: which agent asks, its typed input, the attempt number
  (1-based) and, on a regeneration, the diagnostics of the previous answer;
- :class:`Answer`: the text the backend wrote (``None`` when the call failed,
  with ``error`` saying why) and the :class:`~.contracts.CallRecord` of the call.

A backend never raises for a failed call: a timeout, an HTTP error or a
missing recording is an :class:`Answer` with ``text=None``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol, Union

from .contracts import CallRecord, CommandRequest, PlanRequest

AgentName = Literal["command", "plan"]


@dataclass(frozen=True)
class AgentRequest:
    """What one agent asks of a backend on one attempt."""

    agent: AgentName
    input: Union[CommandRequest, PlanRequest]
    attempt: int = 1
    feedback: tuple[dict[str, Any], ...] = ()
    previous: str | None = None  # the previous answer's text, on a regeneration

    def payload(self) -> dict[str, Any]:
        """The request as plain JSON (the key of a recording; the scene included)."""
        return {"agent": self.agent, "input": self.input.model_dump(mode="json"), "attempt": self.attempt,
                "feedback": list(self.feedback)}

    def key(self) -> str:
        """Canonical JSON of :meth:`payload`, for matching recorded answers."""
        return json.dumps(self.payload(), sort_keys=True, separators=(",", ":"))


@dataclass(frozen=True)
class Answer:
    """A backend's answer to one request: its text, or ``None`` with the error."""

    text: str | None
    record: CallRecord
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def error(self) -> str | None:
        """Why the call gave no text (``None`` when it did)."""
        return self.record.error


class Backend(Protocol):
    """A language backend: ``embedded``, ``openai`` or ``replay``."""

    name: str

    def answer(self, request: AgentRequest) -> Answer:
        """The backend's answer to ``request``; never raises for a failed call."""
        ...
