"""Deterministic conflict resolution: from one word window's gaze to a typed decision.

Rules (paper, "Deterministic Conflict Resolution Strategy"; SPEC section 6), in order:

0. No candidate (no detection of the category), or every candidate already
   refused by the user (``rejected``): ``give_up``.
1. Run the trajectory filter (``method``, default ``full``) on the usable gaze
   points (finite ones, in time order) against the remaining candidates.
2. C1: the filter chose candidate i* with fused gaze point p (MEC centre, or the
   weighted geometric median). If d(p, region(i*)) <= threshold, ``select`` i*
   with a confirmation request. region = mask polygon, else box; d = 0 inside;
   threshold = ``select_distance_px`` if set, else 5 cm * ``px_per_cm``
   (80 px at the paper's default scale).
3. C2: no usable gaze, no answer from the filter, or p farther than the
   threshold from i*: ``widen`` the window by one word on each side - unless it
   was already widened (``widened=True``), then
4. C3: ``ask_each`` candidate in turn, ordered by the filter's cost when it
   answered (most likely first), else in the order given.

The function is pure: same inputs, same decision.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from famhri_rt.fusion.candidate import Candidate
from famhri_rt.fusion.decision import AskEach, Decision, GiveUp, Select, Widen, WidenReason
from famhri_rt.fusion.methods import DEFAULT_METHOD, run_method
from famhri_rt.fusion.params import FusionParams

__all__ = ["usable_gaze", "resolve"]


def usable_gaze(gaze: np.ndarray | Sequence[Sequence[float | None]]) -> np.ndarray:
    """The finite gaze points in time order, shape (N, 2); rows with a missing or non-finite value dropped."""
    rows = [r for r in gaze if r is not None and len(r) == 2 and all(v is not None for v in r)]
    g = np.asarray(rows, dtype=float).reshape(-1, 2)
    return g[np.all(np.isfinite(g), axis=1)]


def _not_found(reason: WidenReason, message: str, order: list[str], widened: bool) -> Decision:
    if not widened:
        return Widen(reason=reason, message=message + "; widen the window by one word on each side")
    return AskEach(candidates=tuple(order), reason=reason, message=message + " after widening; ask about each")


def resolve(
    gaze: np.ndarray | Sequence[Sequence[float | None]],
    candidates: Sequence[Candidate],
    method: str = DEFAULT_METHOD,
    params: FusionParams | None = None,
    widened: bool = False,
    rejected: Iterable[str] = (),
) -> Decision:
    """Decide what to do about one target from its word window's gaze points (px, time order)."""
    p = params or FusionParams()
    if not candidates:
        return GiveUp(reason="no_candidates", message="no detection of the target category in the human view")
    refused = set(rejected)
    active = [c for c in candidates if c.id not in refused]
    if not active:
        return GiveUp(reason="all_rejected", message="the user refused every candidate of the category")
    given_order = [c.id for c in active]
    g = usable_gaze(gaze)
    if g.shape[0] == 0:
        return _not_found("no_gaze", "no usable gaze point in the word window", given_order, widened)
    result = run_method(method, g, active, p)
    if result.index is None or result.point is None:
        return _not_found("no_fixation", f"method {method!r} found no valid fixation", given_order, widened)
    order = [active[i].id for i in result.ranking()]
    chosen = active[result.index]
    dist = float(chosen.region_distance(result.point))
    if dist <= p.select_px:
        return Select(
            id=chosen.id,
            candidates=tuple(order),
            point=(float(result.point[0]), float(result.point[1])),
            distance_px=dist,
            threshold_px=p.select_px,
            rule=result.rule,
        )
    msg = f"fused gaze point {dist:.0f} px from {chosen.id} (threshold {p.select_px:.0f} px)"
    return _not_found("gaze_off_objects", msg, order, widened)
