"""Parameters of the multi-view alignment (pixels unless stated).

Passes: matching runs in rounds (:class:`MatchPass`). The first is cheap and
settles most cases; a second, denser one (robot image at a finer scale, more
keypoints, wider windows) runs only when the first found no trusted
table plane. Per pass:

* ``human_scale`` / ``robot_scale``: resampling of each window before feature
  detection (cost goes with the square; SIFT doubles its input again);
* ``human_min_half``: the human window is a square around the referred box,
  half side ``max(human_grow * size / 2, human_min_half)``, ``size`` the box's
  longer side (at the glasses' scale, about 600 px per metre at 0.8 m, 160 px
  is 27 cm of table on each side);
* ``tilts``: horizontal compressions of the human window (:mod:`.features`);
  a pass stops at the first tilt whose plane is trusted with at least
  ``early_exit_local_inliers`` local inliers;
* ``dense``: ask the backend for more keypoints (SIFT: a lower contrast threshold);
* ``human_max_side``: the longest side (px) a human window is resampled to
  (``0`` keeps ``human_scale``): a big object's window (a plate seen from
  near, 900 px) is shrunk, since SIFT's cost goes with the window's area and
  its keypoints are scale invariant.

* ``robot_grow``, ``robot_min_half``: the robot windows are squares around
  every candidate, half side ``max(robot_grow * size / 2, robot_min_half)``,
  merged where they overlap; the second pass looks at more of the table.

Plane: RANSAC (MAGSAC++) threshold in robot-view pixels; the fit is trusted
when it has ``min_inliers`` inliers in all and ``min_local_inliers`` of them
within ``local_radius`` (human px, ``local_grow`` times half the box size,
at least ``local_min_radius``) of the referred object's footprint, where the
map is used.

Evidence model (see ``docs/alignment.md``): the plane gives each candidate
``L_p = eps + exp(-d^2 / (2 sigma^2))`` with ``d`` the distance of the mapped
footprint from the candidate's footprint in units of the candidate's half
width; box votes give ``L_v = rho^v`` for ``v`` votes (``rho`` the odds that a
vote lands on the right object rather than a twin). The posterior is their
normalised product; below ``min_confidence`` the result is weak.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["DEFAULT_PASSES", "AlignmentParams", "MatchPass"]


@dataclass(frozen=True)
class MatchPass:
    """One round of feature matching (see the module docstring)."""

    robot_scale: float
    human_scale: float
    human_min_half: float
    tilts: tuple[float, ...]
    dense: bool = False
    robot_grow: float = 4.0
    robot_min_half: float = 200.0
    human_max_side: float = 0.0

    def __post_init__(self) -> None:
        if not self.tilts or any(not 0.0 < t <= 4.0 for t in self.tilts):
            raise ValueError("tilts must be a non-empty tuple of factors in (0, 4]")
        if not (0.0 < self.robot_scale <= 4.0 and 0.0 < self.human_scale <= 4.0):
            raise ValueError("scales must be in (0, 4]")
        if self.human_max_side < 0.0:
            raise ValueError("human_max_side must be >= 0 (0: no cap)")

    def human_scale_for(self, rect_side: float) -> float:
        """The human window's scale: ``human_scale``, lowered so that a window of longer side
        ``rect_side`` (px) is resampled to at most ``human_max_side`` px (0: no cap)."""
        if self.human_max_side <= 0.0 or rect_side <= 0.0:
            return self.human_scale
        return min(self.human_scale, self.human_max_side / rect_side)


#: Cheap first pass, then a denser one when no plane was trusted. The first
#: pass's human window is matched at scale 0.5 (SIFT's doubling brings it back
#: to the glasses' own resolution: a quarter of the pixels of scale 1.0, a
#: third of the keypoints); the second pass's window is resampled to at most
#: 600 px and tries the half-width tilt first: a view that the first pass could
#: not match is mostly a steep one, and the tilt costs half the untilted
#: window (``bench_alignment.py --trials 40``, seeds 0-2: the same answers at
#: every angle, half as many calls over 150 ms). Both kept every angle's rate
#: of ``bench_alignment.py`` (issue 13).
DEFAULT_PASSES: tuple[MatchPass, ...] = (
    MatchPass(robot_scale=0.5, human_scale=0.5, human_min_half=160.0, tilts=(1.0, 0.5, 0.3)),
    MatchPass(robot_scale=0.7, human_scale=1.0, human_min_half=250.0, tilts=(0.5, 1.0, 0.3), dense=True,
              robot_grow=8.0, robot_min_half=300.0, human_max_side=600.0),
)


@dataclass(frozen=True)
class AlignmentParams:
    """Every threshold of the alignment (px, counts, dimensionless)."""

    passes: tuple[MatchPass, ...] = DEFAULT_PASSES
    human_grow: float = 5.0
    early_exit_local_inliers: int = 15
    exclude_margin: float = 0.1
    ransac_threshold: float = 4.0
    ransac_iters: int = 5000
    ransac_confidence: float = 0.999
    min_inliers: int = 12
    min_local_inliers: int = 4
    local_grow: float = 3.0
    local_min_radius: float = 150.0
    max_log_scale: float = 3.0
    plane_sigma: float = 0.8
    plane_eps: float = 0.002
    vote_odds: float = 1.05
    min_votes: int = 3
    min_confidence: float = 0.8

    def __post_init__(self) -> None:
        if not self.passes:
            raise ValueError("passes must hold at least one MatchPass")
        if self.ransac_threshold <= 0 or self.plane_sigma <= 0 or self.plane_eps < 0:
            raise ValueError("ransac_threshold and plane_sigma must be > 0, plane_eps >= 0")
        if self.vote_odds < 1.0:
            raise ValueError("vote_odds must be >= 1 (1 ignores the votes)")
        if not 0.0 <= self.min_confidence <= 1.0:
            raise ValueError("min_confidence must be in [0, 1]")
