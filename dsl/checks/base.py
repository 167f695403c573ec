"""What a verifier check sees and says.

The verifier walks the plan once, resolving targets and applying the primitive
table (:mod:`..state`); for every step it hands each check a
:class:`StepContext` (the step, the state before and after, the resolved
targets). A check answers with :class:`Finding` objects; the verifier turns them
into diagnostics that point into the document as it was written.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Protocol

from ..primitives import Plan
from ..resolve import Resolved
from ..scene import Scene
from ..state import Geometry, PlanState


@dataclass(frozen=True)
class Finding:
    """A check's finding: code, message, the step (``None``: whole plan), the field, a hint."""

    code: str
    message: str
    step: int | None
    field: str | None = None
    hint: str | None = None


@dataclass(frozen=True)
class StepContext:
    """Everything known about step ``index`` of ``plan``."""

    index: int
    step: object
    before: PlanState
    after: PlanState
    targets: dict[str, Resolved]
    scene: Scene | None
    geometry: Geometry
    plan: Plan

    @property
    def next_step(self) -> object | None:
        """The following step, ``None`` at the end."""
        return self.plan.steps[self.index + 1] if self.index + 1 < len(self.plan.steps) else None


class Check(Protocol):
    """A verifier pass: per-step findings, then findings about the whole plan."""

    #: Short name (``gripper``, ``arguments``, ...), for reports and selection.
    name: str
    #: False when the pass needs the scene; it is skipped without one.
    scene_free: bool

    def check_step(self, ctx: StepContext) -> Iterable[Finding]:
        """Findings about one step."""
        ...

    def finish(self, final: PlanState, plan: Plan, scene: Scene | None) -> Iterable[Finding]:
        """Findings about the plan as a whole, given the final state."""
        ...
