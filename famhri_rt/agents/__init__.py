"""The two language agents of FAM-HRI (SPEC.md steps 2 and 8) over one backend interface.

- :class:`CommandAgent`: words with timestamps -> :class:`CommandAnalysis`
  (every physical target, its gaze word and window, category and kind);
- :class:`PlanningAgent`: command + analysis + referred objects + scene ->
  a verified plan (:class:`PlanOutcome`), regenerated from the verifier's
  diagnostics for at most 4 calls;
- backends (:func:`make_backend`): ``embedded`` (offline grammar + MiniLM
  sentence embeddings, the default), ``openai`` (any OpenAI-compatible
  chat-completions server), ``replay`` (recorded answers).
"""

from .backend import AgentRequest, Answer, Backend
from .backends import BACKENDS, make_backend
from .command_agent import CommandAgent, request_of
from .contracts import (DEFAULT_CATEGORIES, STUFF, TABLE, CallRecord, CommandAnalysis, CommandOutcome,
                        CommandRequest, PlanOutcome, PlanRequest, Referred, SpokenWord, TargetMention)
from .planning_agent import NO_EXECUTABLE_PLAN, PlanningAgent

__all__ = [
    "AgentRequest", "Answer", "Backend", "BACKENDS", "make_backend", "CommandAgent", "request_of",
    "DEFAULT_CATEGORIES", "STUFF", "TABLE", "CallRecord", "CommandAnalysis", "CommandOutcome", "CommandRequest",
    "PlanOutcome", "PlanRequest", "Referred", "SpokenWord", "TargetMention", "NO_EXECUTABLE_PLAN", "PlanningAgent",
]
