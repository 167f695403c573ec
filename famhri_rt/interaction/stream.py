"""Words and gaze as they arrive: each target's fusion and alignment run while the user is still speaking.

An :class:`InteractionStream` wraps one :class:`~.pipeline.Interaction`:

1. :meth:`~InteractionStream.robot_frame`: a robot camera frame arrived. Its
   detections and alignment features are computed now (the camera is fixed),
   not when the command ends.
2. :meth:`~InteractionStream.update`: more of the human side arrived, as a
   :class:`~.recording.Recording` of everything received so far (words that
   are final, gaze rows, head poses, calibration records). The command agent
   reads the final words; every target without ``same_as`` whose window is
   *settled* gets its fusion and, for the chosen object (or each candidate of
   rule C3, or the table point), its alignment, kept in a
   :class:`~.memo.Memo`. A window of words ``[first, last]`` is settled when
   gaze rows and head poses have arrived past the end of word ``last``, and
   the calibration record nearest its reference time (inside the window) can
   no longer change: ``calibration_final`` (no more records come), or a record
   has arrived from after the window's end. A result that needed rule C2's wider window is not kept
   (the next word may not be final yet).
3. :meth:`~InteractionStream.finish`: the last word is final. The pipeline
   runs as usual on the whole recording with the prepared view and the memo,
   so what it recomputes is only what the stream could not know: the final
   analysis, targets that changed or whose window ended with the sentence,
   plural entries, re-resolutions after a "no", planning.

:func:`feed` plays a complete recording (a real one, an episode's, or the
synthetic user's) into a stream at its own timestamps on the wall clock.

The work done ahead is timed as stages in :attr:`InteractionStream.ahead`
(wall clock, ms); it is not part of the processing from the last word to the
first motion, which :meth:`finish` alone spends.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from famhri_rt.agents import request_of
from famhri_rt.agents.contracts import CommandAnalysis
from famhri_rt.fusion.decision import AskEach, Select

from .gaze_window import mention_words
from .interfaces import Frame, FrameSource
from .memo import Memo
from .outcome import InteractionOutcome, Stage
from .pipeline import Interaction, table_key
from .recording import Recording, recording_until
from .robot_choice import RobotView

__all__ = ["Fed", "InteractionStream", "feed"]


class InteractionStream:
    """The streaming input of one interaction (see the module docstring)."""

    def __init__(self, interaction: Interaction, frames: FrameSource, calibration_final: bool = False) -> None:
        self.interaction, self.frames = interaction, frames
        self.calibration_final = calibration_final
        self.memo = Memo()
        self.view: RobotView | None = None
        self.ahead: list[Stage] = []
        self._done: set[tuple[Any, ...]] = set()
        self._words_seen = -1
        self._analysis: CommandAnalysis | None = None

    def _timed(self, name: str, fn: Any, *args: Any, target: int | None = None) -> Any:
        t0 = time.perf_counter()
        out = fn(*args)
        self.ahead.append(Stage(name, (time.perf_counter() - t0) * 1e3, target=target))
        return out

    def robot_frame(self, frame: Frame) -> RobotView:
        """A new robot camera frame: its detections and features, computed now."""
        it = self.interaction
        dets = self._timed("robot_view", it.detector.detect, frame, None, "robot")
        view = RobotView(frame, dets, it.cell.scene())
        self._timed("robot_features", view.prepare)
        self.view = view
        return view

    def settled(self, rec: Recording, last: int) -> bool:
        """Whether a window ending with word ``last`` can no longer change (see the module docstring)."""
        end_us = int(round(rec.words[last].end_s * 1e6))
        if len(rec.gaze) == 0 or len(rec.trajectory) == 0 or not rec.calibration:
            return False
        if int(rec.gaze.t_us[-1]) < end_us or int(rec.trajectory.t_us[-1]) < end_us:
            return False
        # the reference time lies inside the window: a record after its end is nearer than any record still to come
        return self.calibration_final or rec.calibration[-1].t_us >= end_us

    def update(self, rec: Recording) -> list[int]:
        """Everything received so far; run the targets that are now settled. Returns the targets started."""
        if self.view is None or not rec.words:
            return []
        it = self.interaction
        if len(rec.words) != self._words_seen:
            cats = sorted({o.category for o in self.view.scene.objects})
            self._analysis = self._timed("command", it.command_agent.analyse, request_of(rec.words, cats)).analysis
            self._words_seen = len(rec.words)
        analysis = self._analysis
        if analysis is None:
            return []
        started: list[int] = []
        it.memo = Memo()  # the pipeline's own lookups must not consume the stream's results
        for i in analysis.distinct():
            t = analysis.targets[i]
            first, last = mention_words(rec.words, t.index, t.start, t.end)
            key = (t.kind, first, last, t.category)
            if key in self._done or not self.settled(rec, last):
                continue
            self._done.add(key)
            started.append(i)
            if t.kind == "position":
                self._place(rec, first, last, i)
            else:
                self._object(rec, first, last, t.category, i)
        return started

    def _object(self, rec: Recording, first: int, last: int, category: str, i: int) -> None:
        it = self.interaction
        assert self.view is not None
        human = self._timed("fusion", it.fuse_object, rec, self.frames, first, last, category, (), target=i)
        if human.widened:
            return
        self.memo.put(("object", first, last, category, ()), dataclasses.replace(human, frame_ms=0.0, detect_ms=0.0))
        d = human.decision
        labels = [d.id] if isinstance(d, Select) else list(d.candidates) if isinstance(d, AskEach) else []
        for label in labels:
            choice = self._timed("alignment", it.align_object, human.window.frame, human.detection(label), category,
                                 self.view, target=i)
            self.memo.put(("align", human.window.frame.t_us, label, category), choice)

    def _place(self, rec: Recording, first: int, last: int, i: int) -> None:
        it = self.interaction
        assert self.view is not None
        place = self._timed("fusion", it.fuse_place, rec, self.frames, first, last, target=i)
        if place.widened or place.point is None:
            return
        self.memo.put(("place", first, last), dataclasses.replace(place, frame_ms=0.0, detect_ms=0.0))
        uv = np.asarray(place.point.uv, dtype=float)
        choice = self._timed("alignment", it.table_point, place.window.frame, uv, self.view, place.detections,
                             target=i)
        self.memo.put(("table", place.window.frame.t_us, *table_key(uv)), choice)

    def finish(self, rec: Recording) -> InteractionOutcome:
        """The last word is final: run the interaction on ``rec`` with what was prepared."""
        return self.interaction.run(rec, self.frames, view=self.view, memo=self.memo)


@dataclass
class Fed:
    """A fed interaction's outcome, and when its last word was final (``perf_counter`` s)."""

    outcome: InteractionOutcome
    last_word_s: float


