"""Parameters of the trajectory filter and of conflict resolution, in physical units.

Every length that the paper states, or that we derive, is given here in
centimetres on the table and turned into pixels with ``px_per_cm``, the image
scale at the table (px per cm). When a caller does not know the scale, the
paper's own pairing stands: 80 px is "about 5 cm on the desk", i.e.
``px_per_cm = 16``. (For the Aria RGB camera, 1408 px over about 110 degrees,
i.e. f ~ 733 px/rad, the scale at distance d is ``f * 0.01 / d`` px/cm:
14.7 px/cm at 0.5 m, 7.3 px/cm at 1.0 m.)

Gaze error (paper, glasses worn correctly): mean 1.58 cm, sd 0.62 cm on the
table. The thresholds the paper leaves open are tied to it, or to its own
sampling (10 Hz, windows of one word):

* ``fixation_radius_cm`` = mean + 2 sd = 2.82 cm: the largest minimum enclosing
  circle (MEC) radius of a valid fixation. All samples of one fixation lie within
  the gaze error of the point looked at; the circle of that radius around the
  point looked at holds them, and the MEC, being the smallest enclosing circle,
  is no larger. A sweep's circle is far larger. The same bound decides whether a
  fixation lies *on* a candidate: its centre within 2.82 cm of the candidate's
  mask (or box).
* ``grow_with_samples``: the largest of n independent errors grows with n (about
  mean + sd * sqrt(2 ln n)), so for a segment of n samples the bound is
  ``fixation_radius_cm * (mean + z sd) / (mean + 2 sd)`` with
  z = max(2, sqrt(2 ln n)): 2.82 cm up to n = 7, 3.16 cm at 20, 3.35 cm at 54
  (a 0.6 s fixation at 90 Hz). Without it a long fixation under white gaze noise
  never fits the circle.
* ``fixation_min_share`` = 1/3: a fixation holds at least a third of the
  window's samples (and never fewer than ``min_segment`` = 3). At the paper's
  10 Hz (N <= 6 in a word) this is exactly its "at least three samples"; at 30
  and 90 Hz, where three samples last 67 or 22 ms, it keeps a fixation a real
  dwell (67-200 ms in words of 0.2-0.6 s, the range of the minimum durations of
  dispersion-threshold fixation detectors) and not a pause between two steps of
  a sweep.
* ``drop_passing``: a fixation strictly inside the window that the gaze enters
  from one side and leaves on the other (entry and exit directions within 90
  degrees) is a pause on the way of a sweep, not a look at the object.
* ``short_alpha`` = 0.6: the recency factor for windows of N = 2 and 3 samples
  (the paper: 0 and 0.3). See :mod:`famhri_rt.fusion.weights`.

OPTICS itself runs with the paper's MinPts = 3 and eps = inf; clusters are taken
at every density level (no cut to choose; see :mod:`famhri_rt.fusion.fixations`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

__all__ = ["FusionParams", "PAPER_PX_PER_CM"]

#: The paper's scale: 80 px "approximately 5 cm on the desk".
PAPER_PX_PER_CM: float = 80.0 / 5.0

_GAZE_MEAN_CM = 1.58
_GAZE_SD_CM = 0.62


@dataclass(frozen=True)
class FusionParams:
    """Trajectory filter and conflict-resolution parameters (lengths in cm unless ``_px``).

    Attributes:
        px_per_cm: image scale at the table (px/cm); default the paper's 16.
        min_pts: OPTICS MinPts (paper: 3). eps is infinite (paper).
        min_segment: shortest time-contiguous run of a cluster kept (samples; paper: 3).
        fixation_radius_cm: largest MEC radius of a valid fixation (cm).
        select_distance_cm: rule C1, largest distance of the fused gaze point from the
            chosen object's mask boundary (cm; paper: 5 cm ~ 80 px).
        select_distance_px: override of rule C1 in pixels (the paper's 80 px); when
            set it wins over ``select_distance_cm``.
        alpha_cap, alpha_slope: the recency factor alpha = 0 if N = 2 else
            min(alpha_cap, alpha_slope * N) (paper: 0.60 and 0.1).
        segment_choice: which valid fixation wins when several qualify:
            ``"longest"`` (default; most samples, ties to the latest) or ``"latest"``.
        fixation_min_share: a fixation holds at least this share of the window's
            samples (and at least ``min_segment``); 0 gives the paper's bare 3 samples.
        short_alpha: alpha for N = 2 and N = 3 (``None``: the paper's 0 and 0.3).
        drop_passing: ignore fixations the gaze passes through (pauses of a sweep).
        grow_with_samples: let the MEC bound grow with the segment's length as the
            largest of n gaze errors does (``False``: the fixed ``fixation_radius_cm``).
    """

    px_per_cm: float = PAPER_PX_PER_CM
    min_pts: int = 3
    min_segment: int = 3
    fixation_radius_cm: float = _GAZE_MEAN_CM + 2.0 * _GAZE_SD_CM
    select_distance_cm: float = 5.0
    select_distance_px: float | None = None
    alpha_cap: float = 0.60
    alpha_slope: float = 0.1
    segment_choice: str = "longest"
    fixation_min_share: float = 1.0 / 3.0
    short_alpha: float | None = 0.6
    drop_passing: bool = True
    grow_with_samples: bool = True

    def __post_init__(self) -> None:
        if not (self.px_per_cm > 0.0) or self.px_per_cm == float("inf"):
            raise ValueError("px_per_cm must be a positive finite number")
        if self.min_pts < 2 or self.min_segment < 1:
            raise ValueError("min_pts must be >= 2 and min_segment >= 1")
        if self.segment_choice not in ("longest", "latest"):
            raise ValueError("segment_choice must be 'longest' or 'latest'")
        if not 0.0 <= self.fixation_min_share <= 1.0:
            raise ValueError("fixation_min_share must be in [0, 1]")

    def min_fixation_samples(self, n: int) -> int:
        """Fewest samples of a fixation in a window of n: max(min_segment, ceil(share * n))."""
        return max(self.min_segment, int(np.ceil(self.fixation_min_share * n - 1e-9)))

    def px(self, cm: float) -> float:
        """Centimetres on the table to pixels: ``cm * px_per_cm``."""
        return cm * self.px_per_cm

    def fixation_limit_px(self, n: int) -> float:
        """Largest valid MEC radius (px) of an n-sample segment (see the module docstring)."""
        if not self.grow_with_samples:
            return self.fixation_radius_px
        z = max(2.0, float(np.sqrt(2.0 * np.log(max(n, 1)))))
        growth = (_GAZE_MEAN_CM + z * _GAZE_SD_CM) / (_GAZE_MEAN_CM + 2.0 * _GAZE_SD_CM)
        return self.fixation_radius_px * growth

    @property
    def fixation_radius_px(self) -> float:
        """Largest valid MEC radius (px)."""
        return self.px(self.fixation_radius_cm)

    @property
    def select_px(self) -> float:
        """Rule C1 threshold (px): ``select_distance_px`` if set, else ``select_distance_cm`` scaled."""
        if self.select_distance_px is not None:
            return float(self.select_distance_px)
        return self.px(self.select_distance_cm)

    def with_scale(self, px_per_cm: float | None) -> "FusionParams":
        """A copy at another image scale (``None`` keeps this one)."""
        return self if px_per_cm is None else replace(self, px_per_cm=float(px_per_cm))
