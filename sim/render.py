"""Offscreen rendering of RGB, depth and segmentation for both cameras.

Rendering runs on the CPU through Mesa's EGL (``MUJOCO_GL=egl``, set here
before MuJoCo is imported unless the caller chose another backend). Images are
row 0 at the top:

* RGB: ``(H, W, 3)`` uint8;
* depth: ``(H, W)`` float32, metres along the optical axis (``z_c`` of the
  surface point seen by each pixel; the background is at the far plane);
* segmentation: ``(H, W)`` int32 geom ids, -1 where no geom is seen.

Only geom groups 0-2 are drawn (``world.VISIBLE_GROUPS``): object collision
primitives stay hidden behind their textured meshes.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from dataclasses import dataclass  # noqa: E402
from typing import Literal  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from . import cameras  # noqa: E402
from .world import GLASSES_CAMERA, GLASSES_HEAD, ROBOT_CAMERA, VISIBLE_GROUPS, World  # noqa: E402

CameraName = Literal["robot", "glasses"]
_MJ_NAMES = {"robot": ROBOT_CAMERA, "glasses": GLASSES_CAMERA}
_INTRINSICS = {"robot": cameras.ROBOT_INTRINSICS, "glasses": cameras.GLASSES_INTRINSICS}


@dataclass(frozen=True)
class Frame:
    """One camera's images of the same instant, with the camera that took them."""

    camera: CameraName
    rgb: np.ndarray
    depth: np.ndarray
    segmentation: np.ndarray
    K: cameras.Intrinsics
    T_base_camera: np.ndarray


def intrinsics(camera: CameraName) -> cameras.Intrinsics:
    """Intrinsics of ``camera``."""
    return _INTRINSICS[camera]


def camera_pose(world: World, camera: CameraName) -> np.ndarray:
    """``T_base_camera`` (OpenCV axes) of ``camera`` as the model has it now."""
    cid = world.model.camera(_MJ_NAMES[camera]).id
    T = np.eye(4)
    T[:3, :3] = world.data.cam_xmat[cid].reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])
    T[:3, 3] = world.data.cam_xpos[cid]
    return T


def set_glasses_pose(world: World, T_base_camera: np.ndarray) -> None:
    """Move the glasses (a mocap body carrying the camera) to ``T_base_camera`` (OpenCV axes)."""
    mid = world.model.body_mocapid[world.model.body(GLASSES_HEAD).id]
    world.data.mocap_pos[mid] = T_base_camera[:3, 3]
    world.data.mocap_quat[mid] = cameras.mujoco_camera_quat(T_base_camera)
    mujoco.mj_kinematics(world.model, world.data)
    mujoco.mj_camlight(world.model, world.data)


def place_glasses(world: World, head: cameras.HeadPose) -> np.ndarray:
    """Put the glasses at a head pose (see :func:`cameras.glasses_pose`); returns the pose."""
    T = cameras.glasses_pose(head)
    set_glasses_pose(world, T)
    return T


class Renderer:
    """Offscreen renderers for one world, one GL context per camera size (reused)."""

    def __init__(self, world: World) -> None:
        self.world = world
        self._renderers: dict[CameraName, mujoco.Renderer] = {}
        self._option = mujoco.MjvOption()
        self._option.geomgroup[:] = VISIBLE_GROUPS
        self._option.sitegroup[:] = 0

    def _get(self, camera: CameraName) -> mujoco.Renderer:
        r = self._renderers.get(camera)
        if r is None:
            K = _INTRINSICS[camera]
            r = mujoco.Renderer(self.world.model, height=K.height, width=K.width)
            self._renderers[camera] = r
        return r

    def _draw(self, camera: CameraName) -> np.ndarray:
        r = self._get(camera)
        r.update_scene(self.world.data, camera=_MJ_NAMES[camera], scene_option=self._option)
        return r.render()

    def rgb(self, camera: CameraName) -> np.ndarray:
        """Colour image ``(H, W, 3)`` uint8."""
        return self._draw(camera).copy()

    def depth(self, camera: CameraName) -> np.ndarray:
        """Depth image ``(H, W)`` float32 (m along the optical axis)."""
        r = self._get(camera)
        r.enable_depth_rendering()
        try:
            return self._draw(camera).astype(np.float32)
        finally:
            r.disable_depth_rendering()

    def segmentation(self, camera: CameraName) -> np.ndarray:
        """Geom id per pixel ``(H, W)`` int32, -1 for the background."""
        r = self._get(camera)
        r.enable_segmentation_rendering()
        try:
            seg = self._draw(camera)
        finally:
            r.disable_segmentation_rendering()
        ids = seg[..., 0].astype(np.int32)
        ids[seg[..., 1] != int(mujoco.mjtObj.mjOBJ_GEOM)] = -1
        return ids

    def frame(self, camera: CameraName) -> Frame:
        """RGB, depth and segmentation of ``camera`` at the current instant."""
        return Frame(camera, self.rgb(camera), self.depth(camera), self.segmentation(camera),
                     _INTRINSICS[camera], camera_pose(self.world, camera))

    def close(self) -> None:
        """Free the GL contexts."""
        for r in self._renderers.values():
            r.close()
        self._renderers.clear()

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
