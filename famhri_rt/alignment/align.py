"""Multi-view alignment: which robot-view detection is the object the user referred to in the glasses view.

Images only: the two RGB images, the referred object's human-view box (and
optional mask) and the robot-view detections of its category. No camera pose
or calibration is used.

1. Windows (:mod:`.geometry`): a square around the referred box in the human
   image; disjoint windows covering squares around every candidate in the
   robot image.
2. Passes (:class:`.params.MatchPass`), cheap first: robot-view features of the
   windows (looked up in the :class:`.robot_view.PreparedRobotView` built when
   the frame arrived, or computed here for a plain robot image), one set per
   simulated view of the robot frame (:mod:`.affine_view`), then human-view
   features at each simulated tilt (:mod:`.features`) matched to each view's
   set in turn (:mod:`.backend`: ratio test, mutual check; each robot set's
   kd-trees built once); a later pass tries first the views whose sets found
   the most local inliers in the earlier ones.
3. Table plane (:mod:`.plane`): a homography per (tilt, view) from the
   off-object matches; the best by (trusted, local inliers, inliers) is
   kept. A pass ends early once a trusted plane has ``early_exit_local_inliers``
   local inliers; the next pass runs only while no plane is trusted.
4. Box votes (:mod:`.box_votes`): the paper's count, on the matches of every (tilt, view) run.
5. Decision (:mod:`.combine`): plane and votes combined into a posterior.

:func:`align` never raises on empty inputs (no candidate, empty image, no
keypoint): the result is then ``weak`` with the reason.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from famhri_rt.alignment.affine_view import AffineView, view_features
from famhri_rt.alignment.backend import MatcherBackend
from famhri_rt.alignment.box_votes import count_box_votes
from famhri_rt.alignment.combine import combine
from famhri_rt.alignment.features import Features, to_gray
from famhri_rt.alignment.footprint import footprint
from famhri_rt.alignment.geometry import Rect, box_contains, window_around
from famhri_rt.alignment.inputs import Candidate, Target
from famhri_rt.alignment.matching import Matches
from famhri_rt.alignment.params import AlignmentParams, MatchPass
from famhri_rt.alignment.plane import PlaneFit, fit_table_plane, plane_evidence
from famhri_rt.alignment.result import AlignmentResult, Evidence
from famhri_rt.alignment.robot_view import PreparedRobotView, default_backend, robot_windows

__all__ = ["RobotFeatures", "align", "robot_features", "robot_windows"]

#: Robot-frame features: per pass of ``params.passes``, one set per view of its ``robot_views``
#: (see :func:`robot_features`).
RobotFeatures = tuple[tuple[Features, ...], ...]


def _in_windows(points: np.ndarray, rects: Sequence[Rect]) -> np.ndarray:
    keep = np.zeros(len(points), dtype=bool)
    for r in rects:
        keep |= box_contains((r.x0, r.y0, r.x1, r.y1), points)
    return keep


def robot_features(robot_image: np.ndarray, backend: MatcherBackend | None = None,
                   params: AlignmentParams | None = None) -> RobotFeatures:
    """Robot-view features of the whole image, per pass of ``params`` and view of its ``robot_views``.

    Compute them once per robot frame (when it arrives) and pass them to
    :func:`align` for every target seen in that frame, with the same backend
    and params; :func:`align` keeps the keypoints inside its windows.
    :func:`~famhri_rt.alignment.robot_view.prepare_robot_view` does the same
    and more (window lookups by binary search, subsets kept per category).
    """
    params = params or AlignmentParams()
    be = default_backend(backend)
    gray = to_gray(robot_image)
    return tuple(tuple(view_features(be, gray, v, p.robot_scale, p.dense) for v in p.robot_views)
                 for p in params.passes)


def _view_order(mp: MatchPass, scores: dict[AffineView, tuple[int, int, int]]) -> list[int]:
    """The indices of ``mp.robot_views`` in the order to match them: by the best ``(local inliers, inliers,
    matches)`` each view's set gave in an earlier pass of this call, highest first; views not matched yet,
    and ties, keep the pass's order (the sort is stable). A view that found the most of the table near the
    object at the coarse scale is the likeliest to settle the finer one."""
    return sorted(range(len(mp.robot_views)), key=lambda j: scores.get(mp.robot_views[j], (-1, -1, -1)),
                  reverse=True)


def _fixed(ids: tuple[str, ...], object_id: str | None, decided_by: Evidence, confidence: float, weak: bool,
           reason: str) -> AlignmentResult:
    """A result decided without matching (no candidate, one candidate, unusable images)."""
    n = len(ids)
    if object_id is not None and not weak:
        post = tuple(1.0 if i == object_id else 0.0 for i in ids)
    else:
        post = tuple([1.0 / n] * n) if n else ()
    return AlignmentResult(object_id, confidence, decided_by, weak, reason, ids, post, (0,) * n, None, False,
                           reason, 0, 0, None, None, None, 0, ())


def align(human_image: np.ndarray, robot_image: np.ndarray | PreparedRobotView, target: Target,
          candidates: Sequence[Candidate], params: AlignmentParams | None = None,
          backend: MatcherBackend | None = None, robot_feats: RobotFeatures | None = None) -> AlignmentResult:
    """Choose the robot-view candidate that is the referred object (see the module docstring).

    Args:
        human_image: glasses RGB ``(H, W, 3)`` (or gray) image, pinhole.
        robot_image: the robot frame: a :class:`PreparedRobotView` built once per frame
            (:func:`prepare_robot_view`, the fast path), or its RGB (or gray) image, whose
            features are then computed in this call's windows.
        target: the referred object's box (and optional mask) in ``human_image``.
        candidates: robot-view detections of the referred object's category.
        params: thresholds (:class:`AlignmentParams`); with a prepared view, its own
            (passing others raises :class:`InputError`).
        backend: the matcher (default :class:`SiftBackend`; with a prepared view, its own).
        robot_feats: robot-frame features from :func:`robot_features` (same backend and
            params), reused across targets: the older form of a prepared view.
    """
    view = robot_image if isinstance(robot_image, PreparedRobotView) else None
    if view is not None:
        params = params or view.params
        view.check(params, backend)
    params = params or AlignmentParams()
    ids = tuple(c.id for c in candidates)
    if not candidates:
        return _fixed(ids, None, "none", 0.0, True, "no robot-view candidate of the category")
    if len(candidates) == 1:
        return _fixed(ids, ids[0], "only_candidate", 1.0, False, "")
    human = np.asarray(human_image)
    robot = view.gray if view is not None else np.asarray(robot_image)
    if human.ndim < 2 or robot.ndim < 2 or human.size == 0 or robot.size == 0:
        return _fixed(ids, ids[0], "none", 1.0 / len(ids), True, "an input image is empty")
    be = view.backend if view is not None else default_backend(backend)
    hgray = to_gray(human)
    rgray = view.gray if view is not None else to_gray(robot)

    def robot_side(k: int, j: int, mp: MatchPass, rects: list[Rect]) -> Features:
        if view is not None:
            return view.features_in(k, rects, j)
        if robot_feats is not None and k < len(robot_feats) and j < len(robot_feats[k]):
            return robot_feats[k][j].subset(_in_windows(robot_feats[k][j].points, rects))
        if mp.robot_views[j].identity:
            return Features.concat([be.features(rgray, r, mp.robot_scale, 1.0, mp.dense) for r in rects])
        whole = view_features(be, rgray, mp.robot_views[j], mp.robot_scale, mp.dense)
        return whole.subset(_in_windows(whole.points, rects))

    tf = footprint(target.box)
    cfs = [footprint(c.box) for c in candidates]
    boxes = [c.box for c in candidates]
    robot_size = (int(rgray.shape[1]), int(rgray.shape[0]))
    pooled: list[Matches] = []
    tried: list[float] = []
    views: list[tuple[int, int]] = []
    best: PlaneFit | None = None
    human_sets: dict[tuple[Rect, float, float, bool], Features] = {}
    scores: dict[AffineView, tuple[int, int, int]] = {}
    for k, mp in enumerate(params.passes):
        if best is not None and best.ok:
            break
        rects = robot_windows(rgray.shape, candidates, mp)
        hrect = window_around(target.box, params.human_grow, mp.human_min_half, hgray.shape)
        hscale = mp.human_scale_for(max(hrect.width, hrect.height))
        settled = False
        for tilt in mp.tilts:
            key = (hrect, hscale, float(tilt), mp.dense)
            hf = human_sets.get(key)
            if hf is None:  # passes that resample the window alike share its features
                hf = human_sets[key] = be.features(hgray, hrect, hscale, tilt, mp.dense)
            tried.append(float(tilt))
            for j in _view_order(mp, scores):
                m = be.match(hf, robot_side(k, j, mp, rects))
                pooled.append(m)
                views.append((k, j))
                fit = fit_table_plane(m, target.box, boxes, tf.centre, robot_size, params)
                v = mp.robot_views[j]
                scores[v] = max(scores.get(v, (-1, -1, -1)), (fit.local_inliers, fit.inliers, len(m)))
                if best is None or (fit.ok, fit.local_inliers, fit.inliers) > (best.ok, best.local_inliers,
                                                                              best.inliers):
                    best = fit
                if best.ok and best.local_inliers >= params.early_exit_local_inliers:
                    settled = True
                    break
            if settled:
                break
    assert best is not None
    matches = Matches.concat(pooled)
    votes = count_box_votes(matches, target, candidates)
    evidence = plane_evidence(best, tf, cfs) if best.ok else None
    dec = combine(ids, evidence, best.ok, best.reason, votes, params)
    votes_choice = ids[int(np.argmax(votes.votes))] if votes.total > 0 else None
    plane_choice = ids[int(np.argmin(evidence.distances))] if evidence is not None else None
    return AlignmentResult(
        object_id=ids[dec.index], confidence=float(dec.posterior[dec.index]), decided_by=dec.decided_by,
        weak=bool(dec.weak_reason), reason=dec.weak_reason, candidate_ids=ids, posterior=dec.posterior,
        votes=votes.votes, votes_choice=votes_choice, plane_ok=best.ok, plane_reason=best.reason,
        plane_inliers=best.inliers, plane_local_inliers=best.local_inliers,
        plane_distances=evidence.distances if evidence is not None else None, plane_choice=plane_choice,
        mapped_footprint=evidence.mapped if evidence is not None else None, matches=len(matches),
        tilts_tried=tuple(tried), views_tried=tuple(views),
    )
