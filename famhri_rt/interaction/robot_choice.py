"""From the glasses view to the robot's: the referred object's id, or the table point meant.

- An object: multi-view alignment (:func:`famhri_rt.alignment.align`) of its
  human-view box and mask against the robot-view detections of its category
  (all detections for ``stuff``), against the robot frame prepared once per
  frame (:func:`famhri_rt.alignment.prepare_robot_view`).
- A place: the fused gaze point ``uv`` (the recency-weighted geometric median of the window's gaze pixels)
  goes through a table-plane homography fitted around it
  (:func:`famhri_rt.alignment.map_table_point`) to a robot pixel, and through the
  robot camera's calibration onto the table plane: ``(x, y)`` m, base frame
  (:meth:`famhri_rt.dsl.scene.Camera.pixel_to_plane`).

Both return a :class:`RobotChoice`; ``weak`` with a ``reason`` when the
evidence is too thin to act on without asking.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from famhri_rt.agents.contracts import STUFF
from famhri_rt.alignment import Candidate, PreparedRobotView, Target, align, map_table_point, prepare_robot_view
from famhri_rt.dsl.scene import Scene

from .interfaces import Detection, Frame


@dataclass(frozen=True)
class RobotChoice:
    """The robot-view object id, or the table point (m), with how sure and why not."""

    object_id: str | None = None
    table: tuple[float, float] | None = None
    weak: bool = False
    reason: str = ""
    confidence: float = 1.0

    def referred(self) -> str | dict[str, list[float]]:
        """The planning agent's ``referred`` item."""
        if self.object_id is not None:
            return self.object_id
        assert self.table is not None
        return {"table": [round(self.table[0], 4), round(self.table[1], 4)]}


class RobotView:
    """The robot camera frame, its detections and its features, for every target of one interaction."""

    def __init__(self, frame: Frame, detections: list[Detection], scene: Scene) -> None:
        self.frame, self.detections, self.scene = frame, detections, scene
        self._prepared: PreparedRobotView | None = None

    def prepare(self) -> PreparedRobotView:
        """Prepare the robot frame for alignment now, in full: every simulated view of every pass and the windows
        and kd-trees of every category's candidates (:func:`famhri_rt.alignment.prepare_robot_view`). A stream
        calls it when the frame arrives, off the path from the last word."""
        categories = sorted({d.category for d in self.detections}) + [STUFF]
        self._prepared = prepare_robot_view(self.frame.rgb, candidates=[self.candidates(c) for c in categories])
        return self._prepared

    def features(self) -> PreparedRobotView:
        """The prepared robot frame: :meth:`prepare`'s, or, when nothing prepared it ahead, one whose sets are
        computed as the alignments ask for them (most settle on the first view of the first pass)."""
        if self._prepared is None:
            self._prepared = prepare_robot_view(self.frame.rgb, eager=False)
        return self._prepared

    def of_category(self, category: str) -> list[Detection]:
        """Robot-view detections of ``category`` that are objects of the scene (all for ``stuff``)."""
        ids = set(self.scene.ids)
        return [d for d in self.detections if d.id in ids and (category == STUFF or d.category == category)]

    def candidates(self, category: str) -> list[Candidate]:
        """The alignment's candidates for ``category``: :meth:`of_category` as :class:`Candidate` s."""
        return [Candidate(d.id, d.box, d.mask) for d in self.of_category(category)]


def align_object(human: Frame, target: Detection, category: str, view: RobotView) -> RobotChoice:
    """The robot-view object that the human-view detection ``target`` is."""
    cands = view.candidates(category)
    if not cands:
        return RobotChoice(weak=True, reason=f"the robot camera sees no {category}")
    result = align(human.rgb, view.features(), Target(target.box, target.mask), cands)
    if result.object_id is None:
        return RobotChoice(weak=True, reason=result.reason or "no alignment")
    return RobotChoice(object_id=result.object_id, weak=result.weak, reason=result.reason,
                       confidence=result.confidence)


def table_point(human: Frame, uv: np.ndarray, view: RobotView, human_objects: Sequence[Detection] = ()) -> RobotChoice:
    """The table point (m) that the human-view gaze point ``uv`` (px) shows, through the robot camera.

    Keypoints on the objects (``human_objects`` in the glasses view, every robot-view detection) are left
    out of the table plane's fit: they stand above it.
    """
    camera = view.scene.camera
    if camera is None:
        return RobotChoice(weak=True, reason="the scene has no robot camera calibration")
    # gaze pixels have their centres at integers, the alignment's pixel edges at integers: + 0.5
    mapped = map_table_point(human.rgb, view.features(), (float(uv[0]) + 0.5, float(uv[1]) + 0.5),
                             human_exclude=[d.box for d in human_objects],
                             robot_exclude=[d.box for d in view.detections])
    if mapped.weak or mapped.robot_uv is None:
        return RobotChoice(weak=True, reason=f"the table around the gaze point could not be matched: {mapped.reason}")
    xy = camera.pixel_to_plane(float(mapped.robot_uv[0]), float(mapped.robot_uv[1]), view.scene.table_height)
    if xy is None:
        return RobotChoice(weak=True, reason="the mapped point is not on the table")
    return RobotChoice(table=xy)
