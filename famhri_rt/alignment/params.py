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
* ``robot_views``: the simulated views of the robot frame
  (:class:`~.affine_view.AffineView`, ASIFT's tilts made on the robot side
  when the frame arrives); each human tilt is matched against each view's
  set in turn, with the same early exit: in this order in the first pass, in
  a later one the views that found the most local inliers before first;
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

from famhri_rt.alignment.affine_view import IDENTITY, AffineView

__all__ = ["DEFAULT_PASSES", "ROBOT_VIEWS", "AlignmentParams", "MatchPass"]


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
    robot_views: tuple[AffineView, ...] = (IDENTITY,)

    def __post_init__(self) -> None:
        if not self.tilts or any(not 0.0 < t <= 4.0 for t in self.tilts):
            raise ValueError("tilts must be a non-empty tuple of factors in (0, 4]")
        if not self.robot_views or len(set(self.robot_views)) != len(self.robot_views):
            raise ValueError("robot_views must be a non-empty tuple of distinct AffineView")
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


#: ASIFT's first views of the robot frame (:mod:`.affine_view`): the frame itself, then a compression to
#: 0.5 across 0, 144 and 36 deg: the order in which they settled most trials of
#: ``bench_alignment.py --trials 40`` (seed 0) when all 14 views down to a tilt of 0.3 were tried.
ROBOT_VIEWS: tuple[AffineView, ...] = (IDENTITY, AffineView(0.5, 0.0), AffineView(0.5, 144.0), AffineView(0.5, 36.0))

#: Two passes, each matching one untilted human window against the four simulated views of the robot frame
#: (:data:`ROBOT_VIEWS`, made when the frame arrives): the tilts are simulated on the robot side, so a call
#: runs SIFT once per pass on the human window instead of once per tilt. The first pass matches the human
#: window at scale 0.5 (SIFT's doubling brings it back to the glasses' own resolution) against the robot
#: frame at 0.5; the second, run only while no plane is trusted, matches it at scale 1.0 against the frame
#: at 0.7 in windows twice as wide, the views that found the most local inliers in the first pass first,
#: and a fifth, compressed to 0.3 across 0 deg, last (a table point that the four leave extrapolated,
#: ``bench_latency.py``'s ``put_this_there`` seed 7). Both resample the human window to at most 400 px. On
#: ``bench_alignment.py --trials 40``, seeds 0-2 (480 trials), every trial trusts a plane and every answer is
#: right (issue 13; the passes before it, human-side tilts 1.0, 0.5, 0.3 and a dense second pass, left
#: 3 trials without a plane and 1 wrong).
DEFAULT_PASSES: tuple[MatchPass, ...] = (
    MatchPass(robot_scale=0.5, human_scale=0.5, human_min_half=160.0, tilts=(1.0,), human_max_side=400.0,
              robot_views=ROBOT_VIEWS),
    MatchPass(robot_scale=0.7, human_scale=1.0, human_min_half=160.0, tilts=(1.0,), human_max_side=400.0,
              robot_views=ROBOT_VIEWS + (AffineView(0.3, 0.0),), robot_grow=8.0, robot_min_half=300.0),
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
