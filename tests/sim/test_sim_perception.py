"""Ground-truth perception checked against MuJoCo's own ray casts, in both cameras."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from famhri_rt.sim import cameras, perception
from famhri_rt.sim.cameras import HeadPose, pixel_ray
from famhri_rt.sim.render import Frame, Renderer, camera_pose, place_glasses
from famhri_rt.sim.world import VISIBLE_GROUPS, World

HEADS = [
    HeadPose(0.7, 0.5, 45.0, 0.0),
    HeadPose(0.4, 0.7, 60.0, 90.0),
    HeadPose(1.0, 0.3, 30.0, 180.0),
    HeadPose(0.55, 0.45, 40.0, -135.0),
]


def first_hit(world: World, frame: Frame, u: float, v: float) -> tuple[np.ndarray, str]:
    """Where the camera ray through pixel (u, v) first meets a drawn geom, and whose geom it is."""
    o, d = pixel_ray(frame.K, frame.T_base_camera, u, v)
    gid = np.zeros(1, dtype=np.int32)
    dist = mujoco.mj_ray(world.model, world.data, o, d, np.array(VISIBLE_GROUPS, dtype=np.uint8), 1, -1, gid)
    assert dist > 0
    return o + dist * d, world.geom_thing[int(gid[0])]


def visible_by_rays(world: World, frame: Frame, object_id: str) -> bool:
    """True when a ray through the projection of a point on the object's top hits the object first."""
    pos, _ = world.object_pose(object_id)
    top = pos + np.array([0.0, 0.0, 0.45 * world.objects[object_id].kind.height])
    uv, z = cameras.project(frame.K, frame.T_base_camera, top)
    u, v = uv[0]
    if z[0] <= 0 or not (0 <= u < frame.K.width and 0 <= v < frame.K.height):
        return False
    return first_hit(world, frame, u, v)[1] == object_id


def check_frame(world: World, frame: Frame) -> int:
    """Every detection carries the right id and back-projects onto its ray hit; every visible object is found."""
    detections = perception.detect_in_frame(world, frame)
    found = {det.id for det in detections}
    for det in detections:
        u, v = det.centre
        assert det.mask[int(v), int(u)]
        hit, owner = first_hit(world, frame, u, v)
        assert owner == det.id
        p = perception.backproject_in_frame(frame, u, v)
        assert np.linalg.norm(p - hit) < 0.01
        x0, y0, x1, y1 = det.box
        assert det.mask[:, : int(x0)].sum() == 0 and det.mask[: int(y0)].sum() == 0
        assert det.mask[:, int(x1):].sum() == 0 and det.mask[int(y1):].sum() == 0
    for oid in world.object_ids:
        if visible_by_rays(world, frame, oid):
            assert oid in found, f"{oid} is visible in the {frame.camera} camera but was not detected"
    return len(detections)


def test_robot_camera_finds_every_object_of_s1_and_s4(s1: World, s4: World, renderer_s1: Renderer,
                                                      renderer_s4: Renderer) -> None:
    for world, r in ((s1, renderer_s1), (s4, renderer_s4)):
        frame = r.frame("robot")
        assert check_frame(world, frame) == len(world.object_ids)  # the robot camera sees the whole table


@pytest.mark.parametrize("head", HEADS, ids=lambda h: f"d{h.distance}_h{h.height}_p{h.pitch_deg}_y{h.yaw_deg}")
def test_glasses_camera_finds_every_visible_object(s1: World, s4: World, renderer_s1: Renderer,
                                                   renderer_s4: Renderer, head: HeadPose) -> None:
    seen = 0
    for world, r in ((s1, renderer_s1), (s4, renderer_s4)):
        place_glasses(world, head)
        seen += check_frame(world, r.frame("glasses"))
    assert seen >= 4  # each head pose sees part of the table at least


