"""What the interaction pipeline needs from the world, as interfaces: frames, detections, answers.

One code path for a real recording and the simulation: both arrive through
these. The simulation implements them in ``famhri_rt.sim.user``; a recording
through a folder of PNGs or a VRS file; the pipeline never imports ``sim``.

Frames and pixels: images are row 0 at the top, ``(H, W, 3)`` uint8 RGB; a
box is ``(x0, y0, x1, y1)`` in pixel edges; a mask is ``(H, W)`` bool. Times
are microseconds on the glasses' clock (the clock of the MPS files and the
words, which are seconds on it).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Protocol

import numpy as np

from famhri_rt.gaze.camera import CameraCalibration

View = Literal["human", "robot"]


@dataclass(frozen=True)
class Frame:
    """One camera image at ``t_us``; ``camera`` is its pinhole calibration when known (glasses frames)."""

    t_us: int
    rgb: np.ndarray = field(repr=False)
    camera: CameraCalibration | None = None
    segmentation: np.ndarray | None = field(default=None, repr=False)  # (H, W) int32 geom ids, -1 for none; sim only


@dataclass(frozen=True)
class Detection:
    """One detected object: ``id`` (a scene object id in the robot view; a per-frame label in the
    human view, which names nothing in the scene), ``category``, ``box`` px, optional ``mask``, ``score``."""

    id: str
    category: str
    box: tuple[float, float, float, float]
    mask: np.ndarray | None = field(default=None, repr=False, compare=False)
    score: float = 1.0


class FrameSource(Protocol):
    """The glasses RGB frames of one interaction."""

    def frame_at(self, t_us: int) -> Frame:
        """The frame nearest to ``t_us`` (segmentation where the source has one)."""
        ...


class Detector(Protocol):
    """An open-vocabulary detector (Grounding DINO + SAM 2 in the paper; ground truth in the simulation)."""

    def detect(self, frame: Frame, categories: tuple[str, ...] | None, view: View) -> list[Detection]:
        """Detections of ``categories`` (every object for ``None``) in ``frame``."""
        ...


class Confirmer(Protocol):
    """Asks the user a yes/no question while the hand hovers above a candidate."""

    def ask(self, question: str, object_id: str | None, timeout_s: float, target: int | None = None) -> bool | None:
        """True for yes, False for no, None when no answer came within ``timeout_s`` (counts as no).

        ``target`` is which of the command's targets the question is about (0-based, in order of first mention,
        targets with ``same_as`` not counted); the question's text names it ("this mango")."""
        ...
