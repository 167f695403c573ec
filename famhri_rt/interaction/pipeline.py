"""One interaction, SPEC.md steps 1-9: words and gaze in, the robot acts.

Stages, each timed on the wall clock (ms) and recorded as a :class:`~.outcome.Stage`:

1. ``command``: the command agent gives the targets and their word windows;
2. ``robot_view``: the robot camera's frame and its detections (all categories);
   fetching glasses frames is its own ``frames`` stage (a camera's work on a
   real system, rendering in the simulation), outside the processing time;
3. for each target without ``same_as``, in order: ``fusion`` (its window's gaze
   into the glasses frame, the detections of its category, the trajectory
   filter and rules C1-C3, C2 widening once), ``alignment`` (the object in the
   robot view, or the table point), and, for an object, ``confirm``: the hand
   hovers above it and asks; a "no" resolves the target again with the refused
   detection excluded; under C3 each candidate is asked in turn. Entries of one
   plural mention get distinct objects, and an object another target already
   refers to is passed over (a repeat of one object is ``same_as``, not a
   second target). A place's ``fusion`` is its looked-at point
   (:func:`.human_choice.choose_place`);
4. ``planning``: the planning agent, verified against the robot's current scene
   (static and kinematic), regenerated on diagnostics;
5. ``execution``: the executor runs the plan.

A streaming input (:mod:`.stream`) may hand :meth:`Interaction.run` the robot
view prepared when its frame arrived and a :class:`~.memo.Memo` of fusion and
alignment results computed while the user spoke; the stages then take them
from there (a miss computes as usual, so the result is the same).

The outcome (:class:`~.outcome.InteractionOutcome`) says what was referred,
the plan, the confirmations, the times, and the first stage that failed with
a sentence a user understands. Nothing here raises on what the user said or
did; a missing file or a broken interface does.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np


from famhri_rt.agents import CommandAgent, PlanningAgent, PlanRequest, request_of
from famhri_rt.agents.contracts import STUFF, CommandAnalysis
from famhri_rt.fusion import FusionParams
from famhri_rt.fusion.decision import AskEach, GiveUp, Select

from .cell import ExecutorCell
from .confirm import Confirmation, confirm
from .gaze_window import mention_words
from .human_choice import HumanChoice, PlaceChoice, choose, choose_place
from .interfaces import Confirmer, Detection, Detector, Frame, FrameSource
from .memo import Memo
from .outcome import InteractionOutcome, Stage, TargetReport
from .recording import Recording
from .robot_choice import RobotChoice, RobotView, align_object, table_point


def table_key(uv: np.ndarray) -> tuple[float, float]:
    """A glasses pixel (px) as a memo key (rounded to 1e-6 px)."""
    return round(float(uv[0]), 6), round(float(uv[1]), 6)


@dataclass
class Interaction:
    """The parts of one interaction: agents, the robot cell, the detector, the confirmer."""

    command_agent: CommandAgent
    planning_agent: PlanningAgent
    cell: ExecutorCell
    detector: Detector
    confirmer: Confirmer
    execute: bool = True
    stages: list[Stage] = field(default_factory=list)
    memo: Memo = field(default_factory=Memo)
    on_stage: Callable[[Stage], None] | None = None  # told of each stage as it ends (the daemon's event stream)

    def _timed(self, name: str, fn: Any, *args: Any, target: int | None = None) -> Any:
        t0 = time.perf_counter()
        out = fn(*args)
        self.stages.append(Stage(name, (time.perf_counter() - t0) * 1e3, target=target))
        if self.on_stage is not None:
            self.on_stage(self.stages[-1])
        return out

    def _split(self, frame_ms: float, detect_ms: float, target: int) -> None:
        """Split the last fusion stage: fetching frames (``frames``, a camera's work, not processing) and the
        detector (``detection``) out of the filter and rules (``fusion``)."""
        last = self.stages[-1]
        self.stages[-1] = Stage(last.name, max(0.0, last.ms - frame_ms - detect_ms), target=last.target)
        self.stages += [Stage("frames", frame_ms, target=target), Stage("detection", detect_ms, target=target)]

    def robot_view(self) -> RobotView:
        """The robot camera's frame now, its detections (every category) and the scene (a ``robot_view`` stage)."""
        frame = self.cell.frame()
        dets = self._timed("robot_view", self.detector.detect, frame, None, "robot")
        return RobotView(frame, dets, self.cell.scene())

    def fuse_object(self, rec: Recording, frames: FrameSource, first: int, last: int, category: str,
                    rejected: tuple[str, ...] = ()) -> HumanChoice:
        """Rules C1-C3 on words ``[first, last]`` (:func:`.human_choice.choose`), from the memo when it has them."""
        hit = self.memo.take(("object", first, last, category, rejected))
        return hit if hit is not None else choose(rec, frames, self.detector, first, category, rejected,
                                                  FusionParams(), last)

    def fuse_place(self, rec: Recording, frames: FrameSource, first: int, last: int) -> PlaceChoice:
        """The point looked at on words ``[first, last]`` (:func:`.human_choice.choose_place`), memo first."""
        hit = self.memo.take(("place", first, last))
        return hit if hit is not None else choose_place(rec, frames, self.detector, first, last, FusionParams())

    def align_object(self, human: Frame, target: Detection, category: str, view: RobotView) -> RobotChoice:
        """The robot-view object of a human-view detection (:func:`.robot_choice.align_object`), memo first."""
        hit = self.memo.take(("align", human.t_us, target.id, category))
        return hit if hit is not None else align_object(human, target, category, view)

    def table_point(self, human: Frame, uv: np.ndarray, view: RobotView, objects: list[Detection]) -> RobotChoice:
        """The table point of a glasses pixel (:func:`.robot_choice.table_point`), memo first."""
        hit = self.memo.take(("table", human.t_us, *table_key(uv)))
        return hit if hit is not None else table_point(human, uv, view, objects)

    def run(self, rec: Recording, frames: FrameSource, view: RobotView | None = None,
            memo: Memo | None = None) -> InteractionOutcome:
        """Run the interaction of ``rec`` (see the module docstring); ``view`` and ``memo`` from a stream."""
        self.stages = []
        self.memo = memo if memo is not None else Memo()
        out = InteractionOutcome(speech_s=rec.speech_span_s)
        scene = self.cell.scene()
        categories = sorted({o.category for o in scene.objects})
        cmd = self._timed("command", self.command_agent.analyse, request_of(rec.words, categories))
        out.stages = self.stages
        if cmd.analysis is None:
            return out.fail("command", f"I did not understand the command ({cmd.error})")
        out.analysis = cmd.analysis
        if not cmd.analysis.distinct():
            return out.fail("command", "I did not hear anything for me to act on")
        view = view if view is not None else self.robot_view()
        out.robot_frame, out.robot_detections = view.frame, view.detections  # what the objects were aligned in
        taken: dict[int, list[str]] = {}  # plural mention (word index) -> human labels already chosen
        for k, i in enumerate(cmd.analysis.distinct()):
            others = {t.choice.object_id for t in out.targets if t.choice is not None and t.choice.object_id}
            report = self._target(rec, frames, cmd.analysis, i, k, view, taken, others)
            out.targets.append(report)
            if report.choice is None:
                return out.fail(report.stage, report.message)
        out.referred = [t.choice.referred() for t in out.targets if t.choice is not None]
        out.plan_scene = self.cell.scene()
        request = PlanRequest(text=" ".join(w.raw.strip() or w.text for w in rec.words), analysis=cmd.analysis,
                              referred=out.referred, scene=out.plan_scene)
        plan = self._timed("planning", self.planning_agent.plan, request)
        out.plan_outcome = plan
        if plan.typed is None:
            codes = ", ".join(f"{d['code']} {d['message']}" for d in plan.diagnostics if d["severity"] == "error")
            return out.fail("planning", f"no plan passed the checks: {codes or plan.failure}")
        if not self.execute:
            return out
        run = self._timed("execution", self.cell.execute, plan.typed)
        out.execution = run
        if not run.completed:
            return out.fail("execution", "I stopped safely: " + "; ".join(f"{f.code} {f.info.title}" for f in run.faults))
        return out

    def _target(self, rec: Recording, frames: FrameSource, analysis: CommandAnalysis, i: int, k: int, view: RobotView,
                taken: dict[int, list[str]], others: set[str]) -> TargetReport:
        """Target ``i`` of the analysis, the ``k``-th without ``same_as``; ``others``: objects earlier targets took."""
        t = analysis.targets[i]
        report = TargetReport(index=i, word=t.word, category=t.category, kind=t.kind)
        if t.kind == "position":
            return self._place(rec, frames, mention_words(rec.words, t.index, t.start, t.end), view, report)
        rejected = list(taken.get(t.index, []))
        while True:
            first, last = mention_words(rec.words, t.index, t.start, t.end)  # the mention's window dt
            human: HumanChoice = self._timed("fusion", self.fuse_object, rec, frames, first, last, t.category,
                                             tuple(rejected), target=i)
            self._split(human.frame_ms, human.detect_ms, i)
            report.windows.append(human.window.as_list())
            report.frames.append(human.window.frame)
            report.widened |= human.widened
            report.decisions.append(human.decision.to_dict())
            d = human.decision
            if isinstance(d, GiveUp):
                what = "the one you meant" if d.reason == "all_rejected" else f"a {t.category}"
                return report.failed("fusion", f"I could not find {what}" + (
                    " among the ones I showed" if d.reason == "all_rejected" else " where you looked"))
            labels = [d.id] if isinstance(d, Select) else list(d.candidates) if isinstance(d, AskEach) else []
            for label in labels:
                choice = self._timed("alignment", self.align_object, human.window.frame, human.detection(label),
                                     t.category, view, target=i)
                if choice.object_id is None or choice.object_id in others:
                    rejected.append(label)
                    continue
                asked: Confirmation = confirm(self.cell, self.confirmer, choice.object_id, t.category, k,
                                              t.noun or "")
                report.confirmations.append(asked)
                if asked.yes:
                    taken.setdefault(t.index, []).append(label)
                    report.choice, report.human_label = choice, label
                    return report
                rejected.append(label)
            if isinstance(d, AskEach) or not labels:
                return report.failed("confirm", f"I could not tell which {t.category if t.category != STUFF else 'object'} "
                                     "you meant")

    def _place(self, rec: Recording, frames: FrameSource, span: tuple[int, int], view: RobotView,
               report: TargetReport) -> TargetReport:
        first, last = span
        place: PlaceChoice = self._timed("fusion", self.fuse_place, rec, frames, first, last, target=report.index)
        self._split(place.frame_ms, place.detect_ms, report.index)
        report.windows.append(place.window.as_list())
        report.frames.append(place.window.frame)
        report.widened |= place.widened
        if place.point is None:
            return report.failed("fusion", "I could not see where you looked on the table")
        p = place.point
        report.decisions.append({"decision": "place", "uv": [round(float(x), 2) for x in p.uv], "how": p.how,
                                 "samples": p.samples})
        choice: RobotChoice = self._timed("alignment", self.table_point, place.window.frame, p.uv, view,
                                          place.detections, target=report.index)
        if choice.table is None:
            return report.failed("alignment", f"I could not find that place on the table ({choice.reason})")
        report.choice = choice
        return report
