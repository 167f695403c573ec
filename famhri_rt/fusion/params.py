"""Parameters of the trajectory filter and of conflict resolution, in physical units.

Every length that the paper states, or that we derive, is given here in
centimetres on the table and turned into pixels with ``px_per_cm``, the image
scale at the table (px per cm). When a caller does not know the scale, the
paper's own pairing stands: 80 px is "about 5 cm on the desk", i.e.
``px_per_cm = 16``. (For the Aria RGB camera, 1408 px over about 110 degrees,
i.e. f ~ 733 px/rad, the scale at distance d is ``f * 0.01 / d`` px/cm:
14.7 px/cm at 0.5 m, 7.3 px/cm at 1.0 m.)

Gaze error (paper, glasses worn correctly): mean 1.58 cm, sd 0.62 cm on the
table. The one filter threshold the paper leaves open is tied to it:

* ``fixation_radius_cm`` = mean + 2 sd = 2.82 cm: the largest minimum enclosing
  circle (MEC) radius of a valid fixation. All samples of one fixation lie within
  the gaze error of the point looked at; with the error's mean + 2 sd as that
  bound, the circle of that radius around the point looked at holds them, and
  the MEC, being the smallest enclosing circle, is no larger. A sweep's circle is
  far larger. The same bound decides whether a fixation lies *on* a candidate:
  its centre within 2.82 cm of the candidate's mask (or box).

OPTICS itself runs with the paper's MinPts = 3 and eps = inf; clusters are taken
at every density level (no cut to choose; see :mod:`famhri_rt.fusion.fixations`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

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

    def __post_init__(self) -> None:
        if not (self.px_per_cm > 0.0) or self.px_per_cm == float("inf"):
            raise ValueError("px_per_cm must be a positive finite number")
        if self.min_pts < 2 or self.min_segment < 1:
            raise ValueError("min_pts must be >= 2 and min_segment >= 1")
        if self.segment_choice not in ("longest", "latest"):
            raise ValueError("segment_choice must be 'longest' or 'latest'")

    def px(self, cm: float) -> float:
        """Centimetres on the table to pixels: ``cm * px_per_cm``."""
        return cm * self.px_per_cm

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
