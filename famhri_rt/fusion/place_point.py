"""The place a user looked at on the table: a fixation's centre, else the settled end of the window.

An object target has regions for the gaze to fall near; a place (``there``)
has only the gaze. For the N gaze pixels of a position target's window (time
order, one image):

1. **A fixation.** The window's fixations (:func:`~famhri_rt.fusion.fixations.find_fixations`:
   the OPTICS segments and the MEC dispersion bound used for objects); the
   longest wins, ties to the latest: the user dwells where they mean.
2. **Else the settled tail.** A short word at 10 Hz holds 3-4 samples, the first
   ones often still on the saccade from the previous target. The tail is the
   longest run of last samples whose minimum enclosing circle stays within the
   dispersion bound for its length (:meth:`FusionParams.fixation_limit_px`);
   at least the last sample.

The point is the geometric median of the chosen samples,
``argmin_p sum_n ||g_n - p||`` (px), which one stray sample cannot drag away as
it drags a mean.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from famhri_rt.fusion.fixations import find_fixations
from famhri_rt.fusion.mec import min_enclosing_circle
from famhri_rt.fusion.params import FusionParams
from famhri_rt.fusion.weights import uniform_weights, weighted_median

__all__ = ["PlacePoint", "place_point"]


@dataclass(frozen=True)
class PlacePoint:
    """The looked-at point ``uv`` (px), the samples ``[start, stop)`` it stands on, and how they were chosen."""

    uv: np.ndarray
    start: int
    stop: int
    how: Literal["fixation", "settled_tail"]

    @property
    def samples(self) -> int:
        """Gaze samples behind the point."""
        return self.stop - self.start


def settled_tail(gaze: np.ndarray, params: FusionParams) -> int:
    """Start index of the longest run of last samples whose MEC radius is within the dispersion bound (px)."""
    n = gaze.shape[0]
    start = n - 1
    for k in range(n - 2, -1, -1):
        if min_enclosing_circle(gaze[k:]).radius > params.fixation_limit_px(n - k):
            break
        start = k
    return start


def place_point(gaze: np.ndarray, params: FusionParams = FusionParams()) -> PlacePoint | None:
    """The point looked at in (N, 2) gaze pixels of finite samples (time order); ``None`` without a sample.

    ``params`` must already be scaled to the image (:meth:`FusionParams.with_scale`).
    """
    g = np.asarray(gaze, dtype=float).reshape(-1, 2)
    if g.shape[0] == 0:
        return None
    fixations = find_fixations(g, params)
    if fixations:
        best = max(fixations, key=lambda f: (f.segment.length, f.segment.start))
        start, stop, how = best.segment.start, best.segment.stop, "fixation"
    else:
        start, stop, how = settled_tail(g, params), g.shape[0], "settled_tail"
    sub = g[start:stop]
    return PlacePoint(weighted_median(sub, uniform_weights(sub.shape[0])), start, stop, how)  # type: ignore[arg-type]
