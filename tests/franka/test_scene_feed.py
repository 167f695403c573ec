"""The Franka path's scene feed (no robot needed): a carried object moves with the measured TCP, and its
robot-camera box moves with it, so a pixel where it was no longer names it (a swap's second move on the
FR3 once put the second object onto the first)."""

from __future__ import annotations

import os

import numpy as np

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.bind import bind_pixels
from famhri_rt.dsl.scene_io import load_scene
from famhri_rt.dsl.targets import TableTarget
from famhri_rt.kinematics.panda import PandaKinematics
from famhri_rt.robot import READY_Q, RobotState
from famhri_rt.robots.scene_feed import PERIOD, SceneFileFeed, moved_image_box

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class ScriptedArmState:
    """Stands in for the arm's measured state: ``q`` set by the test, time advancing one feed period a read."""

    def __init__(self) -> None:
        self.q, self.t = READY_Q.copy(), 0.0

    def read_state(self) -> RobotState:
        self.t += PERIOD
        return RobotState(self.t, self.q.copy(), np.zeros(7), 0.05)


class Holding:
    held: str | None = None


def _centre_pixel(scene, oid):
    return scene.camera.project(scene.object(oid).position)


def test_a_carried_object_takes_its_camera_box_along_and_a_pixel_where_it_was_names_the_table() -> None:
    base = load_scene(os.path.join(ROOT, "examples", "scene.json"))
    arm, ex = ScriptedArmState(), Holding()
    feed = SceneFileFeed(base, arm)
    feed.executor = ex
    kin = PandaKinematics()
    old = base.object("fruit_1")
    u, v = _centre_pixel(base, "fruit_1")
    ex.held = "fruit_1"
    feed.latest()  # the grasp: the offset to the TCP is recorded
    q = READY_Q.copy()
    q[0] += 0.35  # carry it round the base
    arm.q = q
    feed.latest()  # carried there
    ex.held = None
    feed.latest()  # and released
    scene = feed.latest()
    new = scene.object("fruit_1")
    moved = np.asarray(new.position) - np.asarray(old.position)
    tcp_moved = kin.tcp_pose(q).translation - kin.tcp_pose(READY_Q).translation
    np.testing.assert_allclose(moved, tcp_moved, atol=1e-9)
    x0, y0, x1, y1 = new.image_box
    nu, nv = _centre_pixel(scene, "fruit_1")
    assert x0 <= nu <= x1 and y0 <= nv <= y1  # the box is where the object now is
    assert not (x0 <= u <= x1 and y0 <= v <= y1)  # and no longer where it was
    w_old, w_new = old.image_box[2] - old.image_box[0], x1 - x0
    assert 0.5 < w_new / w_old < 2.0  # the pinhole scale of a 0.3 m move, not a made-up box
    put = analyse(f'{{"steps": [{{"Put": [[{u}, {v}]]}}]}}', scene)
    bound = bind_pixels(put.plan, scene).steps[0]
    assert isinstance(bound.target, TableTarget)  # the free table point, not the object's old box


def test_an_unmoved_box_stays_and_a_box_without_a_camera_is_dropped() -> None:
    base = load_scene(os.path.join(ROOT, "examples", "scene.json"))
    o = base.object("cup_1")
    assert moved_image_box(base.camera, o.image_box, o.position, o.position) == o.image_box
    assert moved_image_box(None, o.image_box, o.position, (0.5, 0.0, 0.05)) is None
    assert moved_image_box(base.camera, None, o.position, (0.5, 0.0, 0.05)) is None
