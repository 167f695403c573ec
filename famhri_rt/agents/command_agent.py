"""The command agent (SPEC.md step 2): words with timestamps in, the targets and their gaze windows out.

:meth:`CommandAgent.analyse` asks the backend, reads the answer in either
shape (:mod:`.command_answer`) and, when the answer cannot be read, asks again
with what was wrong, for at most ``max_calls`` calls in all. It never raises
for a bad answer or a failed call: the :class:`~.contracts.CommandOutcome`
then has no analysis and says why.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

from famhri_rt.gaze.words import Word

from .backend import AgentRequest, Backend
from .command_answer import Grounder, read_analysis
from .command_input import MAX_WORDS, is_text
from .contracts import CallRecord, CommandOutcome, CommandRequest, SpokenWord

#: Calls to the backend for one command, the first included (as for the planning agent).
MAX_CALLS = 4


def request_of(words: Sequence[Word | SpokenWord], categories: Sequence[str] | None = None) -> CommandRequest:
    """A :class:`CommandRequest` from reader words (or wire words) and optional scene categories."""
    ws = [w if isinstance(w, SpokenWord) else SpokenWord.of(w) for w in words]
    return CommandRequest(words=ws, categories=tuple(categories) if categories else None)


class CommandAgent:
    """Finds every physical target of a command, through one backend."""

    def __init__(self, backend: Backend, *, max_calls: int = MAX_CALLS, ground: Grounder | None = None) -> None:
        self.backend, self.max_calls, self.ground = backend, max_calls, ground

    def analyse(self, request: CommandRequest) -> CommandOutcome:
        """The analysis of ``request``, or the typed failure after ``max_calls`` calls."""
        t0 = time.perf_counter()
        calls: list[CallRecord] = []
        feedback: tuple[dict[str, object], ...] = ()
        previous: str | None = None
        error = "no call was made"
        categories = request.scene_categories()
        n = len(request.words)
        bad = next((k for k, w in enumerate(request.words) if not is_text(w.word)), None)
        if not n or n > MAX_WORDS or bad is not None:  # nothing to read, no spoken command, or not text
            error = ("the command has no words" if not n else f"the command has {n} words; at most {MAX_WORDS} are read"
                     if n > MAX_WORDS else f"word {bad} is not valid Unicode text (a lone surrogate)")
            return CommandOutcome(analysis=None, attempts=0, error=error, latency_ms=(time.perf_counter() - t0) * 1e3)
        for attempt in range(1, self.max_calls + 1):
            answer = self.backend.answer(AgentRequest("command", request, attempt, feedback, previous))
            calls.append(answer.record)
            if answer.text is None:
                error = f"the {answer.record.backend} backend gave no answer: {answer.error}"
                feedback = ()
                continue
            read = read_analysis(answer.text, request.words, categories, self.ground)
            if not isinstance(read, str):
                return CommandOutcome(analysis=read, attempts=attempt, calls=calls,
                                      latency_ms=(time.perf_counter() - t0) * 1e3)
            error, previous = f"the answer could not be read: {read}", answer.text
            feedback = ({"code": "ANSWER", "message": read},)
        return CommandOutcome(analysis=None, attempts=len(calls), error=error, calls=calls,
                              latency_ms=(time.perf_counter() - t0) * 1e3)
