"""The planning agent (SPEC.md step 8) with regeneration from the verifier's diagnostics.

Every answer goes through :func:`famhri_rt.dsl.analysis.analyse` with the
request's scene; with ``kinematic`` on (the default, for execution) the
reachability pass FAM401-404 (:class:`~famhri_rt.skills.reachability.ReachabilityCheck`)
runs too, once the static checks are clean. An answer is asked for again, with
its diagnostics (code, JSON pointer, message, hint), when it has an error or
the warning FAM209 (a put never followed by ``open_gripper``); other warnings
do not cost a call. After ``max_calls`` calls in all the outcome is the typed
failure "no executable plan" with the last diagnostics.

Never raises for a bad answer: unreadable text, wrong parameter order, unknown
objects and a plan that never releases end as diagnostics and another try.
"""

from __future__ import annotations

import time
from typing import Any

from famhri_rt.dsl.analysis import Analysis, analyse
from famhri_rt.dsl.diagnostics import Diagnostic

from .backend import AgentRequest, Backend
from .contracts import CallRecord, PlanOutcome, PlanRequest

#: Planning calls for one command, the first included (SPEC.md step 6: then tell the user).
MAX_CALLS = 4

#: Warnings that are worth a new call: the paper's "never opens the gripper after placing".
REGENERATE_ON_WARNINGS = frozenset({"FAM209"})

NO_EXECUTABLE_PLAN = "no executable plan"


def needs_regeneration(diagnostics: list[Diagnostic]) -> bool:
    """True when a diagnostic is an error or a warning in :data:`REGENERATE_ON_WARNINGS`."""
    return any(d.is_error or d.code in REGENERATE_ON_WARNINGS for d in diagnostics)


def feedback_of(diagnostics: list[Diagnostic]) -> tuple[dict[str, Any], ...]:
    """What a regeneration is told: code, JSON pointer, message and hint of each finding."""
    return tuple({"code": d.code, "pointer": d.pointer, "message": d.message, "hint": d.hint} for d in diagnostics)


class PlanningAgent:
    """Writes a verified plan for the referred objects, through one backend."""

    def __init__(self, backend: Backend, *, kinematic: bool = True, skills: Any = None, max_calls: int = MAX_CALLS) -> None:
        self.backend, self.kinematic, self.max_calls = backend, kinematic, max_calls
        self._skills = skills
        self._reach: Any = None

    def _reachability(self) -> Any:
        if self._reach is None:  # builds the casadi IK once per agent
            from famhri_rt.skills.config import SkillConfig
            from famhri_rt.skills.reachability import ReachabilityCheck

            self._reach = ReachabilityCheck(self._skills or SkillConfig())
        return self._reach

    def check(self, text: str, request: PlanRequest) -> tuple[Analysis, float]:
        """Static checks, then (when clean and ``kinematic``) the kinematic pass; returns its time (ms) too."""
        static = analyse(text, request.scene)
        if not self.kinematic or not static.ok:
            return static, 0.0
        t0 = time.perf_counter()
        full = analyse(text, request.scene, extra_checks=[self._reachability()])
        return full, (time.perf_counter() - t0) * 1e3

    def plan(self, request: PlanRequest) -> PlanOutcome:
        """A verified plan for ``request``, or "no executable plan" after ``max_calls`` calls."""
        t0 = time.perf_counter()
        calls: list[CallRecord] = []
        feedback: tuple[dict[str, Any], ...] = ()
        previous: str | None = None
        last: list[dict[str, Any]] = []
        kin_ms = 0.0
        for attempt in range(1, self.max_calls + 1):
            answer = self.backend.answer(AgentRequest("plan", request, attempt, feedback, previous))
            calls.append(answer.record)
            if answer.text is None:
                last = [{"code": "LLM", "severity": "error", "message": f"the {answer.record.backend} backend gave no answer: "
                         f"{answer.error}", "pointer": "", "step": None, "line": None, "column": None, "hint": None}]
                feedback, previous = (), None
                continue
            result, ms = self.check(answer.text, request)
            kin_ms += ms
            last = [d.as_dict() for d in result.diagnostics]
            if result.plan is not None and not needs_regeneration(result.diagnostics):
                return PlanOutcome(plan=result.plan.model_dump(mode="json"), verified=True, attempts=attempt,
                                   diagnostics=last, calls=calls, latency_ms=(time.perf_counter() - t0) * 1e3,
                                   kinematic_ms=kin_ms, typed=result.plan)
            feedback, previous = feedback_of(result.diagnostics), answer.text
        return PlanOutcome(plan=None, verified=False, attempts=len(calls), diagnostics=last, failure=NO_EXECUTABLE_PLAN,
                           calls=calls, latency_ms=(time.perf_counter() - t0) * 1e3, kinematic_ms=kin_ms)
