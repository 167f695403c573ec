"""What the user looked at, in the glasses view: an object (detections, trajectory filter, conflict rules) or a place.

For one target: its window's gaze pixels (:mod:`.gaze_window`), the detections
of its category in the window's frame (all of them for ``stuff``), the
trajectory filter and rules C1-C3 (:func:`famhri_rt.fusion.resolve`). A
``widen`` decision (rule C2) tries again once with the window one word wider
on each side. ``excluded`` are human-view detections already taken by another
entry of the same plural mention, or refused by the user (``rejected``).
Masks become polygons (the largest outer contour) for the fusion's region
distance.

For a place (:func:`choose_place`): the window's looked-at point
(:func:`famhri_rt.fusion.place_point`), widened once when the window holds no
gaze, and every detection of the frame, whose footprints the table-plane fit
leaves out.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import cv2
import numpy as np

from famhri_rt.agents.contracts import STUFF
from famhri_rt.fusion import Candidate, Decision, FusionParams, PlacePoint, place_point, resolve
from famhri_rt.fusion.decision import Widen

from .gaze_window import GazeWindow, widen_once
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


def _scaled(params: FusionParams, win: GazeWindow) -> FusionParams:
    scale = win.px_per_cm
    return params.with_scale(scale) if scale is not None else params


def choose(rec: Recording, frames: FrameSource, detector: Detector, word: int, category: str,
           rejected: tuple[str, ...] = (), params: FusionParams = FusionParams(), last: int | None = None) -> HumanChoice:
    """The decision for the target spoken at ``word`` (to ``last`` when given; category as the command agent named it)."""
    cats = None if category == STUFF else (category,)
    detect_ms = 0.0

    def attempt(win: GazeWindow, was_widened: bool) -> tuple[tuple[Decision, list[Detection]], bool]:
        nonlocal detect_ms
        t_det = time.perf_counter()
        dets = detector.detect(win.frame, cats, "human")
        detect_ms += (time.perf_counter() - t_det) * 1e3
        decision = resolve(win.uv, candidates_of(dets), params=_scaled(params, win), widened=was_widened,
                           rejected=rejected)
        return (decision, dets), isinstance(decision, Widen)

    (decision, dets), win, was_widened, frame_ms = widen_once(rec, frames, word, word if last is None else last,
                                                              attempt)
    return HumanChoice(decision, win, dets, was_widened, frame_ms, detect_ms)


@dataclass(frozen=True)
class PlaceChoice:
    """The looked-at point of a position target (``None`` without gaze), its window, and the frame's detections."""

    point: PlacePoint | None
    window: GazeWindow = field(repr=False)
    detections: list[Detection] = field(repr=False)
    widened: bool = False
    frame_ms: float = 0.0
    detect_ms: float = 0.0


def choose_place(rec: Recording, frames: FrameSource, detector: Detector, first: int, last: int,
                 params: FusionParams = FusionParams()) -> PlaceChoice:
    """The point looked at on the table while words ``[first, last]`` were said, in their glasses frame."""

    def attempt(win: GazeWindow, was_widened: bool) -> tuple[PlacePoint | None, bool]:
        g = win.uv[np.isfinite(win.uv).all(axis=1)]
        return place_point(g, _scaled(params, win)), g.shape[0] == 0

    point, win, was_widened, frame_ms = widen_once(rec, frames, first, last, attempt)
    t_det = time.perf_counter()
    dets = detector.detect(win.frame, None, "human")
    detect_ms = (time.perf_counter() - t_det) * 1e3
    return PlaceChoice(point, win, dets, was_widened, frame_ms, detect_ms)
