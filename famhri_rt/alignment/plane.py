"""The table plane: a homography from human-view to robot-view pixels, and what it says about the candidates.

Both cameras see the table top, a plane. Pinhole images of one plane are
related by a homography ``H`` (3x3, human px -> robot px, up to scale): for a
table point ``X``, ``x_r ~ H x_h``. ``H`` is fitted with RANSAC (MAGSAC++) to
matches *off the objects*: human points inside the referred box and robot
points inside any candidate box are left out (they are above the plane), and
the objects of other categories, the robot and the floor fall out as outliers.
The glasses' real camera is a fisheye: undistort its points first (a
homography holds between pinhole images only).

The referred object's footprint centre ``f_h`` (:mod:`.footprint`) is a table
point, so ``p = H f_h`` is where it stands in the robot image. Each candidate
``i`` gets ``d_i``, the distance of ``p`` from its own footprint centre in units
of its half width ``a_i``: about 0.5 or less for the right object, at least
about 2.4 for a twin (the layouts keep 4.5 cm between objects).

The fit is *trusted* when it has enough inliers overall and near the
footprint (where the map is used), the footprint maps inside the robot image,
and the map's local Jacobian is orientation-preserving with singular values
within ``exp(+-max_log_scale)`` (a real plane seen by two cameras from above).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np

from famhri_rt.alignment.footprint import Footprint
from famhri_rt.alignment.geometry import (
    Box,
    apply_homography,
    box_contains,
    homography_jacobian,
)
from famhri_rt.alignment.matching import Matches
from famhri_rt.alignment.params import AlignmentParams

__all__ = ["PlaneEvidence", "PlaneFit", "fit_homography", "fit_table_plane", "plane_evidence"]


@dataclass(frozen=True)
class PlaneFit:
    """A fitted table homography and how far to trust it at the query point.

    ``H`` maps human px to robot px (``None`` when no fit); ``inliers`` counts
    RANSAC inliers, ``local_inliers`` those within the local radius of the
    query; ``used`` the matches offered to RANSAC; ``ok`` says whether it is
    trusted and ``reason`` why not.
    """

    H: np.ndarray | None
    inliers: int
    local_inliers: int
    used: int
    ok: bool
    reason: str = ""
    inlier_mask: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool), repr=False, compare=False)


@dataclass(frozen=True)
class PlaneEvidence:
    """Where the referred footprint lands in the robot view (``mapped``, px) and its distance ``d`` to each candidate."""

    mapped: tuple[float, float]
    distances: tuple[float, ...]


def fit_homography(src: np.ndarray, dst: np.ndarray, threshold: float = 4.0, iters: int = 5000,
                   confidence: float = 0.999) -> tuple[np.ndarray | None, np.ndarray]:
    """RANSAC (MAGSAC++) homography ``dst ~ H src`` from point pairs ``(N, 2)``; ``(None, all False)`` on failure."""
    src = np.asarray(src, dtype=np.float64).reshape(-1, 2)
    dst = np.asarray(dst, dtype=np.float64).reshape(-1, 2)
    none = np.zeros(len(src), dtype=bool)
    if len(src) < 4:
        return None, none
    try:
        H, mask = cv2.findHomography(src, dst, cv2.USAC_MAGSAC, threshold, maxIters=iters, confidence=confidence)
    except cv2.error:
        return None, none
    if H is None or mask is None or not np.all(np.isfinite(H)):
        return None, none
    return H / H[2, 2] if abs(H[2, 2]) > 1e-12 else H, mask.ravel().astype(bool)


def fit_table_plane(matches: Matches, target_box: Box, candidate_boxes: Sequence[Box], query: tuple[float, float],
                    robot_size: tuple[int, int], params: AlignmentParams) -> PlaneFit:
    """Fit ``H`` to the off-object matches and judge it at ``query`` (human px); see the module docstring."""
    if len(matches) == 0:
        return PlaneFit(None, 0, 0, 0, False, "no matches")
    x0, y0, x1, y1 = target_box
    margin = params.exclude_margin * max(x1 - x0, y1 - y0)
    keep = ~box_contains(target_box, matches.human, margin)
    for box in candidate_boxes:
        keep &= ~box_contains(box, matches.robot, params.exclude_margin * max(box[2] - box[0], box[3] - box[1]))
    off = matches.subset(keep)
    if len(off) < max(8, params.min_inliers):
        return PlaneFit(None, 0, 0, len(off), False, f"{len(off)} table matches (< {max(8, params.min_inliers)})")
    H, inl = fit_homography(off.human, off.robot, params.ransac_threshold, params.ransac_iters, params.ransac_confidence)
    if H is None:
        return PlaneFit(None, 0, 0, len(off), False, "RANSAC found no homography")
    radius = max(params.local_grow * 0.5 * max(x1 - x0, y1 - y0), params.local_min_radius)
    near = np.hypot(off.human[:, 0] - query[0], off.human[:, 1] - query[1]) <= radius
    n_in, n_local = int(inl.sum()), int((inl & near).sum())
    reason = _distrust(H, n_in, n_local, query, robot_size, params)
    return PlaneFit(H, n_in, n_local, len(off), not reason, reason, inl)


def _distrust(H: np.ndarray, n_in: int, n_local: int, query: tuple[float, float], robot_size: tuple[int, int],
              params: AlignmentParams) -> str:
    """Why the fit is not trusted at ``query`` ("" when it is); see the module docstring."""
    if n_in < params.min_inliers:
        return f"{n_in} plane inliers (< {params.min_inliers})"
    if n_local < params.min_local_inliers:
        return f"{n_local} plane inliers near the object (< {params.min_local_inliers})"
    p = apply_homography(H, np.array([query]))[0]
    w, h = robot_size
    if not np.all(np.isfinite(p)) or not (-0.1 * w <= p[0] <= 1.1 * w and -0.1 * h <= p[1] <= 1.1 * h):
        return "the footprint maps outside the robot image"
    return local_map_problem(H, query, params.max_log_scale, "the object")


def local_map_problem(H: np.ndarray, point: tuple[float, float], max_log_scale: float, where: str) -> str:
    """Why the homography cannot be trusted near ``point`` ("" when it can): it mirrors the image there
    (``det J <= 0``), or it stretches or shrinks it by more than ``exp(max_log_scale)`` (singular values of J)."""
    J = homography_jacobian(H, point)
    if not np.all(np.isfinite(J)) or np.linalg.det(J) <= 0.0:
        return f"the plane map mirrors the image at {where}"
    sv = np.linalg.svd(J, compute_uv=False)
    if np.max(np.abs(np.log(np.maximum(sv, 1e-12)))) > max_log_scale:
        return f"the plane map is degenerate at {where}"
    return ""


def plane_evidence(fit: PlaneFit, target: Footprint, candidates: Sequence[Footprint]) -> PlaneEvidence | None:
    """Map the referred footprint centre through ``fit.H``; distances to each candidate footprint (units of ``a_i``)."""
    if fit.H is None:
        return None
    p = apply_homography(fit.H, np.array([target.centre]))[0]
    if not np.all(np.isfinite(p)):
        return None
    return PlaneEvidence((float(p[0]), float(p[1])), tuple(c.distance(p) for c in candidates))
