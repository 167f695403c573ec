"""A gazed table point from the glasses view mapped into the robot view through the local table plane.

For "put it there on the table" the referred target is a position, not an
object: the fused gaze point ``uv`` (human px) lies on the table, and the robot
needs the same table point in its own image, ``p`` (robot px), which the scene
camera then turns into a table position. Images only, no camera pose.

Both cameras see the table top, a plane, so table pixels of the two images are
related by a homography ``x_r ~ H x_h`` (3x3, human px -> robot px; see
:mod:`.plane`). Here ``H`` is fitted *around* ``uv``:

1. Human window: a square of half side ``MatchPass.human_min_half`` (px)
   centred on ``uv``; robot: the whole image (or ``robot_rect``), or the
   precomputed :func:`~famhri_rt.alignment.align.robot_features` of the frame.
2. Features and matches per pass, tilt and robot view, as in :func:`~.align.align`
   (SIFT + RootSIFT, ratio test, mutual check; tilts compress the human
   window horizontally). Keypoints inside ``human_exclude`` / ``robot_exclude``
   boxes (e.g. the detections: above the plane) grown by
   ``exclude_margin`` of their size are left out; the rest of the objects, the
   arm and the floor fall out as RANSAC outliers.
3. ``H`` by MAGSAC++ (:func:`.plane.fit_homography`, ``ransac_*``), then
   ``p = H uv``. The best fit over passes and tilts is kept by
   (trusted, local inliers, inliers); a pass stops at a trusted fit with
   ``early_exit_local_inliers`` local inliers, the next runs only while none is trusted.

Trusted (``weak=False``) when all hold: at least ``min_inliers`` inliers;
at least ``min_local_inliers`` within ``local_min_radius`` human px of ``uv``;
``uv`` inside the convex hull of those local inliers (interpolated, not
extrapolated); ``p`` inside the robot image; the Jacobian of ``H`` at ``uv``
orientation-preserving with singular values within ``exp(+-max_log_scale)``.
Otherwise the result is ``weak`` with the ``reason``, and ``robot_uv`` is
still the best guess when a fit exists (``None`` without one).

Pixels are continuous, the image spanning ``[0, W] x [0, H]`` (the boxes'
convention, :mod:`.geometry`); a gaze-package pixel (centres at integers) is
``(u + 0.5, v + 0.5)`` here. The point must be on the table: a gaze point on
an object's top maps through the plane to the wrong place, and nothing here
can tell. :func:`map_table_point` never raises on empty or blank images or
when no feature is found.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np

from famhri_rt.alignment.affine_view import view_features
from famhri_rt.alignment.backend import MatcherBackend
from famhri_rt.alignment.features import Features, to_gray
from famhri_rt.alignment.geometry import Box, Rect, apply_homography, box_contains, window_around
from famhri_rt.alignment.matching import Matches
from famhri_rt.alignment.params import AlignmentParams
from famhri_rt.alignment.plane import fit_homography, local_map_problem
from famhri_rt.alignment.robot_view import PreparedRobotView, default_backend

__all__ = ["TablePointResult", "map_table_point"]


@dataclass(frozen=True)
class TablePointResult:
    """Where the gazed table point lands in the robot image, and whether to trust it.

    ``robot_uv`` (robot px, ``None`` without a fit); ``inliers`` / ``local_inliers``
    RANSAC inliers in all and within the local radius of ``uv``; ``matches``
    offered to RANSAC in the kept fit; ``weak`` and ``reason`` ("" when trusted);
    ``H`` the homography (human px -> robot px); ``tilt`` the human-view tilt of the kept fit.
    """

    robot_uv: tuple[float, float] | None
    inliers: int
    local_inliers: int
    matches: int
    weak: bool
    reason: str
    H: np.ndarray | None = field(default=None, repr=False, compare=False)
    tilt: float | None = None

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dictionary (``H`` as nested lists)."""
        out = {k: v for k, v in self.__dict__.items() if k != "H"}
        out["robot_uv"] = list(self.robot_uv) if self.robot_uv is not None else None
        out["H"] = self.H.tolist() if self.H is not None else None
        return out


def _weak(reason: str) -> TablePointResult:
    return TablePointResult(None, 0, 0, 0, True, reason)


def _outside(points: np.ndarray, boxes: Sequence[Box], margin: float) -> np.ndarray:
    keep = np.ones(len(points), dtype=bool)
    for b in boxes:
        keep &= ~box_contains(b, points, margin * max(b[2] - b[0], b[3] - b[1]))
    return keep


def _distrust(H: np.ndarray, local: np.ndarray, n_in: int, uv: tuple[float, float], robot_size: tuple[int, int],
              params: AlignmentParams) -> str:
    """Why the fit is not trusted at ``uv`` ("" when it is); ``local`` are the local inliers (human px)."""
    if n_in < params.min_inliers:
        return f"{n_in} plane inliers (< {params.min_inliers})"
    if len(local) < params.min_local_inliers:
        return f"{len(local)} plane inliers near the point (< {params.min_local_inliers})"
    hull = cv2.convexHull(np.asarray(local, dtype=np.float32).reshape(-1, 1, 2))
    if len(hull) < 3 or cv2.pointPolygonTest(hull, (float(uv[0]), float(uv[1])), False) < 0:
        return "the point is outside the hull of the nearby inliers (extrapolated)"
    p = apply_homography(H, np.array([uv]))[0]
    w, h = robot_size
    if not np.all(np.isfinite(p)) or not (0.0 <= p[0] <= w and 0.0 <= p[1] <= h):
        return "the point maps outside the robot image"
    return local_map_problem(H, uv, params.max_log_scale, "the point")


