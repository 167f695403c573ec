"""Fixations of a word window: OPTICS clusters, time-contiguous segments, a valid MEC.

Pipeline (paper, "Gaze trajectory filter function"; the open points filled in
as documented in ``docs/fusion.md``), for the N gaze points of one window:

1. OPTICS, MinPts = 3, eps = inf (N < 3: no fixation).
2. Clusters at every density level of the OPTICS ordering (every DBSCAN cut
   eps' the ordering holds; :func:`famhri_rt.fusion.optics.cluster_levels`).
3. Segments: maximal time-contiguous runs of one cluster of at least
   ``max(3, ceil(N / 3))`` samples (the paper's 3 at its 10 Hz; a dwell of a
   third of the word at 30 and 90 Hz, see :mod:`famhri_rt.fusion.params`).
4. A segment is a *fixation* when its minimum enclosing circle (MEC) has a
   radius within the dispersion bound of the order of the gaze error
   (:meth:`FusionParams.fixation_limit_px`, 2.82 cm, growing slowly for long
   segments), as in dispersion-threshold fixation detectors such as I-DT.
   Only maximal fixations are kept: a valid segment inside a longer valid one is
   the same fixation seen at a denser level.
5. A fixation the gaze passes through (enters from one side and leaves on the
   other, strictly inside the window) is a pause of a sweep and is dropped
   (:func:`passing_through`).

Looking at every level, rather than one cut, lets a fixation be found both
when its samples scatter widely (it is one cluster only at a coarse level) and
when a slow sweep chains onto it (at coarse levels fixation and sweep are one
cluster whose MEC is too large; at a finer level the fixation stands alone).

:func:`choose_fixation` then picks the winner among the fixations that lie on a
candidate: the longest (most samples), ties to the latest; or the latest.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from famhri_rt.fusion.candidate import Candidate
from famhri_rt.fusion.mec import Circle, min_enclosing_circle
from famhri_rt.fusion.optics import OpticsResult, cluster_levels, optics
from famhri_rt.fusion.params import FusionParams
from famhri_rt.fusion.segments import Segment, contiguous_segments

__all__ = ["Fixation", "candidate_segments", "find_fixations", "passing_through", "on_candidate", "choose_fixation"]


@dataclass(frozen=True)
class Fixation:
    """A time-contiguous cluster segment whose MEC is within the dispersion bound (px)."""

    segment: Segment
    circle: Circle

    @property
    def centre(self) -> np.ndarray:
        """MEC centre o (px), the fixation's position."""
        return self.circle.centre


def candidate_segments(result: OpticsResult, min_len: int) -> list[Segment]:
    """Distinct time-contiguous runs (>= ``min_len`` samples) of clusters at any OPTICS level.

    The levels are the distinct reachability and core distances (where the
    clustering can change; values equal up to rounding merged). Sorted longest
    first, then by start.
    """
    reach = result.reachability[np.isfinite(result.reachability)]
    levels = np.unique(np.concatenate([reach, result.core_distance]))
    if levels.size > 1:
        levels = levels[np.concatenate([[True], np.diff(levels) > 1e-9 * levels[1:]])]
    segments = contiguous_segments(cluster_levels(result, levels), min_len)
    return sorted(segments, key=lambda sg: (-sg.length, sg.start))


def find_fixations(gaze: np.ndarray, params: FusionParams) -> list[Fixation]:
    """The maximal valid fixations of (N, 2) gaze points (px, time order), sorted by start.

    Fewer than ``min_pts`` points: ``[]`` (OPTICS cannot run). Segments shorter than
    :meth:`FusionParams.min_fixation_samples` are not fixations; with
    ``params.drop_passing`` pauses the gaze passes through are dropped.
    """
    g = np.asarray(gaze, dtype=float)
    if g.shape[0] < params.min_pts:
        return []
    result = optics(g, params.min_pts)
    accepted: list[Fixation] = []
    for seg in candidate_segments(result, params.min_fixation_samples(g.shape[0])):
        if any(f.segment.start <= seg.start and seg.stop <= f.segment.stop for f in accepted):
            continue  # the same fixation at a denser level
        limit = params.fixation_limit_px(seg.length)
        sub = result.distances[seg.start : seg.stop, seg.start : seg.stop]
        if sub.max() > 2.0 * limit:  # the MEC radius is at least half the diameter
            continue
        circle = min_enclosing_circle(g[seg.start : seg.stop])
        if circle.radius <= limit:
            accepted.append(Fixation(seg, circle))
    if params.drop_passing:
        accepted = [f for f in accepted if not passing_through(f, g, params.fixation_radius_px)]
    return sorted(accepted, key=lambda f: (f.segment.start, f.segment.stop))


def passing_through(fix: Fixation, gaze: np.ndarray, bound: float) -> bool:
    """True when the fixation is a pause on the way: the gaze arrives from one side, farther than
    ``bound`` px, and leaves it on the other (entry and exit directions less than 90 degrees apart).

    Only a fixation strictly inside the window can pass; the entry (exit) point is the nearest
    sample before (after) the segment that lies outside the MEC grown by ``bound``.
    """
    s0, s1 = fix.segment.start, fix.segment.stop
    if s0 == 0 or s1 == gaze.shape[0]:
        return False
    o, reach = fix.centre, fix.circle.radius + bound
    before = [n for n in range(s0 - 1, -1, -1) if np.linalg.norm(gaze[n] - o) > reach]
    after = [n for n in range(s1, gaze.shape[0]) if np.linalg.norm(gaze[n] - o) > reach]
    if not before or not after:
        return False
    entry = o - gaze[before[0]]
    leave = gaze[after[0]] - o
    return float(entry @ leave) > 0.0


def on_candidate(fix: Fixation, candidates: Sequence[Candidate], params: FusionParams) -> bool:
    """True when the fixation's centre lies within the gaze-error bound of some candidate's region.

    The bound is ``fixation_radius_px`` (mean + 2 sd of the gaze error): a fixation on
    an object has its centre within the gaze error of the object's mask (or box).
    A fixation farther from every detection of the category is a look at something
    else (another kind of object, the table): it says nothing about which candidate
    is meant.
    """
    return any(float(c.region_distance(fix.centre)) <= params.fixation_radius_px for c in candidates)


def choose_fixation(
    fixations: Sequence[Fixation], candidates: Sequence[Candidate], params: FusionParams
) -> Fixation | None:
    """The winning fixation on a candidate, or ``None`` when no fixation lies on one.

    ``segment_choice == "longest"`` (default): most samples, ties to the latest;
    ``"latest"``: the one that starts last.
    """
    if params.segment_choice == "latest":
        ranked = sorted(fixations, key=lambda f: -f.segment.start)
    else:
        ranked = sorted(fixations, key=lambda f: (-f.segment.length, -f.segment.start))
    for fix in ranked:  # lazily: the mask distance is the expensive part
        if on_candidate(fix, candidates, params):
            return fix
    return None
