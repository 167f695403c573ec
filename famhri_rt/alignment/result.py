"""The alignment's answer: which robot-view object, how sure, on what evidence."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

__all__ = ["AlignmentResult", "Evidence"]

#: Which evidence decided: the table plane, the box votes, both agreeing, the
#: only candidate there was, or nothing (no candidate, or no evidence at all).
Evidence = Literal["plane", "votes", "plane+votes", "only_candidate", "none"]


@dataclass(frozen=True)
class AlignmentResult:
    """Outcome of :func:`famhri_rt.alignment.align`.

    Attributes:
        object_id: the chosen robot-view candidate (the best guess even when
            ``weak``); ``None`` only when there was no candidate.
        confidence: posterior probability of the choice, in [0, 1].
        decided_by: the evidence that decided (see :data:`Evidence`).
        weak: the evidence is too weak to act on without asking the user.
        reason: why it is weak ("" otherwise).
        candidate_ids: the candidates, in the order given.
        posterior: posterior probability of each candidate.
        votes: box votes per candidate (the paper's count).
        votes_choice: the paper's answer (most votes; ``None`` without votes).
        plane_ok: whether the table homography was trusted.
        plane_reason: why it was not ("" when trusted).
        plane_inliers, plane_local_inliers: RANSAC inliers, all and near the object.
        plane_distances: distance of the mapped footprint from each candidate's
            (units of the candidate's half width), ``None`` without a fit.
        plane_choice: the nearest candidate by the plane (``None`` unless trusted).
        mapped_footprint: the referred footprint centre in the robot image (px).
        matches: matches found (all tilts pooled).
        tilts_tried: the human-view tilts that were run.
        views_tried: the robot sets matched, as ``(pass, view)`` indices into ``params.passes`` and
            its ``robot_views``, in order (one per match run).
    """

    object_id: str | None
    confidence: float
    decided_by: Evidence
    weak: bool
    reason: str
    candidate_ids: tuple[str, ...]
    posterior: tuple[float, ...]
    votes: tuple[int, ...]
    votes_choice: str | None
    plane_ok: bool
    plane_reason: str
    plane_inliers: int
    plane_local_inliers: int
    plane_distances: tuple[float, ...] | None
    plane_choice: str | None
    mapped_footprint: tuple[float, float] | None
    matches: int
    tilts_tried: tuple[float, ...]
    views_tried: tuple[tuple[int, int], ...] = ()

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dictionary of every field."""
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in self.__dict__.items()}