def test_detect_by_category_and_box_inside_projection(s4: World, renderer_s4: Renderer) -> None:
    seg = renderer_s4.segmentation("robot")
    cups = perception.detect(s4, seg, "cup")
    assert [d.id for d in cups] == ["cup_1", "cup_2"]
    K, T = cameras.ROBOT_INTRINSICS, camera_pose(s4, "robot")
    for det in perception.detect(s4, seg):
        px = perception.projected_box(s4, det.id, K, T)
        assert px is not None
        assert det.box[0] >= px[0] - 2 and det.box[1] >= px[1] - 2
        assert det.box[2] <= px[2] + 2 and det.box[3] <= px[3] + 2
        # the projection of the object's centre falls inside its detection box
        uv, _ = cameras.project(K, T, s4.object_pose(det.id)[0])
        assert det.box[0] <= uv[0, 0] <= det.box[2] and det.box[1] <= uv[0, 1] <= det.box[3]


def test_depth_is_distance_along_the_optical_axis(s4: World, renderer_s4: Renderer) -> None:
    frame = renderer_s4.frame("robot")
    rng = np.random.default_rng(1)
    for u, v in rng.uniform([200, 250], [1100, 650], size=(20, 2)):
        hit, _ = first_hit(s4, frame, u, v)
        z_cam = (frame.T_base_camera[:3, :3].T @ (hit - frame.T_base_camera[:3, 3]))[2]
        assert perception.pixel_depth(frame.depth, u, v) == pytest.approx(z_cam, abs=2e-3)


def test_robot_camera_sees_the_whole_table_top() -> None:
    from famhri_rt.sim.table import TABLE_HEIGHT, TABLE_X, TABLE_Y

    edge = [(x, y, TABLE_HEIGHT) for x in np.linspace(*TABLE_X, 9) for y in TABLE_Y] + \
           [(x, y, TABLE_HEIGHT) for x in TABLE_X for y in np.linspace(*TABLE_Y, 9)]
    uv, z = cameras.project(cameras.ROBOT_INTRINSICS, cameras.robot_camera_pose(), np.array(edge))
    assert np.all(z > 0)
    assert np.all((uv > 0) & (uv < [1280, 720]))


def test_robot_camera_is_a_d435i_colour_stream(s4: World) -> None:
    K = cameras.ROBOT_INTRINSICS
    assert (K.width, K.height) == (1280, 720)
    assert K.fovx_deg == pytest.approx(69.0, abs=1.0) and K.fovy_deg == pytest.approx(42.0, abs=0.5)
    np.testing.assert_allclose(camera_pose(s4, "robot"), cameras.robot_camera_pose(), atol=1e-6)
    G = cameras.GLASSES_INTRINSICS
    assert (G.width, G.height) == (1408, 1408) and G.fovx_deg == pytest.approx(110.0)


def test_glasses_pose_follows_the_head_parameters(s1: World) -> None:
    head = HeadPose(0.8, 0.4, 35.0, 60.0)
    T = place_glasses(s1, head)
    np.testing.assert_allclose(camera_pose(s1, "glasses"), T, atol=1e-6)
    centre = np.array([0.5, 0.0, 0.0])
    eye = T[:3, 3]
    assert np.hypot(*(eye[:2] - centre[:2])) == pytest.approx(0.8)
    assert eye[2] == pytest.approx(0.4)
    forward = T[:3, 2]
    assert np.degrees(np.arcsin(-forward[2])) == pytest.approx(35.0)
    to_robot_cam = np.array(cameras.ROBOT_CAMERA_EYE[:2]) - centre[:2]
    to_eye = eye[:2] - centre[:2]
    angle = np.degrees(np.arctan2(to_eye[1], to_eye[0]) - np.arctan2(to_robot_cam[1], to_robot_cam[0]))
    assert angle == pytest.approx(60.0)
    assert abs(T[2, 0]) < 1e-9  # no roll: the image x axis stays level
    with pytest.raises(ValueError):
        cameras.glasses_pose(HeadPose(1.5, 0.4, 35.0, 0.0))