def arrivals(rec: Recording) -> list[int]:
    """The times (us) at which something arrives before the last word is final: each word's end, each gaze row."""
    last = int(round(rec.words[-1].end_s * 1e6))
    times = {int(round(w.end_s * 1e6)) for w in rec.words[:-1]} | {int(t) for t in rec.gaze.t_us if t < last}
    return sorted(t for t in times if t < last)


def feed(stream: InteractionStream, rec: Recording, speed: float = 1.0) -> Fed:
    """Play ``rec`` into ``stream``: at each arrival (:func:`arrivals`) what had arrived by then
    (:func:`~.recording.recording_until`), paced so that recording time ``t`` comes at wall time
    ``t0 + (t - t_first) / speed`` (``speed=0``: no waiting); then :meth:`InteractionStream.finish` at the
    last word's end, on what had arrived by then."""
    if not rec.words:
        raise ValueError("a recording without words has nothing to stream")
    times = arrivals(rec)
    last = int(round(rec.words[-1].end_s * 1e6))
    first = times[0] if times else last
    wall0 = time.perf_counter()

    def wait(t: int) -> None:
        if speed > 0:
            delay = wall0 + (t - first) / 1e6 / speed - time.perf_counter()
            if delay > 0:
                time.sleep(delay)

    for t in times:
        wait(t)
        stream.update(recording_until(rec, t))
    wait(last)
    t_last = time.perf_counter()
    return Fed(stream.finish(recording_until(rec, last)), t_last)
