"""Matcher backends: who turns two image windows into point matches.

A backend has two operations, so that robot-view features can be computed
once per robot frame and reused for every target:

* ``features(gray, rect, tilt)`` -> :class:`Features` of one window;
* ``match(human, robot)`` -> :class:`Matches`.

The default, :class:`SiftBackend`, needs nothing but OpenCV (SIFT, RootSIFT,
ratio test, mutual check). :class:`OrbBackend` is a fast, less robust
alternative. A learned matcher (SuperGlue, LightGlue) plugs in by
implementing the same protocol with local weights, see
:mod:`famhri_rt.alignment.lightglue`; nothing is downloaded.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import cv2
import numpy as np

from famhri_rt.alignment.features import SIFT_OFFSET, Features, detect_features
from famhri_rt.alignment.geometry import Rect
from famhri_rt.alignment.matching import KnnIndex, Matches, descriptor_norm, match_features

__all__ = ["MAX_INDEXES", "MatcherBackend", "OrbBackend", "SiftBackend"]

#: Robot sets whose kd-trees a :class:`SiftBackend` keeps: the windows of every pass and simulated view of
#: every category of one frame (two passes of four views, four categories and "stuff": 40 sets), each up to
#: a few MB (up to 8,600 descriptors of 512 bytes, copied by FLANN).
MAX_INDEXES: int = 64


@runtime_checkable
class MatcherBackend(Protocol):
    """What :func:`famhri_rt.alignment.align` needs from a matcher."""

    name: str

    def features(self, gray: np.ndarray, rect: Rect, scale: float = 1.0, tilt: float = 1.0,
                 dense: bool = False) -> Features:
        """Keypoints of ``gray[rect]`` resampled by ``(scale * tilt, scale)``, positions in full-image px.

        ``dense`` asks for more (weaker) keypoints, for the second, thorough pass.
        """
        ...

    def match(self, human: Features, robot: Features) -> Matches:
        """Matches from human-view features to robot-view features."""
        ...


@dataclass
class SiftBackend:
    """SIFT keypoints with RootSIFT descriptors; ratio test and mutual check.

    Attributes:
        ratio: Lowe's ratio threshold.
        mutual: keep only mutual nearest neighbours.
        contrast_threshold: SIFT's DoG contrast threshold (OpenCV default 0.04).
        dense_contrast_threshold: the threshold of ``dense`` calls (more keypoints
            on low-contrast, foreshortened texture).
        octave_layers: scales per octave (OpenCV default 3).
        max_features: keypoints kept per window, strongest first (0 keeps all).

    The kd-trees of the robot sets matched (or :meth:`prepare`-d) are kept, up
    to ``MAX_INDEXES`` sets, the oldest dropped first.
    """

    ratio: float = 0.8
    mutual: bool = True
    contrast_threshold: float = 0.04
    dense_contrast_threshold: float = 0.02
    octave_layers: int = 3
    max_features: int = 0
    name: str = "sift"
    _detector: cv2.SIFT = field(init=False, repr=False)
    _dense: cv2.SIFT = field(init=False, repr=False)
    _indexes: dict[int, KnnIndex] = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        self._detector = cv2.SIFT_create(nfeatures=self.max_features, nOctaveLayers=self.octave_layers,
                                         contrastThreshold=self.contrast_threshold)
        self._dense = cv2.SIFT_create(nfeatures=self.max_features, nOctaveLayers=self.octave_layers,
                                      contrastThreshold=self.dense_contrast_threshold)

    def features(self, gray: np.ndarray, rect: Rect, scale: float = 1.0, tilt: float = 1.0,
                 dense: bool = False) -> Features:
        """SIFT + RootSIFT in ``gray[rect]`` (SIFT doubles its input for the first octave)."""
        return detect_features(self._dense if dense else self._detector, gray, rect, scale, tilt, "l2", root=True,
                               offset=SIFT_OFFSET)

    def prepare(self, robot: Features) -> None:
        """Build the kd-trees of the robot set ``robot`` now (when its frame arrives), for :meth:`match`."""
        self._index_of(robot).build()

    def match(self, human: Features, robot: Features) -> Matches:
        """Ratio test (and mutual check) on RootSIFT distances.

        The kd-trees of a robot set are built once and kept: the tilts of a
        pass, and the targets of one category against a prepared robot view
        (which hands out the same window subset), search them without a rebuild.
        """
        return match_features(human, robot, self.ratio, self.mutual, self._index_of(robot))

    def _index_of(self, robot: Features) -> KnnIndex:
        """The kept :class:`KnnIndex` over ``robot.descriptors`` (the same array object), or a new one."""
        index = self._indexes.get(id(robot.descriptors))
        if index is None or index.train is not robot.descriptors:
            index = KnnIndex(robot.descriptors, descriptor_norm(robot))
            if len(self._indexes) >= MAX_INDEXES:
                del self._indexes[next(iter(self._indexes))]
            self._indexes[id(robot.descriptors)] = index
        return index


@dataclass
class OrbBackend:
    """ORB keypoints (FAST + rotated BRIEF, Hamming distance): about 10x faster than SIFT, less tolerant of tilt."""

    max_features: int = 4000
    ratio: float = 0.8
    mutual: bool = True
    name: str = "orb"
    _detector: cv2.ORB = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._detector = cv2.ORB_create(nfeatures=self.max_features)

    def features(self, gray: np.ndarray, rect: Rect, scale: float = 1.0, tilt: float = 1.0,
                 dense: bool = False) -> Features:
        """ORB in ``gray[rect]`` (``dense`` changes nothing: the keypoint budget is fixed)."""
        return detect_features(self._detector, gray, rect, scale, tilt, "hamming")

    def match(self, human: Features, robot: Features) -> Matches:
        """Ratio test (and mutual check) on Hamming distances."""
        return match_features(human, robot, self.ratio, self.mutual)
