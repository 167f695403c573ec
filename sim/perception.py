"""Ground-truth perception: detections from segmentation, depth back-projection, scene updates.

* :func:`detect` plays the part of Grounding DINO + SAM 2 on either camera: for
  a category, every instance with at least ``MIN_PIXELS`` visible pixels, with
  its id, mask, box (pixel edges ``x0, y0, x1, y1``: the mask spans columns
  ``x0 .. x1 - 1``) and centre pixel. The centre is the mask pixel farthest
  from the mask's border (maximum of the distance transform, ties to the one
  nearest the mask centroid), so it always lies on the object even for a
  plate with a fruit on it; ``box_centre`` is the box's middle.
* :func:`backproject` turns a pixel and its depth into a base-frame point:
  ``p = t + R z [(u - cx) / fx, (v - cy) / fy, 1]``.
* :func:`current_scene` is the perception channel the executor reads: the
  objects' current poses (from the simulator's ground truth) as a DSL
  :class:`~famhri_rt.dsl.scene.Scene`, with robot-camera image boxes, the
  camera, the workspace, the gripper state and the TCP. Positions and yaws are
  rounded to 1e-6 (m, rad), image boxes to 0.01 px.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import cv2
import numpy as np

from famhri_rt.dsl.scene import GripperState, Scene, SceneObject

from . import cameras, predicates
from .render import Frame, camera_pose
from .scenarios import bounding_points
from .table import TABLE_HEIGHT, WORKSPACE
from .world import World

#: Fewest visible pixels for an instance to count as detected.
MIN_PIXELS: int = 20
#: A gripper narrower than this fraction of its range counts as closed when empty.
CLOSED_FRACTION: float = 0.5


@dataclass(frozen=True)
class Detection:
    """One detected instance in one image (pixels, see the module docstring)."""

    id: str
    category: str
    box: tuple[float, float, float, float]
    centre: tuple[float, float]
    mask: np.ndarray
    pixels: int

    @property
    def box_centre(self) -> tuple[float, float]:
        """Middle of the box (px)."""
        return (0.5 * (self.box[0] + self.box[2]), 0.5 * (self.box[1] + self.box[3]))


def _interior_pixel(mask: np.ndarray) -> tuple[float, float]:
    """Centre ``(u, v)`` of the mask pixel deepest inside the mask."""
    padded = np.pad(mask.astype(np.uint8), 1)
    dist = cv2.distanceTransform(padded, cv2.DIST_L2, 5)[1:-1, 1:-1]
    best = dist.max()
    rows, cols = np.nonzero(dist >= best - 1e-6)
    r0, c0 = np.nonzero(mask)
    cr, cc = r0.mean(), c0.mean()
    k = int(np.argmin((rows - cr) ** 2 + (cols - cc) ** 2))
    return (float(cols[k]) + 0.5, float(rows[k]) + 0.5)


def detect(world: World, segmentation: np.ndarray, category: str | None = None,
           min_pixels: int = MIN_PIXELS) -> list[Detection]:
    """Visible instances (of ``category``, or all) in a segmentation image, in id order.

    One pass counts every object's pixels (``bincount`` of the pixel owners); each instance's box comes from
    the rows and columns its mask touches, and its interior pixel from the distance transform of the mask
    cropped to that box (the crop's zero border stands for everything outside it)."""
    owner = np.where(segmentation >= 0, world.geom_object[np.maximum(segmentation, 0)], -1)
    counts = np.bincount(owner.ravel() + 1, minlength=len(world.object_ids) + 1)[1:]
    found = []
    for index in np.flatnonzero(counts >= max(min_pixels, 1)):
        oid = world.object_ids[int(index)]
        kind = world.objects[oid].kind
        if category is not None and kind.category != category:
            continue
        mask = owner == index
        rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
        r0, r1, c0, c1 = int(rows[0]), int(rows[-1]) + 1, int(cols[0]), int(cols[-1]) + 1
        u, v = _interior_pixel(mask[r0:r1, c0:c1])
        found.append(Detection(oid, kind.category, (float(c0), float(r0), float(c1), float(r1)), (u + c0, v + r0),
                               mask, int(counts[index])))
    return found


def detect_in_frame(world: World, frame: Frame, category: str | None = None) -> list[Detection]:
    """:func:`detect` on a rendered frame."""
    return detect(world, frame.segmentation, category)


def backproject(K: cameras.Intrinsics, T_base_camera: np.ndarray, u: float, v: float, depth: float) -> np.ndarray:
    """Base-frame point (m) seen at pixel ``(u, v)`` with optical-axis depth ``depth`` (m)."""
    p_cam = depth * np.array([(u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0])
    return T_base_camera[:3, :3] @ p_cam + T_base_camera[:3, 3]


def pixel_depth(depth: np.ndarray, u: float, v: float) -> float:
    """Depth (m) of the pixel that contains continuous coordinate ``(u, v)``."""
    r = min(max(int(math.floor(v)), 0), depth.shape[0] - 1)
    c = min(max(int(math.floor(u)), 0), depth.shape[1] - 1)
    return float(depth[r, c])


def backproject_in_frame(frame: Frame, u: float, v: float) -> np.ndarray:
    """Base-frame point at pixel ``(u, v)`` of a rendered frame, using its depth image."""
    return backproject(frame.K, frame.T_base_camera, u, v, pixel_depth(frame.depth, u, v))


def projected_box(world: World, object_id: str, K: cameras.Intrinsics, T_base_camera: np.ndarray
                  ) -> tuple[float, float, float, float] | None:
    """Image box of the object's bounding cylinder at its current pose, clipped to the image."""
    h = world.objects[object_id]
    pos, R = world.object_pose(object_id)
    local = bounding_points(h.kind.category, (0.0, 0.0, 0.0))
    uv, z = cameras.project(K, T_base_camera, local @ R.T + pos)
    if (z <= 0).any():
        return None
    x0, y0 = max(0.0, float(uv[:, 0].min())), max(0.0, float(uv[:, 1].min()))
    x1, y1 = min(float(K.width), float(uv[:, 0].max())), min(float(K.height), float(uv[:, 1].max()))
    if x0 >= x1 or y0 >= y1:
        return None
    return (x0, y0, x1, y1)


def _yaw(R: np.ndarray) -> float:
    return math.atan2(R[1, 0], R[0, 0])


def current_scene(world: World, image_boxes: Literal["projected", "rendered"] = "projected",
                  robot_frame: Frame | None = None) -> Scene:
    """The scene as the executor sees it now (see the module docstring).

    ``image_boxes="projected"`` (default, no rendering) boxes the projection of
    each bounding cylinder; ``"rendered"`` uses the visible extent in
    ``robot_frame`` (a robot-camera :class:`Frame`), falling back to the
    projection for objects not seen.
    """
    K = cameras.ROBOT_INTRINSICS
    T = camera_pose(world, "robot")
    seen: dict[str, tuple[float, float, float, float]] = {}
    if image_boxes == "rendered":
        if robot_frame is None or robot_frame.camera != "robot":
            raise ValueError("image_boxes='rendered' needs a robot-camera frame")
        seen = {det.id: det.box for det in detect_in_frame(world, robot_frame)}
    objects = []
    for oid in world.object_ids:
        h = world.objects[oid]
        pos, R = world.object_pose(oid)
        kind = h.kind
        box = seen.get(oid) or projected_box(world, oid, K, T)
        if box is not None:
            box = (round(box[0], 2), round(box[1], 2), round(box[2], 2), round(box[3], 2))
        objects.append(SceneObject(
            id=oid, category=kind.category, shape="cylinder",
            position=(round(float(pos[0]), 6), round(float(pos[1]), 6), round(float(pos[2]), 6)),
            yaw=round(_yaw(R), 6),
            size=(kind.diameter, kind.diameter, kind.height), image_box=box,
            graspable=kind.graspable, receptacle=kind.receptacle, pourable=kind.pourable,
        ))
    held = predicates.holding(world)
    width = world.gripper_width()
    state = "closed" if held is not None or width < CLOSED_FRACTION * 0.08 else "open"
    tcp = world.tcp_pose()[0]
    return Scene(
        table_height=TABLE_HEIGHT, workspace=WORKSPACE, objects=objects, camera=cameras.scene_camera(K, T),
        gripper=GripperState(state=state, holding=held),
        tcp=(round(float(tcp[0]), 6), round(float(tcp[1]), 6), round(float(tcp[2]), 6)),
    )
