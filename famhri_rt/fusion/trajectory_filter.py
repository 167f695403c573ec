"""The gaze trajectory filter f(gaze points, candidate centres) -> referred object.

Paper (FAM-HRI, "Gaze trajectory filter function"), for the N gaze points
g_0..g_{N-1} of a word window (time order, px, in the window's reference image)
and the centres c_i of the detections of the target category:

1. Find fixations (:mod:`famhri_rt.fusion.fixations`): OPTICS (MinPts 3,
   eps inf), time-contiguous segments of >= 3 samples, MEC per segment, valid
   when the MEC radius is within the dispersion bound.
2. If a valid fixation on a candidate exists, choose
   i* = argmin_i ||o - c_i|| with o the winning fixation's MEC centre.
3. Otherwise choose i* = argmin_i sum_n exp(alpha (n - N)) ||g_n - c_i||,
   alpha = min(0.60, 0.1 N) for N > 3 (the paper), alpha = 0.6 for N = 2, 3
   (the paper: 0 and 0.3; ``FusionParams.short_alpha``, see
   :mod:`famhri_rt.fusion.weights`).

N = 0 gives no answer; N = 1 and N = 2 skip step 1 (OPTICS needs MinPts = 3
points) and use step 3 (N = 1: the centre closest to the one sample).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from famhri_rt.fusion.candidate import Candidate, centres
from famhri_rt.fusion.fixations import choose_fixation, find_fixations
from famhri_rt.fusion.params import FusionParams
from famhri_rt.fusion.result import FilterResult
from famhri_rt.fusion.weights import exponential_weights, weighted_costs, weighted_median

__all__ = ["weighted_choice", "fixation_choice", "trajectory_filter"]


def weighted_choice(gaze: np.ndarray, candidates: Sequence[Candidate], weights: np.ndarray) -> FilterResult:
    """argmin_i sum_n w_n ||g_n - c_i|| (ties: the first candidate); no answer if N or M is 0."""
    g = np.asarray(gaze, dtype=float).reshape(-1, 2)
    if g.shape[0] == 0 or not candidates:
        return FilterResult(None, "none", n_samples=g.shape[0])
    w = np.asarray(weights, dtype=float)
    costs = weighted_costs(g, centres(candidates), w)
    return FilterResult(
        index=int(np.argmin(costs)),
        rule="weighted",
        point=weighted_median(g, w),
        costs=costs,
        n_samples=g.shape[0],
    )


def fixation_choice(gaze: np.ndarray, candidates: Sequence[Candidate], params: FusionParams) -> FilterResult:
    """Closest centre to the winning valid fixation's MEC centre; no answer without one."""
    g = np.asarray(gaze, dtype=float).reshape(-1, 2)
    fix = choose_fixation(find_fixations(g, params), candidates, params) if candidates else None
    if fix is None:
        return FilterResult(None, "none", n_samples=g.shape[0])
    costs = np.linalg.norm(centres(candidates) - fix.centre, axis=1)
    return FilterResult(
        index=int(np.argmin(costs)),
        rule="fixation",
        point=fix.centre.copy(),
        costs=costs,
        fixation=fix,
        n_samples=g.shape[0],
    )


def trajectory_filter(
    gaze: np.ndarray, candidates: Sequence[Candidate], params: FusionParams | None = None
) -> FilterResult:
    """The paper's full filter: a valid fixation if there is one, else the recency-weighted distance."""
    p = params or FusionParams()
    g = np.asarray(gaze, dtype=float).reshape(-1, 2)
    result = fixation_choice(g, candidates, p)
    if result.answered:
        return result
    return weighted_choice(g, candidates, exponential_weights(g.shape[0], p.alpha_cap, p.alpha_slope, p.short_alpha))
