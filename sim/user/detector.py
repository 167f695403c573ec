"""The simulation's Detector: ground-truth detections from a frame's segmentation, ids hidden in the human view.

Plays Grounding DINO + SAM 2 on either camera with
:func:`famhri_rt.sim.perception.detect` (every object instance with at least
``MIN_PIXELS`` visible pixels in the frame's geom-id segmentation): a box in
pixel edges ``(x0, y0, x1, y1)`` (the mask spans columns ``x0 .. x1 - 1``), the
``(H, W)`` bool mask, the category, score 1.

Ids:

* robot view: the scene object id (``fruit_1``, ...), as
  :func:`famhri_rt.sim.perception.current_scene` (the executor's scene) names it;
* human view: per-frame labels ``h0, h1, ...`` that name nothing in the scene,
  so the pipeline has to find the object again through multi-view alignment.
  Labels are given to *every* object seen in the frame, left to right by box
  centre ``u`` (ties: top to bottom by ``v``), before the category filter and the
  noise, so one object keeps its label across queries of one frame.
  :meth:`SimDetector.truth` maps ``(frame.t_us, label)`` back to the object
  id, for tests and diagnostics only.

Noise (:class:`DetectorNoise`, default off): each detection is missed with
probability ``miss_prob``; each box edge moves by ``N(0, box_jitter_px^2)`` px
(clipped to the image, at least 1 px wide and high; the mask is unchanged).
Draws come from one seeded generator, in call order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.interaction.interfaces import Detection, Frame, View

from ..perception import detect
from ..world import World

__all__ = ["DetectorNoise", "SimDetector"]


@dataclass(frozen=True)
class DetectorNoise:
    """Detector errors: miss probability, box-edge jitter (px, standard deviation), generator seed."""

    miss_prob: float = 0.0
    box_jitter_px: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        if not 0.0 <= self.miss_prob <= 1.0:
            raise ValueError(f"miss_prob must be in [0, 1], got {self.miss_prob}")
        if self.box_jitter_px < 0.0:
            raise ValueError(f"box_jitter_px must be >= 0, got {self.box_jitter_px}")


class SimDetector:
    """:class:`~famhri_rt.interaction.interfaces.Detector` from ground-truth segmentation (see the module docstring)."""

    def __init__(self, world: World, noise: DetectorNoise | None = None) -> None:
        self.world = world
        self.noise = noise or DetectorNoise()
        self._rng = np.random.default_rng(self.noise.seed)
        self._truth: dict[int, dict[str, str]] = {}

    def detect(self, frame: Frame, categories: tuple[str, ...] | None, view: View) -> list[Detection]:
        """Detections of ``categories`` (every object for ``None``) in ``frame``, in ``view``'s id scheme.

        Robot view: in scene order (``world.object_ids``); human view: in label
        order (left to right). Raises ``ValueError`` for a frame without a
        segmentation (not a simulated frame) or an unknown view.
        """
        if frame.segmentation is None:
            raise ValueError("SimDetector needs a simulated frame (one with a segmentation)")
        if view not in ("human", "robot"):
            raise ValueError(f"view must be 'human' or 'robot', got {view!r}")
        seen = detect(self.world, frame.segmentation)
        if view == "human":
            seen = sorted(seen, key=lambda d: (0.5 * (d.box[0] + d.box[2]), 0.5 * (d.box[1] + d.box[3]), d.id))
            labels = [f"h{i}" for i in range(len(seen))]
            self._truth[int(frame.t_us)] = dict(zip(labels, (d.id for d in seen)))
        else:
            labels = [d.id for d in seen]
        wanted = None if categories is None else {c.lower() for c in categories}
        shape = frame.segmentation.shape
        out = []
        for label, d in zip(labels, seen):
            if wanted is not None and d.category.lower() not in wanted:
                continue
            if self.noise.miss_prob > 0.0 and self._rng.random() < self.noise.miss_prob:
                continue
            out.append(Detection(id=label, category=d.category, box=self._jitter(d.box, shape), mask=d.mask))
        return out

    def _jitter(self, box: tuple[float, float, float, float], shape: tuple[int, ...]
                ) -> tuple[float, float, float, float]:
        s = self.noise.box_jitter_px
        if s <= 0.0:
            return box
        h, w = float(shape[0]), float(shape[1])
        x0, y0, x1, y1 = (float(b) + float(e) for b, e in zip(box, self._rng.normal(0.0, s, 4)))
        x0, x1 = min(max(x0, 0.0), w - 1.0), min(max(x1, 1.0), w)
        y0, y1 = min(max(y0, 0.0), h - 1.0), min(max(y1, 1.0), h)
        return (x0, y0, max(x1, x0 + 1.0), max(y1, y0 + 1.0))

    def truth(self, frame_t_us: int, label: str) -> str | None:
        """The scene object id behind human-view ``label`` of the frame at ``frame_t_us`` (``None`` if unknown).

        For tests and diagnostics only: the pipeline must never call it.
        """
        return self._truth.get(int(frame_t_us), {}).get(label)

    def labels(self, frame_t_us: int) -> dict[str, str]:
        """Every human-view label of the frame at ``frame_t_us`` and its object id (a copy; diagnostics only)."""
        return dict(self._truth.get(int(frame_t_us), {}))