def _fit(m: Matches, uv: tuple[float, float], robot_size: tuple[int, int], params: AlignmentParams,
         tilt: float) -> TablePointResult:
    """Homography of the matches ``m``, judged at ``uv``."""
    need = max(8, params.min_inliers)
    if len(m) < need:
        return TablePointResult(None, 0, 0, len(m), True, f"{len(m)} table matches (< {need})", None, tilt)
    H, inl = fit_homography(m.human, m.robot, params.ransac_threshold, params.ransac_iters, params.ransac_confidence)
    if H is None:
        return TablePointResult(None, 0, 0, len(m), True, "RANSAC found no homography", None, tilt)
    near = np.hypot(m.human[:, 0] - uv[0], m.human[:, 1] - uv[1]) <= params.local_min_radius
    local = m.human[inl & near]
    reason = _distrust(H, local, int(inl.sum()), uv, robot_size, params)
    p = apply_homography(H, np.array([uv]))[0]
    robot_uv = (float(p[0]), float(p[1])) if np.all(np.isfinite(p)) else None
    return TablePointResult(robot_uv, int(inl.sum()), len(local), len(m), bool(reason), reason, H, tilt)


def map_table_point(human_image: np.ndarray, robot_image: np.ndarray | PreparedRobotView, uv: tuple[float, float],
                    params: AlignmentParams | None = None, backend: MatcherBackend | None = None,
                    robot_feats: tuple[tuple[Features, ...], ...] | None = None, robot_rect: Rect | None = None,
                    human_exclude: Sequence[Box] = (), robot_exclude: Sequence[Box] = ()) -> TablePointResult:
    """Map the human-view table point ``uv`` (px) into the robot image (see the module docstring).

    Args:
        human_image: glasses RGB (or gray) image, pinhole (undistort a fisheye first).
        robot_image: the robot frame: a :class:`PreparedRobotView` built once per frame
            (the fast path; its params and backend are used), or its RGB (or gray) image.
        uv: the gazed table point in ``human_image`` (px, pixel-edge convention).
        params: thresholds; the passes' scales, tilts, ``dense`` and ``human_min_half``,
            ``ransac_*``, ``min_inliers``, ``min_local_inliers``, ``local_min_radius``,
            ``max_log_scale``, ``exclude_margin``, ``early_exit_local_inliers`` apply.
        backend: the matcher (default :class:`SiftBackend`).
        robot_feats: the robot frame's features from :func:`robot_features` (same backend and params).
        robot_rect: the robot image region to match in (default the whole image; ignored with ``robot_feats``).
        human_exclude, robot_exclude: boxes (px) whose keypoints are left out (objects above the table).
    """
    view = robot_image if isinstance(robot_image, PreparedRobotView) else None
    if view is not None:
        params = params or view.params
        view.check(params, backend)
    params = params or AlignmentParams()
    human = np.asarray(human_image)
    robot = view.gray if view is not None else np.asarray(robot_image)
    if human.ndim < 2 or robot.ndim < 2 or human.size == 0 or robot.size == 0:
        return _weak("an input image is empty")
    u, v = (float(c) for c in uv)
    if not (np.isfinite(u) and np.isfinite(v) and 0.0 <= u <= human.shape[1] and 0.0 <= v <= human.shape[0]):
        return _weak(f"the point ({u:.1f}, {v:.1f}) is outside the human image")
    be = view.backend if view is not None else default_backend(backend)
    hgray = to_gray(human)
    rgray = view.gray if view is not None else to_gray(robot)
    robot_size = (int(rgray.shape[1]), int(rgray.shape[0]))
    best: TablePointResult | None = None
    for k, mp in enumerate(params.passes):
        if best is not None and not best.weak:
            break
        sets: dict[int, Features] = {}  # robot sets, computed once a human window has keypoints
        hrect = window_around((u, v, u, v), 0.0, mp.human_min_half, hgray.shape)
        hscale = mp.human_scale_for(max(hrect.width, hrect.height))
        settled = False
        for tilt in mp.tilts:
            hf = be.features(hgray, hrect, hscale, tilt, mp.dense)
            hf = hf.subset(_outside(hf.points, human_exclude, params.exclude_margin))
            for j, rv in enumerate(mp.robot_views):
                if j not in sets and len(hf):
                    if view is not None:
                        rf = view.pass_features(k, j)
                    elif robot_feats is not None and k < len(robot_feats) and j < len(robot_feats[k]):
                        rf = robot_feats[k][j]
                    elif rv.identity:
                        rf = be.features(rgray, (robot_rect or Rect.full(rgray.shape)).clip(rgray.shape),
                                         mp.robot_scale, 1.0, mp.dense)
                    else:
                        rf = view_features(be, rgray, rv, mp.robot_scale, mp.dense)
                        if robot_rect is not None:
                            r = robot_rect.clip(rgray.shape)
                            rf = rf.subset(box_contains((r.x0, r.y0, r.x1, r.y1), rf.points))
                    sets[j] = rf.subset(_outside(rf.points, robot_exclude, params.exclude_margin))
                m = be.match(hf, sets[j]) if j in sets and len(hf) else Matches.empty()
                fit = _fit(m, (u, v), robot_size, params, float(tilt))
                if best is None or (not fit.weak, fit.local_inliers, fit.inliers) > (
                        not best.weak, best.local_inliers, best.inliers):
                    best = fit
                if not best.weak and best.local_inliers >= params.early_exit_local_inliers:
                    settled = True
                    break
            if settled:
                break
    return best if best is not None else _weak("no match pass ran")
