"""Which object the user looked at, in the glasses view: detections, trajectory filter, conflict rules.

For one target: its window's gaze pixels (:mod:`.gaze_window`), the detections
of its category in the window's frame (all of them for ``stuff``), the
trajectory filter and rules C1-C3 (:func:`famhri_rt.fusion.resolve`). A
``widen`` decision (rule C2) tries again once with the window one word wider
on each side. ``excluded`` are human-view detections already taken by another
entry of the same plural mention, or refused by the user (``rejected``).
Masks become polygons (the largest outer contour) for the fusion's region
distance.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import cv2
import numpy as np

from famhri_rt.agents.contracts import STUFF
from famhri_rt.fusion import Candidate, Decision, FusionParams, resolve
from famhri_rt.fusion.decision import Widen

from .gaze_window import GazeWindow, widened, window_gaze
from .interfaces import Detection, Detector, FrameSource
from .recording import Recording


@dataclass(frozen=True)
class HumanChoice:
    """The decision for one target, with the window and the detections it was made on."""

    decision: Decision
    window: GazeWindow = field(repr=False)
    detections: list[Detection] = field(repr=False)
    widened: bool = False
    frame_ms: float = 0.0  # of the frames fetched, every try
    detect_ms: float = 0.0  # of the detector, every try

    def detection(self, label: str) -> Detection:
        """The human-view detection called ``label``."""
        return next(d for d in self.detections if d.id == label)


def polygon(mask: np.ndarray | None) -> np.ndarray | None:
    """The largest outer contour of a bool mask as a (K, 2) polygon (px), ``None`` when there is none."""
    if mask is None or not mask.any():
        return None
    contours, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    if not contours:
        return None
    c = max(contours, key=cv2.contourArea).reshape(-1, 2).astype(float)
    return c if c.shape[0] >= 3 else None


def candidates_of(detections: list[Detection]) -> list[Candidate]:
    """Fusion candidates (id, box, mask polygon) of the detections."""
    return [Candidate(d.id, tuple(float(x) for x in d.box), polygon(d.mask)) for d in detections]  # type: ignore[arg-type]


def choose(rec: Recording, frames: FrameSource, detector: Detector, word: int, category: str,
           rejected: tuple[str, ...] = (), params: FusionParams = FusionParams(), last: int | None = None) -> HumanChoice:
    """The decision for the target spoken at ``word`` (to ``last`` when given; category as the command agent named it)."""
    first, last = word, word if last is None else last
    was_widened = False
    frame_ms = detect_ms = 0.0
    while True:
        win = window_gaze(rec, frames, first, last)
        frame_ms += win.frame_ms
        cats = None if category == STUFF else (category,)
        t_det = time.perf_counter()
        dets = detector.detect(win.frame, cats, "human")
        detect_ms += (time.perf_counter() - t_det) * 1e3
        scale = win.px_per_cm
        p = params.with_scale(scale) if scale is not None else params
        decision = resolve(win.uv, candidates_of(dets), params=p, widened=was_widened, rejected=rejected)
        if isinstance(decision, Widen) and not was_widened:
            first, last = widened(first, last, len(rec.words))
            was_widened = True
            continue
        return HumanChoice(decision, win, dets, was_widened, frame_ms, detect_ms)
