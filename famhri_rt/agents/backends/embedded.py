"""The embedded backend: the offline command grammar and planner, no network, deterministic.

Both agents' answers are written as JSON text, so they take the same parsing,
verification and regeneration path as an LLM's:

- ``command``: the :class:`~famhri_rt.agents.language.reading.Reader`'s analysis
  (grammar + all-MiniLM-L6-v2 embeddings for unknown nouns and verbless clauses);
- ``plan``: :func:`~famhri_rt.agents.language.planner.compile_plan` of the
  command read again (memoised) and the request's analysis and referred objects.
  On a regeneration it answers the same plan: it is deterministic, so the agent
  ends in "no executable plan" with the verifier's diagnostics.

The model loads once per process when the backend is made (``model_load_s``
says how long it took). When it cannot be loaded, every answer is an error that
says how to install it.
"""

from __future__ import annotations

import json
import time

from ..backend import AgentRequest, Answer
from ..contracts import CallRecord, CommandRequest, PlanRequest
from ..language.embedder import Embedder, ModelUnavailable, shared_embedder
from ..language.planner import compile_plan
from ..language.reading import Reader
from ..text_words import words_from_text


class EmbeddedBackend:
    """Offline grammar + sentence embeddings for both agents."""

    name = "embedded"

    def __init__(self, embedder: Embedder | None = None) -> None:
        t0 = time.perf_counter()
        self.unavailable: str | None = None
        try:
            self.embedder = embedder or shared_embedder()
        except ModelUnavailable as exc:
            self.embedder, self.unavailable = None, str(exc)
        self.model_load_s = self.embedder.load_s if self.embedder is not None else None
        self.reader = Reader(self.embedder) if self.embedder is not None else None
        self.setup_s = time.perf_counter() - t0

    def _record(self, request: AgentRequest, t0: float, error: str | None = None) -> CallRecord:
        return CallRecord(backend=self.name, agent=request.agent, latency_ms=(time.perf_counter() - t0) * 1e3, error=error)

    def answer(self, request: AgentRequest) -> Answer:
        """The grammar's analysis or the planner's plan, as JSON text; an error Answer when the model is missing."""
        t0 = time.perf_counter()
        if self.reader is None:
            return Answer(None, self._record(request, t0, self.unavailable))
        inp = request.input
        try:
            if isinstance(inp, CommandRequest):
                reading = self.reader.read(inp.words, inp.scene_categories())
                text = reading.analysis.model_dump_json()
            else:
                assert isinstance(inp, PlanRequest)
                categories = tuple(sorted({o.category for o in inp.scene.objects})) or None
                reading = self.reader.read(words_from_text(inp.text), categories or ("cup", "fruit", "plate", "pawn"))
                text = json.dumps({"steps": compile_plan(inp, reading)})
        except Exception as exc:  # a grammar bug must not crash the caller: it is a failed call
            return Answer(None, self._record(request, t0, f"embedded agent failed: {type(exc).__name__}: {exc}"))
        return Answer(text, self._record(request, t0))
