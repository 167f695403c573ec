"""Keypoints and descriptors of an image window, with simulated tilt.

A :class:`Features` set holds keypoint positions in *full-image* pixels
(``(u, v)``, see :mod:`famhri_rt.alignment.geometry`) whatever window,
scale and tilt they were computed at, so that matches from several windows or
tilts can be pooled.

Tilt simulation (the idea of ASIFT, Morel and Yu 2009, restricted to one
axis): a table seen at elevation ``e`` is foreshortened along the image
vertical by ``sin(e)``. The glasses look at the table from anywhere between
grazing (``e`` ~ 15 deg) and steep (``e`` ~ 70 deg) while the robot camera sees
it at about 48 deg, and SIFT tolerates only a moderate anisotropy between two
views. Compressing the human window horizontally by ``tilt`` (< 1) before
detection brings a grazing view's texture back to the robot's aspect. Heads
stay nearly level (no roll), so the vertical is the only tilt axis needed.

The window is also resampled by ``scale`` (both axes). SIFT doubles its
input for the first octave, so its cost goes with ``(2 scale)^2`` per window
pixel; the robot image, which sees the table at a finer scale than the
glasses (about 850 against 600 px per metre), is matched at ``scale = 0.5``
first (see :class:`famhri_rt.alignment.params.MatchPass`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import cv2
import numpy as np

from famhri_rt.alignment.errors import InputError
from famhri_rt.alignment.geometry import Rect

__all__ = ["CENTRE_OFFSET", "SIFT_OFFSET", "Features", "detect_features", "rootsift", "to_gray"]

Norm = Literal["l2", "hamming"]


@dataclass(frozen=True)
class Features:
    """Keypoints ``points`` ``(N, 2)`` float32 (full-image px) and ``descriptors`` ``(N, D)``.

    ``image_size`` is ``(W, H)`` of the full image, ``norm`` the descriptor
    distance, ``tilt`` the horizontal compression they were computed at.
    """

    points: np.ndarray
    descriptors: np.ndarray
    image_size: tuple[int, int]
    norm: Norm = "l2"
    tilt: float = 1.0

    def __len__(self) -> int:
        return int(self.points.shape[0])

    @staticmethod
    def empty(image_size: tuple[int, int] = (0, 0), dim: int = 128, norm: Norm = "l2", tilt: float = 1.0) -> Features:
        """A set with no keypoint."""
        dtype = np.float32 if norm == "l2" else np.uint8
        return Features(np.zeros((0, 2), np.float32), np.zeros((0, dim), dtype), image_size, norm, tilt)

    @staticmethod
    def concat(parts: list[Features]) -> Features:
        """The keypoints of several sets of one image (same norm and tilt as the first)."""
        if not parts:
            return Features.empty()
        first = parts[0]
        return Features(np.vstack([p.points for p in parts]), np.vstack([p.descriptors for p in parts]),
                        first.image_size, first.norm, first.tilt)

    def subset(self, keep: np.ndarray) -> Features:
        """The keypoints selected by a boolean or index array."""
        return Features(self.points[keep], self.descriptors[keep], self.image_size, self.norm, self.tilt)


def to_gray(image: np.ndarray) -> np.ndarray:
    """8-bit single-channel image from an RGB ``(H, W, 3)``, RGBA or gray ``(H, W)`` array."""
    img = np.asarray(image)
    if img.ndim == 3 and img.shape[2] == 1:
        img = img[..., 0]
    if img.ndim == 3 and img.shape[2] in (3, 4):
        img = cv2.cvtColor(np.ascontiguousarray(img.astype(np.uint8, copy=False)),
                           cv2.COLOR_RGB2GRAY if img.shape[2] == 3 else cv2.COLOR_RGBA2GRAY)
    elif img.ndim != 2:
        raise InputError(f"an image is (H, W) or (H, W, 3), got shape {img.shape}")
    return np.ascontiguousarray(img.astype(np.uint8, copy=False))


def rootsift(descriptors: np.ndarray) -> np.ndarray:
    """RootSIFT (Arandjelovic and Zisserman 2012): L1-normalise, then square root.

    Euclidean distance between RootSIFT vectors is the Hellinger kernel between
    the original histograms, which matches better than plain L2 on SIFT.
    """
    d = np.asarray(descriptors, dtype=np.float32)
    if d.size == 0:
        return d
    d = d / np.maximum(np.abs(d).sum(axis=1, keepdims=True), 1e-12)
    return np.sqrt(d)


#: Where a detector's keypoint ``(x, y)`` sits in the pixel-edge convention of the image it was given, in
#: that image's px: ``x + offset``. A detector that reports pixel centres at integers (ORB, most) has
#: ``0.5``. OpenCV's SIFT first doubles its input (``INTER_LINEAR``, centres aligned: doubled pixel ``j``
#: is at ``j / 2 - 0.25`` in source centres) and halves the positions it finds there, ``x = j / 2``: the
#: source centre convention is ``x - 0.25``, the edge convention ``x + 0.25``.
CENTRE_OFFSET: float = 0.5
SIFT_OFFSET: float = 0.25


def detect_features(detector: cv2.Feature2D, gray: np.ndarray, rect: Rect, scale: float = 1.0, tilt: float = 1.0,
                    norm: Norm = "l2", root: bool = False, offset: float = CENTRE_OFFSET) -> Features:
    """Keypoints of ``detector`` inside ``rect`` of ``gray``, resampled by ``(scale * tilt, scale)``.

    Positions are mapped back to full-image pixels (pixel-edge convention, :mod:`.geometry`):
    ``u = x0 + (u_w + offset) / (scale * tilt)``, ``v = y0 + (v_w + offset) / scale``, where
    ``(u_w, v_w)`` is the detector's position in the resampled window and ``offset`` where that
    position sits in the window's edge convention (:data:`CENTRE_OFFSET`, :data:`SIFT_OFFSET`).
    ``cv2.resize`` given ``fx, fy`` maps with exactly those factors and keeps the edges:
    window px ``[j, j + 1)`` covers ``[j / s, (j + 1) / s)`` of the crop. Without ``offset`` a SIFT keypoint comes out
    ``0.25 / s`` px up-left of where it is.
    """
    size = (int(gray.shape[1]), int(gray.shape[0])) if gray.ndim >= 2 else (0, 0)
    dim = detector.descriptorSize() if hasattr(detector, "descriptorSize") else 128
    r = rect.clip(gray.shape)
    sx, sy = scale * tilt, scale
    if r.empty or int(r.width * sx) < 16 or int(r.height * sy) < 16:
        return Features.empty(size, dim, norm, tilt)
    window = gray[r.y0:r.y1, r.x0:r.x1]
    if sx != 1.0 or sy != 1.0:
        window = cv2.resize(window, None, fx=sx, fy=sy, interpolation=cv2.INTER_AREA)
    keypoints, desc = detector.detectAndCompute(np.ascontiguousarray(window), None)
    if not keypoints or desc is None:
        return Features.empty(size, dim, norm, tilt)
    pts = np.array([k.pt for k in keypoints], dtype=np.float32).reshape(-1, 2)
    pts[:, 0] = (pts[:, 0] + offset) / sx + r.x0
    pts[:, 1] = (pts[:, 1] + offset) / sy + r.y0
    if root and norm == "l2":
        desc = rootsift(desc)
    return Features(pts, desc, size, norm, tilt)
