"""Perception on a path without a camera: a scene model from a file, republished at 20 Hz.

A real robot has no ground truth, and on the Franka path no robot camera is configured yet, so the scene the
verifier, the skills and the loop use is the file's. The executor's scene monitors expect a live feed: the
stale-scene rule (FLT525, 0.3 s without a new scene) and the perceived half of the lost-object rule (FLT524:
the held object must stay at its grasp offset from the TCP). So :class:`SceneFileFeed`:

- hands out a *new* scene object at most every :data:`PERIOD` s of robot time (the executor polls every 50
  ticks, 20 Hz), so that the feed is fresh while the loop runs and goes stale if the loop stops polling;
- moves a held object with the measured TCP: at the first poll that sees the executor holding ``oid`` it
  records ``offset = p_object - p_tcp(q_measured)`` (m, base frame), and from then on publishes
  ``p_tcp(q_measured) + offset``; a released object stays where it was let go. Its robot-camera box moves
  with it (:func:`moved_image_box`): a box left where the object was would let a pixel there still name it
  (a swap's second move would put the object on the first, where it now is).

The lost-object rule therefore has no independent sensor on this path: its perceived half can only fire if
the feed itself is wrong, and only the finger width (the gripper's own reading) can see a dropped object.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from famhri_rt.dsl.scene import Camera, GripperState, Scene
from famhri_rt.kinematics.panda import PandaKinematics

#: Seconds of robot time between two published scenes.
PERIOD = 0.05


def moved_image_box(camera: Camera | None, box: tuple[float, float, float, float] | None,
                    p_old: tuple[float, float, float], p_new: tuple[float, float, float]
                    ) -> tuple[float, float, float, float] | None:
    """The robot-camera box (px) of an object moved from ``p_old`` to ``p_new`` (m, base frame): the box moved
    with the projection of its centre and scaled about it by the depth ratio ``z_old / z_new`` (pinhole
    scale); None without a camera or a box, or when either centre is behind the camera."""
    if camera is None or box is None:
        return None
    old, new = camera.project(p_old), camera.project(p_new)
    if old is None or new is None:
        return None
    T = camera.matrix  # depth: the camera-frame z of each centre
    view = T[:3, 2]
    k = float(view @ (np.asarray(p_old, float) - T[:3, 3]) / (view @ (np.asarray(p_new, float) - T[:3, 3])))
    (u0, v0), (u1, v1) = old, new
    x0, y0, x1, y1 = box
    return (float(u1 + k * (x0 - u0)), float(v1 + k * (y0 - v0)), float(u1 + k * (x1 - u0)), float(v1 + k * (y1 - v0)))


class SceneFileFeed:
    """``latest()`` for the executor (see the module docstring); ``robot`` gives the measured state."""

    def __init__(self, scene: Scene, robot: Any, kinematics: PandaKinematics | None = None) -> None:
        self.base, self.robot = scene, robot
        self.kin = kinematics or PandaKinematics()
        self.executor: Any = None  # set by the composition root: whose ``held`` object follows the TCP
        self._scene = scene
        self._t = -np.inf
        self._held: tuple[str, np.ndarray] | None = None
        self._moved: dict[str, tuple[float, float, float]] = {}
        self.published = 0

    def reset(self, scene: Scene | None = None) -> None:
        """Start again from ``scene`` (the file reloaded) or from the original scene."""
        self.base = scene if scene is not None else self.base
        self._scene, self._t, self._held, self._moved = self.base, -np.inf, None, {}

    def latest(self) -> Scene:
        """The newest scene: a new object at most every :data:`PERIOD` s of the robot's clock."""
        st = self.robot.read_state()
        if st.t - self._t < PERIOD:
            return self._scene
        self._t = st.t
        held = getattr(self.executor, "held", None)
        tcp = self.kin.tcp_pose(st.q).translation
        if held is None:
            self._held = None
        elif self._held is None or self._held[0] != held:
            o = self._scene.object(held)
            if o is not None:
                self._held = (held, np.asarray(o.position, dtype=float) - tcp)
        if self._held is not None:
            oid, offset = self._held
            p = tcp + offset
            self._moved[oid] = (float(p[0]), float(p[1]), float(p[2]))
        camera = self.base.camera
        objects = [o.model_copy(update={"position": self._moved[o.id],
                                        "image_box": moved_image_box(camera, o.image_box, o.position, self._moved[o.id])})
                   if o.id in self._moved else o for o in self.base.objects]
        gripper = GripperState(state="closed", holding=held) if held is not None else self.base.gripper
        self._scene = self.base.model_copy(update={"objects": objects, "gripper": gripper,
                                                   "tcp": tuple(float(v) for v in tcp)})
        self.published += 1
        return self._scene
