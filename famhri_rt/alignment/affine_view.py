"""Simulated views of the robot frame: the tilts of ASIFT made on the robot side, once per frame.

ASIFT (Morel and Yu 2009) matches two views of a plane seen from different
elevations by simulating, on one image, the affine distortions a change of
viewpoint makes: a rotation by ``phi`` in the image plane, then a compression
by ``t = cos(theta)`` along the image's horizontal axis, where ``theta`` is the
change of latitude. SIFT, invariant to rotation, scale and
translation, then covers the rest.

:mod:`.features` simulates tilts on the human window, which costs a SIFT
detection per tilt at every call. The robot camera is fixed, so the same
distortions can be made on the robot frame when it arrives: an
:class:`AffineView` ``(t, phi)`` maps a frame point ``p`` (px, pixel-edge
convention) to

    q = S_t (R_phi (p - c) + c'),    S_t = diag(t scale, scale),

with ``c`` the frame's centre, ``R_phi`` the rotation by ``phi`` (deg, the
sense of :func:`cv2.getRotationMatrix2D`) and ``c'`` the centre of the
canvas that holds the whole rotated frame. The detector runs on the
distorted frame; its keypoints are mapped back by the inverse, so a
:class:`~.features.Features` set of a view holds frame px like any other and
its matches pool with the rest. A call then detects the human window once,
untilted, and matches it against each view's set in turn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from famhri_rt.alignment.backend import MatcherBackend
from famhri_rt.alignment.features import Features
from famhri_rt.alignment.geometry import Rect, box_contains

__all__ = ["BORDER_MARGIN_PX", "IDENTITY", "AffineView", "view_features"]

#: Keypoints mapped back within this distance (frame px) of the frame's border are dropped: their
#: descriptors see the canvas's black fill, not the scene.
BORDER_MARGIN_PX: float = 4.0


@dataclass(frozen=True)
class AffineView:
    """One simulated view: compression ``tilt`` (in (0, 1], 1 = none) across the axis rotated by ``phi_deg``.

    ``phi_deg`` in [0, 180): ``phi`` and ``phi + 180`` give the same compression. An untilted view
    (``tilt == 1``) needs no rotation (SIFT is rotation invariant), so ``phi_deg`` must then be 0.
    """

    tilt: float = 1.0
    phi_deg: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 < self.tilt <= 1.0:
            raise ValueError(f"an affine view's tilt must be in (0, 1], got {self.tilt}")
        if not 0.0 <= self.phi_deg < 180.0:
            raise ValueError(f"an affine view's phi must be in [0, 180) deg, got {self.phi_deg}")
        if self.tilt == 1.0 and self.phi_deg != 0.0:
            raise ValueError("an untilted affine view has no direction: phi must be 0")

    @property
    def identity(self) -> bool:
        """True for the frame itself (no tilt)."""
        return self.tilt == 1.0


#: The frame as it is.
IDENTITY = AffineView()


def _rotation(shape: tuple[int, int], phi_deg: float) -> tuple[np.ndarray, tuple[int, int]]:
    """The 2x3 map (pixel centres) rotating a frame of ``shape`` ``(H, W)`` by ``phi_deg`` into a canvas that
    holds all of it, and that canvas's ``(W, H)``."""
    h, w = shape
    c, s = abs(math.cos(math.radians(phi_deg))), abs(math.sin(math.radians(phi_deg)))
    cw, ch = int(math.ceil(w * c + h * s)), int(math.ceil(w * s + h * c))
    m = cv2.getRotationMatrix2D(((w - 1) / 2.0, (h - 1) / 2.0), phi_deg, 1.0)
    m[0, 2] += (cw - 1) / 2.0 - (w - 1) / 2.0
    m[1, 2] += (ch - 1) / 2.0 - (h - 1) / 2.0
    return m, (cw, ch)


def view_features(backend: MatcherBackend, gray: np.ndarray, view: AffineView, scale: float,
                  dense: bool = False) -> Features:
    """The backend's features of the whole frame ``gray`` seen through ``view``, positions in frame px.

    ``backend.features`` detects on the rotated canvas resampled by ``(scale * tilt, scale)``; each
    keypoint ``q`` (canvas px, pixel-edge convention) is mapped back by the inverse rotation, and those
    within :data:`BORDER_MARGIN_PX` of the frame's border (or outside it) are dropped.
    """
    if view.identity:
        return backend.features(gray, Rect.full(gray.shape), scale, 1.0, dense)
    h, w = int(gray.shape[0]), int(gray.shape[1])
    m, canvas = _rotation((h, w), view.phi_deg)
    rotated = cv2.warpAffine(gray, m, canvas, flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
    f = backend.features(rotated, Rect.full(rotated.shape), scale, view.tilt, dense)
    if not len(f):
        return Features(f.points, f.descriptors, (w, h), f.norm, 1.0)
    inv = cv2.invertAffineTransform(m)
    centres = f.points.astype(np.float64) - 0.5
    back = centres @ inv[:, :2].T + inv[:, 2] + 0.5
    keep = box_contains((0.0, 0.0, float(w), float(h)), back, -BORDER_MARGIN_PX)
    return Features(back[keep].astype(np.float32), f.descriptors[keep], (w, h), f.norm, 1.0)
