"""Simulated views of the robot frame: keypoints come back to frame px, and the views help a grazing glasses view."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from famhri_rt.alignment import AffineView, SiftBackend, view_features
from famhri_rt.alignment.affine_view import BORDER_MARGIN_PX
from famhri_rt.alignment.matching import match_features


def _foreshortened(image: np.ndarray, tilt: float, phi_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """``image`` compressed by ``tilt`` across the axis rotated by ``phi_deg`` (the sense of
    ``cv2.getRotationMatrix2D``), orientation kept, and the 2x3 map of pixel centres from ``image`` to it."""
    h, w = image.shape[:2]
    rot = np.vstack([cv2.getRotationMatrix2D((w / 2, h / 2), phi_deg, 1.0), [0, 0, 1]])
    back = np.vstack([cv2.getRotationMatrix2D((w / 2, h / 2), -phi_deg, 1.0), [0, 0, 1]])
    squeeze = np.array([[tilt, 0, (1 - tilt) * w / 2], [0, 1, 0], [0, 0, 1]])
    warp = (back @ squeeze @ rot)[:2]
    return cv2.warpAffine(image, warp, (w, h)), warp


def _true_matches(human: np.ndarray, warp: np.ndarray, robot: np.ndarray, view: AffineView) -> np.ndarray:
    """Distances (px) between each match's human point and where the warp puts its robot point."""
    be = SiftBackend()
    m = match_features(view_features(be, human, AffineView(), 0.5), view_features(be, robot, view, 0.5), 0.8, True)
    mapped = np.c_[m.robot - 0.5, np.ones(len(m))] @ warp.T + 0.5
    return np.linalg.norm(mapped - m.human, axis=1)


@pytest.mark.parametrize("view", [AffineView(0.5, 0.0), AffineView(0.5, 36.0), AffineView(0.5, 144.0),
                                  AffineView(0.3, 157.5)])
def test_a_views_keypoints_come_back_to_frame_px(texture: np.ndarray, view: AffineView) -> None:
    """Matched against an image foreshortened as the view simulates, the keypoints sit where the warp says."""
    human, warp = _foreshortened(texture, view.tilt, view.phi_deg)
    err = _true_matches(human, warp, texture, view)
    assert len(err) > 40
    assert np.median(err) < 1.5  # SIFT's localisation at scale 0.5; a sign or offset slip gives tens of px
    assert np.mean(err < 4.0) > 0.8


def test_keypoints_near_the_rotated_canvas_border_are_dropped(texture: np.ndarray) -> None:
    h, w = texture.shape[:2]
    pts = view_features(SiftBackend(), texture, AffineView(0.5, 36.0), 0.5).points
    assert pts[:, 0].min() >= BORDER_MARGIN_PX and pts[:, 0].max() <= w - BORDER_MARGIN_PX
    assert pts[:, 1].min() >= BORDER_MARGIN_PX and pts[:, 1].max() <= h - BORDER_MARGIN_PX


def test_a_tilted_view_matches_a_foreshortened_image_better_than_the_frame(texture: np.ndarray) -> None:
    """A glasses view compressed to 0.4 across 30 deg: the view (0.5, 36) finds far more true matches."""
    human, warp = _foreshortened(texture, 0.4, 30.0)
    tilted = int((_true_matches(human, warp, texture, AffineView(0.5, 36.0)) < 4.0).sum())
    plain = int((_true_matches(human, warp, texture, AffineView()) < 4.0).sum())
    assert tilted > 1.5 * plain


@pytest.mark.parametrize("tilt, phi", [(0.0, 0.0), (1.2, 0.0), (0.5, 180.0), (0.5, -1.0), (1.0, 30.0)])
def test_a_bad_view_is_refused(tilt: float, phi: float) -> None:
    with pytest.raises(ValueError):
        AffineView(tilt, phi)


def test_a_later_pass_tries_first_the_views_that_found_the_most_local_inliers() -> None:
    from famhri_rt.alignment import MatchPass
    from famhri_rt.alignment.align import _view_order

    views = (AffineView(), AffineView(0.5, 0.0), AffineView(0.5, 144.0), AffineView(0.5, 36.0))
    mp = MatchPass(robot_scale=0.7, human_scale=1.0, human_min_half=160.0, tilts=(1.0,), robot_views=views)
    assert _view_order(mp, {}) == [0, 1, 2, 3]  # nothing matched yet: the pass's order
    scores = {views[0]: (0, 11, 11), views[1]: (3, 5, 5), views[2]: (3, 9, 9), views[3]: (0, 1, 1)}
    assert _view_order(mp, scores) == [2, 1, 0, 3]  # local inliers, then inliers
    assert _view_order(mp, {views[3]: (1, 2, 2)}) == [3, 0, 1, 2]  # unmatched views keep their order, after


def test_a_pass_refuses_repeated_or_no_robot_views() -> None:
    from famhri_rt.alignment import MatchPass

    for views in ((), (AffineView(0.5, 36.0), AffineView(0.5, 36.0))):
        with pytest.raises(ValueError, match="robot_views"):
            MatchPass(robot_scale=0.5, human_scale=0.5, human_min_half=160.0, tilts=(1.0,), robot_views=views)
