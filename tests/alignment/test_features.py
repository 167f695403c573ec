"""Features: positions come back in full-image pixels whatever the window, scale and tilt."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from famhri_rt.alignment import Rect, SiftBackend, rootsift, to_gray


def _blob_image() -> np.ndarray:
    img = np.full((300, 400), 200, np.uint8)
    cv2.circle(img, (250, 140), 12, 30, -1, cv2.LINE_AA)
    return img


@pytest.mark.parametrize(("scale", "tilt"), [(1.0, 1.0), (0.8, 0.5), (0.5, 0.6)])
def test_a_blob_is_found_where_it_is(scale: float, tilt: float) -> None:
    f = SiftBackend().features(_blob_image(), Rect(150, 60, 360, 260), scale, tilt)
    assert len(f) >= 1
    d = np.hypot(f.points[:, 0] - 250.0, f.points[:, 1] - 140.0)
    assert d.min() < 2.0  # px, full image
    assert np.all((f.points[:, 0] >= 150) & (f.points[:, 0] <= 360))


def test_windows_too_small_give_no_features() -> None:
    f = SiftBackend().features(_blob_image(), Rect(0, 0, 10, 10))
    assert len(f) == 0 and f.descriptors.shape == (0, 128)


def test_rootsift_rows_have_unit_norm() -> None:
    d = np.abs(np.random.default_rng(0).normal(size=(5, 128))).astype(np.float32)
    assert np.allclose(np.linalg.norm(rootsift(d), axis=1), 1.0, atol=1e-5)


def test_to_gray_accepts_rgb_rgba_and_gray() -> None:
    rgb = np.zeros((4, 5, 3), np.uint8)
    assert to_gray(rgb).shape == (4, 5)
    assert to_gray(np.zeros((4, 5, 4), np.uint8)).shape == (4, 5)
    assert to_gray(np.zeros((4, 5), np.uint8)).shape == (4, 5)


def _gaussian_blobs(seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Dark Gaussian blobs (sigma 6 px) at known sub-pixel centres ``(N, 2)`` (pixel-edge convention)."""
    rng = np.random.default_rng(seed)
    h, w = 480, 640
    yy, xx = np.mgrid[0:h, 0:w] + 0.5  # pixel centres in the edge convention
    img = np.full((h, w), 200.0)
    centres: list[tuple[float, float]] = []
    while len(centres) < 30:
        c = (float(rng.uniform(60, w - 60)), float(rng.uniform(60, h - 60)))
        if all(np.hypot(c[0] - p[0], c[1] - p[1]) > 60 for p in centres):
            centres.append(c)
            img -= 150.0 * np.exp(-((xx - c[0]) ** 2 + (yy - c[1]) ** 2) / (2 * 6.0 ** 2))
    return np.clip(img, 0, 255).astype(np.uint8), np.array(centres)


@pytest.mark.parametrize(("scale", "tilt"), [(1.0, 1.0), (0.5, 1.0), (0.7, 1.0), (1.0, 0.3)])
def test_sift_keypoints_carry_no_half_pixel_bias(scale: float, tilt: float) -> None:
    """A blob's keypoint lands on its centre on average: without the offset it sat 0.25 / scale px up-left."""
    img, centres = _gaussian_blobs()
    f = SiftBackend().features(img, Rect(0, 0, img.shape[1], img.shape[0]), scale, tilt)
    d = f.points[:, None, :] - centres[None, :, :]
    dist = np.hypot(d[..., 0], d[..., 1])
    near = dist.min(axis=1) < 3.0
    assert near.sum() >= 20
    offset = np.median(f.points[near] - centres[dist.argmin(axis=1)[near]], axis=0)
    assert np.all(np.abs(offset) < 0.08), offset  # px; the old mapping gave 0.25 / (scale * tilt) and 0.25 / scale
