"""What one interaction did: stages and their times, targets, plan, execution, and the first failure.

Times: ``Stage.ms`` is wall-clock processing (ms); hovers and answers are the
robot's and the user's time (s), simulated or real, kept apart. The paper's
interaction time (SPEC.md, from the start of speech until the system has
finished interacting, robot execution excluded) is

    (end of the last word - start of the first) + processing + hovers + answers,

with ``answer_s`` per question (0.8 s for the synthetic user).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from famhri_rt.agents.contracts import CommandAnalysis, PlanOutcome
from famhri_rt.executor.executor import ExecutionResult

from famhri_rt.dsl.scene import Scene

from .confirm import Confirmation
from .interfaces import Detection, Frame
from .robot_choice import RobotChoice

#: Stages that count as processing (between the last word and the first motion).
PROCESSING = ("command", "robot_view", "detection", "fusion", "alignment", "planning")


@dataclass(frozen=True)
class Stage:
    """One timed stage: its name, wall-clock ms, and the target it served (None for the whole command)."""

    name: str
    ms: float
    target: int | None = None

    def to_json(self) -> dict[str, Any]:
        """For ``--json`` and the episode."""
        return {"name": self.name, "ms": round(self.ms, 3), **({"target": self.target} if self.target is not None else {})}


@dataclass
class TargetReport:
    """How one target (an entry without ``same_as``) was resolved."""

    index: int
    word: str
    category: str
    kind: str
    windows: list[list[list[float]]] = field(default_factory=list)  # gaze pixels of each try
    frames: list[Frame] = field(default_factory=list, repr=False)  # the glasses frame of each try
    decisions: list[dict[str, Any]] = field(default_factory=list)
    confirmations: list[Confirmation] = field(default_factory=list)
    choice: RobotChoice | None = None
    human_label: str | None = None
    widened: bool = False  # rule C2 widened a window of this target
    stage: str = ""
    message: str = ""

    def failed(self, stage: str, message: str) -> TargetReport:
        """This report, marked failed at ``stage`` with a sentence for the user."""
        self.stage, self.message = stage, message
        return self

    def to_json(self) -> dict[str, Any]:
        """For ``--json`` and the episode."""
        return {"index": self.index, "word": self.word, "category": self.category, "kind": self.kind,
                "referred": self.choice.referred() if self.choice else None, "human_label": self.human_label,
                "widened": self.widened,
                "decisions": self.decisions, "confirmations": [c.to_json() for c in self.confirmations],
                "gaze": self.windows, **({"failure": self.message} if self.message else {})}


@dataclass
class InteractionOutcome:
    """The whole interaction; ``failure`` is ``None`` when every stage went through."""

    speech_s: tuple[float, float] = (0.0, 0.0)
    stages: list[Stage] = field(default_factory=list)
    analysis: CommandAnalysis | None = None
    targets: list[TargetReport] = field(default_factory=list)
    referred: list[Any] = field(default_factory=list)
    plan_outcome: PlanOutcome | None = None
    plan_scene: Scene | None = field(default=None, repr=False)  # the scene the plan was verified against
    robot_frame: Frame | None = field(default=None, repr=False)  # the robot camera frame the objects were aligned in
    robot_detections: list[Detection] = field(default_factory=list, repr=False)
    execution: ExecutionResult | None = None
    failure: str | None = None
    failure_stage: str | None = None

    def fail(self, stage: str, message: str) -> InteractionOutcome:
        """This outcome, failed at ``stage`` with a sentence for the user."""
        self.failure_stage, self.failure = stage, message
        return self

    @property
    def confirmations(self) -> list[Confirmation]:
        """Every question asked, in order."""
        return [c for t in self.targets for c in t.confirmations]

    @property
    def processing_ms(self) -> float:
        """Wall-clock processing, the stages of :data:`PROCESSING` added up (ms)."""
        return sum(s.ms for s in self.stages if s.name in PROCESSING)

    @property
    def hover_s(self) -> float:
        """Time the hand spent hovering for questions (s)."""
        return sum(c.hover_s for c in self.confirmations)

    def interaction_time_s(self, answer_s: float = 0.8) -> float:
        """The paper's interaction time (see the module docstring), s."""
        speech = self.speech_s[1] - self.speech_s[0]
        return speech + self.processing_ms / 1e3 + self.hover_s + answer_s * len(self.confirmations)

    def stage_ms(self) -> dict[str, float]:
        """Wall-clock ms per stage name, added over targets."""
        out: dict[str, float] = {}
        for s in self.stages:
            out[s.name] = out.get(s.name, 0.0) + s.ms
        return out

    def to_json(self, answer_s: float = 0.8) -> dict[str, Any]:
        """The ``famhri interact --json`` object, without ``success`` (the caller judges)."""
        plan = self.plan_outcome
        run = self.execution
        return {
            "stages": [s.to_json() for s in self.stages],
            "targets": [t.to_json() for t in self.targets],
            "analysis": self.analysis.model_dump(mode="json") if self.analysis else None,
            "referred": self.referred,
            "plan": plan.plan if plan else None,
            "diagnostics": plan.diagnostics if plan else [],
            "plan_attempts": plan.attempts if plan else 0,
            "confirmations": [c.to_json() for c in self.confirmations],
            "interaction_time_s": round(self.interaction_time_s(answer_s), 3),
            "processing_ms": round(self.processing_ms, 3),
            "kinematic_ms": round(plan.kinematic_ms, 3) if plan else 0.0,
            "execution_s": round(run.duration_s, 3) if run else 0.0,
            "faults": [f.to_json() for f in run.faults] if run else [],
            "failure": self.failure,
            "failure_stage": self.failure_stage,
        }
