"""The table plane: homography recovery from SIFT matches of a synthetically warped texture."""

from __future__ import annotations

import cv2
import numpy as np

from famhri_rt.alignment import (
    AlignmentParams,
    Rect,
    SiftBackend,
    apply_homography,
    fit_homography,
    fit_table_plane,
    homography_jacobian,
)


def _known_h() -> np.ndarray:
    """A perspective map of 640 x 480 px: rotation by 30 deg, scale 0.8, foreshortening, shift (px)."""
    c, s = np.cos(np.radians(30.0)), np.sin(np.radians(30.0))
    A = np.array([[0.8 * c, -0.8 * s, 160.0], [0.8 * s, 0.8 * c, -60.0], [0.0, 0.0, 1.0]])
    P = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [2e-4, 4e-4, 1.0]])
    return P @ A


def test_apply_homography_and_jacobian_agree_with_finite_differences() -> None:
    H = _known_h()
    p = np.array([[300.0, 200.0]])
    J = homography_jacobian(H, (300.0, 200.0))
    h = 1e-3
    du = (apply_homography(H, p + [h, 0.0]) - apply_homography(H, p - [h, 0.0]))[0] / (2 * h)
    dv = (apply_homography(H, p + [0.0, h]) - apply_homography(H, p - [0.0, h]))[0] / (2 * h)
    assert np.allclose(J, np.column_stack([du, dv]), atol=1e-6)
    assert np.linalg.det(J) > 0


def test_homography_recovered_from_a_warped_texture(texture: np.ndarray) -> None:
    H = _known_h()
    warped = cv2.warpPerspective(texture, H, (texture.shape[1], texture.shape[0]), flags=cv2.INTER_LINEAR)
    be = SiftBackend()
    m = be.match(be.features(texture, Rect.full(texture.shape)), be.features(warped, Rect.full(warped.shape)))
    assert len(m) > 100
    H_fit, inliers = fit_homography(m.human, m.robot, threshold=2.0)
    assert H_fit is not None and inliers.sum() > 100
    grid = np.array([[u, v] for u in (150.0, 300.0, 450.0) for v in (150.0, 250.0, 350.0)])
    err = np.linalg.norm(apply_homography(H_fit, grid) - apply_homography(H, grid), axis=1)
    assert err.max() < 1.0  # px


def test_table_plane_fit_leaves_out_the_objects_and_is_trusted(texture: np.ndarray) -> None:
    H = _known_h()
    rng = np.random.default_rng(2)
    src = rng.uniform([50, 50], [590, 430], size=(400, 2))
    src = src[~((src[:, 0] > 290) & (src[:, 0] < 350) & (src[:, 1] > 190) & (src[:, 1] < 270))][:200]
    dst = apply_homography(H, src) + rng.normal(0.0, 0.5, size=(200, 2))
    # 40 matches on an "object" above the plane: inside the referred box, shifted in the robot view
    obj = rng.uniform([300, 200], [340, 260], size=(40, 2))
    src, dst = np.vstack([src, obj]), np.vstack([dst, apply_homography(H, obj) + [0.0, -35.0]])
    from famhri_rt.alignment import Matches

    m = Matches(src, dst, np.zeros(len(src)))
    fit = fit_table_plane(m, (300.0, 200.0, 340.0, 260.0), [], (320.0, 260.0), (640, 480), AlignmentParams())
    assert fit.ok, fit.reason
    assert fit.used == 200  # the object's matches were left out
    assert fit.inliers >= 190 and fit.local_inliers >= 8
    assert np.linalg.norm(apply_homography(fit.H, [[320.0, 260.0]]) - apply_homography(H, [[320.0, 260.0]])) < 1.0


def test_too_few_matches_give_an_untrusted_plane_not_an_error() -> None:
    from famhri_rt.alignment import Matches

    few = Matches(np.zeros((3, 2)), np.zeros((3, 2)), np.zeros(3))
    fit = fit_table_plane(few, (0.0, 0.0, 10.0, 10.0), [], (5.0, 10.0), (640, 480), AlignmentParams())
    assert not fit.ok and fit.H is None and "table matches" in fit.reason
    assert fit_homography(np.zeros((2, 2)), np.zeros((2, 2)))[0] is None
