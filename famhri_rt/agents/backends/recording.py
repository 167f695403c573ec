"""A backend that remembers every call of the backend it wraps, for an episode's ``agents.jsonl``.

:class:`RecordingBackend` answers exactly as ``inner`` does and keeps each
(request, answer) pair in order; :meth:`lines` gives them in the ``replay``
backend's format (:func:`.replay.recording_line`: no API key in it), so an
episode's agents can be replayed deterministically. :meth:`clear` starts a new
interaction.
"""

from __future__ import annotations

from typing import Any

from ..backend import AgentRequest, Answer, Backend
from .replay import recording_line


class RecordingBackend:
    """``inner`` with a memory of its calls."""

    def __init__(self, inner: Backend) -> None:
        self.inner = inner
        self.name = inner.name
        self.calls: list[tuple[AgentRequest, Answer]] = []

    def __getattr__(self, attr: str) -> Any:  # model_load_s, unavailable, ... of the inner backend
        return getattr(self.inner, attr)

    def answer(self, request: AgentRequest) -> Answer:
        """The inner backend's answer, remembered."""
        answer = self.inner.answer(request)
        self.calls.append((request, answer))
        return answer

    def lines(self) -> list[dict[str, Any]]:
        """The calls so far, one replay-format object each."""
        return [recording_line(r, a) for r, a in self.calls]

    def clear(self) -> None:
        """Forget the calls (a new interaction starts)."""
        self.calls.clear()
