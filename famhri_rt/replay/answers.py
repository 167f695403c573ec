"""The agents' recorded answers of an episode, given again: exactly by request, else by agent and attempt order.

A replay starts from the episode's stored MuJoCo state, so on the same
machine and MuJoCo version every request the agents make is byte for byte
the recorded one and the :class:`~famhri_rt.agents.backends.replay.ReplayBackend`
matches it by its key (agent, input with the scene, attempt, feedback). When
the scene differs by numeric noise (another MuJoCo build, another CPU's
floating point), the key misses. Then a request is matched *by order*: the
first recorded call not given yet of the same agent and attempt, provided the
two requests have the same structure (keys, list lengths, strings, booleans)
and every number differs by at most

    |a - b| <= abs_tol + rel_tol |b|,   abs_tol = 2e-3, rel_tol = 1e-3

(scene positions and sizes in m and yaw in rad: 2 mm / 2 mrad; word times
in s: 2 ms; image boxes in px, so a box 1 px off does not match). A request
that matches neither is answered ``text=None`` with an error saying so, as an
unrecorded call of the replay backend is; the agent then fails, and the
replay reports the difference. Each call's way of matching is kept in
:attr:`EpisodeAnswers.matches`. :meth:`EpisodeAnswers.answer` never raises.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from famhri_rt.agents.backend import AgentRequest, Answer
from famhri_rt.agents.backends.replay import ReplayBackend, canonical_key
from famhri_rt.agents.contracts import CallRecord

ABS_TOL = 2e-3
REL_TOL = 1e-3

How = Literal["exact", "by_order", "missing"]


@dataclass(frozen=True)
class Match:
    """How one request was answered: ``how``, the recorded line (1-based, 0 for none), the largest numeric
    difference to it (0 for exact), and why an order match failed."""

    agent: str
    attempt: int
    how: How
    line: int
    max_diff: float = 0.0
    reason: str = ""

    def to_json(self) -> dict[str, Any]:
        """For ``famhri replay --json``."""
        return {"agent": self.agent, "attempt": self.attempt, "how": self.how, "line": self.line,
                "max_diff": self.max_diff, **({"reason": self.reason} if self.reason else {})}


def numeric_diff(a: Any, b: Any, path: str = "") -> tuple[float, str]:
    """The largest ``|a - b|`` over the numbers of two JSON values and ``""``; or ``inf`` and where they differ
    in structure (see the module docstring), or where a number is out of the tolerance."""
    if isinstance(a, bool) or isinstance(b, bool) or a is None or b is None or isinstance(a, str) or isinstance(b, str):
        return (0.0, "") if a == b else (math.inf, f"{path or '/'}: {a!r} != {b!r}")
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        d = abs(float(a) - float(b))
        if d > ABS_TOL + REL_TOL * abs(float(b)):
            return math.inf, f"{path or '/'}: {a!r} vs {b!r}"
        return d, ""
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            return math.inf, f"{path or '/'}: keys {sorted(a)} != {sorted(b)}"
        worst = 0.0
        for k in a:
            d, why = numeric_diff(a[k], b[k], f"{path}/{k}")
            if why:
                return d, why
            worst = max(worst, d)
        return worst, ""
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return math.inf, f"{path or '/'}: {len(a)} items != {len(b)}"
        worst = 0.0
        for i, (x, y) in enumerate(zip(a, b)):
            d, why = numeric_diff(x, y, f"{path}/{i}")
            if why:
                return d, why
            worst = max(worst, d)
        return worst, ""
    return math.inf, f"{path or '/'}: {type(a).__name__} != {type(b).__name__}"


class EpisodeAnswers:
    """A backend over an episode's ``agents.jsonl`` (see the module docstring)."""

    name = "replay"

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.exact = ReplayBackend(self.path)  # validates the file (AgentConfigError naming file and line)
        self.calls: list[tuple[int, dict[str, Any], dict[str, Any]]] = []  # (line, request payload, line object)
        for n, raw in enumerate(self.path.read_text(encoding="utf-8").splitlines(), start=1):
            if raw.strip():
                value = json.loads(raw)
                self.calls.append((n, value["request"] if isinstance(value.get("request"), dict) else {}, value))
        # a line may hold only the request's key (the replay backend's format): it can match exactly only
        self.keys = {n: canonical_key(value["request"]) if isinstance(value.get("request"), dict) else value["key"]
                     for n, _, value in self.calls}
        self.given: set[int] = set()
        self.matches: list[Match] = []

    def answer(self, request: AgentRequest) -> Answer:
        """The recorded answer to ``request``: exact, else by order within the tolerance, else none."""
        key = request.key()
        for n, payload, value in self.calls:
            if n not in self.given and self.keys[n] == key:
                return self._give(request, n, value, "exact", 0.0)
        reason = "no recorded call of this agent and attempt left"
        for n, payload, value in self.calls:
            if n in self.given or not payload or payload.get("agent") != request.agent or \
                    payload.get("attempt") != request.attempt:
                continue
            diff, why = numeric_diff(request.payload(), payload)
            if not why:
                return self._give(request, n, value, "by_order", diff)
            reason = f"line {n} differs: {why}"
            break
        self.matches.append(Match(request.agent, request.attempt, "missing", 0, reason=reason))
        error = (f"no recorded answer for this {request.agent} request (attempt {request.attempt}) in {self.path}: "
                 f"{reason}")
        return Answer(text=None, record=CallRecord(backend=self.name, agent=request.agent, latency_ms=0.0, error=error))

    def _give(self, request: AgentRequest, n: int, value: dict[str, Any], how: How, diff: float) -> Answer:
        self.given.add(n)
        self.matches.append(Match(request.agent, request.attempt, how, n, diff))
        text = value.get("answer")
        error = None if text is not None else (value.get("error") or
                                               f"the recorded call at {self.path}:{n} gave no answer")
        record = CallRecord(backend=self.name, agent=request.agent, latency_ms=0.0, error=error)
        return Answer(text=text, record=record, extra={"line": n})
