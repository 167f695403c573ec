"""Optional learned matcher: ALIKED keypoints + LightGlue, through OpenCV's DNN module, from local ONNX files.

Nothing is downloaded: the caller gives the paths of the two ONNX models
(for instance exported from the LightGlue repository). Construction raises
:class:`~famhri_rt.alignment.errors.BackendUnavailable` when a file is missing
or OpenCV cannot load it, so a caller can fall back to :class:`SiftBackend`.

Keypoint positions are handed to LightGlue in full-image pixels of the
original images (with the windows' tilt undone), with each image's full size,
so that its positional encoding sees one consistent frame per image.

This adapter has not been run against real weights here (none are installed);
it fixes the interface so that a learned matcher plugs into
:func:`famhri_rt.alignment.align` without touching the rest.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from famhri_rt.alignment.errors import BackendUnavailable
from famhri_rt.alignment.features import Features, detect_features
from famhri_rt.alignment.geometry import Rect
from famhri_rt.alignment.matching import Matches

__all__ = ["LightGlueBackend"]


@dataclass
class LightGlueBackend:
    """ALIKED + LightGlue from local ONNX models (see the module docstring).

    Attributes:
        aliked_model: path of the ALIKED ONNX model.
        lightglue_model: path of the LightGlue ONNX model.
        score_threshold: LightGlue match confidence threshold.
    """

    aliked_model: Path
    lightglue_model: Path
    score_threshold: float = 0.2
    name: str = "lightglue"
    _detector: object = field(init=False, repr=False)
    _matcher: object = field(init=False, repr=False)

    def __post_init__(self) -> None:
        for p in (self.aliked_model, self.lightglue_model):
            if not Path(p).is_file():
                raise BackendUnavailable(f"model file not found: {p} (LightGlue needs local ONNX weights)")
        try:
            self._detector = cv2.ALIKED_create(str(self.aliked_model))
            self._matcher = cv2.LightGlueMatcher_create(str(self.lightglue_model), self.score_threshold)
        except (cv2.error, AttributeError) as exc:
            raise BackendUnavailable(f"OpenCV cannot load the LightGlue models: {exc}") from exc

    def features(self, gray: np.ndarray, rect: Rect, scale: float = 1.0, tilt: float = 1.0,
                 dense: bool = False) -> Features:
        """ALIKED keypoints and descriptors in ``gray[rect]`` (given to the network as BGR; ``dense`` unused)."""
        bgr = cv2.cvtColor(gray, cv2.COLOR_GRAY2BGR) if gray.ndim == 2 else gray
        feats = detect_features(self._detector, bgr, rect, scale, tilt, "l2")  # type: ignore[arg-type]
        return Features(feats.points, feats.descriptors.astype(np.float32), (gray.shape[1], gray.shape[0]), "l2",
                        tilt)

    def match(self, human: Features, robot: Features) -> Matches:
        """LightGlue matches (``ratio`` holds the matcher's distance)."""
        if len(human) == 0 or len(robot) == 0:
            return Matches.empty()
        self._matcher.setPairInfo(human.points.astype(np.float32), robot.points.astype(np.float32),  # type: ignore[attr-defined]
                                  human.image_size, robot.image_size)
        found = self._matcher.match(human.descriptors, robot.descriptors)  # type: ignore[attr-defined]
        if not found:
            return Matches.empty()
        q = np.array([m.queryIdx for m in found])
        t = np.array([m.trainIdx for m in found])
        d = np.array([m.distance for m in found], dtype=float)
        return Matches(human.points[q].astype(float), robot.points[t].astype(float), d)
