"""The paper's alignment: count matches from the human-view box inside each robot-view detection.

Of the matches whose human-view point lies on the referred object (inside its
mask, or its box when no mask is given), each robot-view point votes for the
candidate whose mask (or box) contains it; a point inside several boxes votes
for the smallest (the paper's rule for image points). The candidate with
the most votes is the paper's answer. Twins share their texture, so most of
their matches fail the ratio test or split between them; the votes that
remain come from what tells them apart (labels, the side each one shows).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from famhri_rt.alignment.geometry import Box, box_contains
from famhri_rt.alignment.inputs import Candidate, Target
from famhri_rt.alignment.matching import Matches

__all__ = ["BoxVotes", "count_box_votes", "inside"]


@dataclass(frozen=True)
class BoxVotes:
    """``votes[i]`` matches of the referred object landed on candidate ``i``; ``on_target`` started on it."""

    votes: tuple[int, ...]
    on_target: int

    @property
    def total(self) -> int:
        """Votes that landed on some candidate."""
        return int(sum(self.votes))


def inside(points: np.ndarray, box: Box, mask: np.ndarray | None) -> np.ndarray:
    """Boolean ``(N,)``: points ``(N, 2)`` (px) on ``mask`` if given, else inside ``box``."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    if mask is None:
        return box_contains(box, p)
    h, w = mask.shape
    c = np.floor(p[:, 0]).astype(np.int64)
    r = np.floor(p[:, 1]).astype(np.int64)
    ok = (c >= 0) & (c < w) & (r >= 0) & (r < h)
    out = np.zeros(len(p), dtype=bool)
    out[ok] = mask[r[ok], c[ok]]
    return out


def count_box_votes(matches: Matches, target: Target, candidates: Sequence[Candidate]) -> BoxVotes:
    """Votes per candidate (see the module docstring)."""
    n = len(candidates)
    if len(matches) == 0 or n == 0:
        return BoxVotes((0,) * n, 0)
    on = inside(matches.human, target.box, target.mask)
    robot = matches.robot[on]
    hit = np.stack([inside(robot, c.box, c.mask) for c in candidates], axis=1) if len(robot) else np.zeros((0, n), bool)
    area = np.array([max(c.box[2] - c.box[0], 0.0) * max(c.box[3] - c.box[1], 0.0) for c in candidates])
    cost = np.where(hit, area[None, :], np.inf)
    landed = np.isfinite(cost).any(axis=1)
    owner = np.argmin(cost[landed], axis=1) if landed.any() else np.zeros(0, dtype=np.int64)
    counts = np.bincount(owner, minlength=n)
    return BoxVotes(tuple(int(c) for c in counts), int(on.sum()))
