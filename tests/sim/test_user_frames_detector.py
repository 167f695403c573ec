"""The simulated user's FrameSource, Detector and Confirmer: frames at the head pose, ids hidden, answers timed.

Two renders in all (one glasses frame, one robot frame, about 1 s): the
glasses stand 0.7 m out at 90 deg from the robot camera over S3 seed 0.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from famhri_rt.gaze.camera import pinhole_camera
from famhri_rt.gaze.trajectory import Trajectory
from famhri_rt.interaction.interfaces import Frame
from famhri_rt.sim.cameras import GLASSES_INTRINSICS, HeadPose, glasses_pose, project
from famhri_rt.sim.perception import current_scene
from famhri_rt.sim.user.confirmer import ConfirmerOptions, SimConfirmer
from famhri_rt.sim.user.detector import DetectorNoise, SimDetector
from famhri_rt.sim.user.frames import SimFrameSource, check_glasses_camera, robot_frame
from famhri_rt.sim.world import World, build_world

HEAD_0 = HeadPose(distance=0.7, height=0.5, pitch_deg=45.0, yaw_deg=90.0)
HEAD_1 = HeadPose(distance=0.7, height=0.5, pitch_deg=45.0, yaw_deg=100.0)


def _T_device_camera() -> np.ndarray:
    """An off-centre, tilted camera on the device (10 deg about x, a few cm out), so the composition matters."""
    a = np.radians(10.0)
    T = np.eye(4)
    T[:3, :3] = [[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]]
    T[:3, 3] = [0.05, -0.01, 0.02]
    return T


CAMERA = pinhole_camera("camera-rgb", 1408, 1408, 110.0, T_device_camera=_T_device_camera())


def _trajectory() -> Trajectory:
    inv = np.linalg.inv(CAMERA.T_device_camera)
    poses = np.stack([glasses_pose(HEAD_0) @ inv, glasses_pose(HEAD_1) @ inv])
    return Trajectory(t_us=np.array([0, 1_000_000], dtype=np.int64), T_world_device=poses)


def _state(world: World) -> dict[str, np.ndarray]:
    d = world.data
    return {k: np.array(getattr(d, k), copy=True) for k in
            ("qpos", "qvel", "act", "ctrl", "mocap_pos", "mocap_quat", "xpos", "xquat", "cam_xpos", "cam_xmat")} | {
        "time": np.array(d.time)}


@pytest.fixture(scope="module")
def world() -> World:
    return build_world("S3", 0)


@pytest.fixture(scope="module")
def rendered(world: World) -> tuple[SimFrameSource, Frame, Frame, dict[str, np.ndarray], dict[str, np.ndarray]]:
    """The source, its glasses frame at t = 0, the robot frame, and the world state before and after."""
    before = _state(world)
    source = SimFrameSource(world, _trajectory(), CAMERA)
    frame = source.frame_at(0)
    robot = source.robot_frame()
    after = _state(world)
    yield source, frame, robot, before, after
    source.close()


def test_rendering_leaves_the_world_state_alone(rendered) -> None:
    _, _, _, before, after = rendered
    for key, value in before.items():
        assert np.array_equal(value, after[key]), key


def test_a_glasses_frame_is_rendered_at_the_head_pose(world: World, rendered) -> None:
    source, frame, _, _, _ = rendered
    assert frame.rgb.shape == (1408, 1408, 3) and frame.segmentation.shape == (1408, 1408)
    assert frame.camera is CAMERA and frame.t_us == 0
    assert np.allclose(source.camera_pose(0), glasses_pose(HEAD_0), atol=1e-9)
    det = SimDetector(world)
    found = det.detect(frame, None, "human")
    assert len(found) >= 4
    for d in found:
        oid = det.truth(frame.t_us, d.id)
        uv, z = project(GLASSES_INTRINSICS, glasses_pose(HEAD_0), world.object_pose(oid)[0][None])
        x0, y0, x1, y1 = d.box
        assert z[0] > 0 and x0 <= uv[0, 0] <= x1 and y0 <= uv[0, 1] <= y1, (oid, uv, d.box)


def test_frames_are_cached_by_time(rendered) -> None:
    source, frame, _, _, _ = rendered
    n = source.renders
    assert source.frame_at(0) is frame and source.frame_at(-5_000) is frame  # clamped to the first pose
    assert source.renders == n


def test_glasses_frames_show_the_world_as_it_was_when_the_user_spoke() -> None:
    """Frames rendered after the world changed (the arm hovering, an object moved) still show the table of the
    speech (``at_speech``, the default); with ``at_speech=False`` they show the world now."""
    world = build_world("S3", 0)
    then = SimFrameSource(world, _trajectory(), CAMERA, cache_size=0)
    live = SimFrameSource(world, _trajectory(), CAMERA, cache_size=0, at_speech=False)
    try:
        before = then.frame_at(0)
        fruit = next(o for o in world.objects if o.startswith("fruit"))
        x, y, z = world.object_pose(fruit)[0]
        world.set_object_pose(fruit, (x + 0.12, y - 0.08, z), 0.0)
        mujoco.mj_forward(world.model, world.data)
        assert np.array_equal(then.frame_at(0).segmentation, before.segmentation)
        assert not np.array_equal(live.frame_at(0).segmentation, before.segmentation)
    finally:
        then.close()
        live.close()


def test_frame_times_snap_to_the_frame_rate_and_clamp_to_the_trajectory(world: World) -> None:
    source = SimFrameSource(world, _trajectory(), CAMERA, fps=10.0)
    assert source.frame_time(149_999) == 100_000 and source.frame_time(150_001) == 200_000
    assert source.frame_time(-1) == 0 and source.frame_time(5_000_000) == 1_000_000
    assert np.allclose(source.camera_pose(2_000_000), glasses_pose(HEAD_1), atol=1e-9)


def test_only_the_rendered_glasses_camera_is_accepted() -> None:
    check_glasses_camera(CAMERA)
    with pytest.raises(ValueError, match="render"):
        check_glasses_camera(pinhole_camera("rgb", 1280, 720, 110.0))
    with pytest.raises(ValueError, match="focal"):
        check_glasses_camera(pinhole_camera("rgb", 1408, 1408, 90.0))


def test_robot_view_ids_are_the_scene_ids(world: World, rendered) -> None:
    _, _, robot, _, _ = rendered
    assert robot.camera is None and robot.segmentation is not None
    found = SimDetector(world).detect(robot, None, "robot")
    scene_ids = [o.id for o in current_scene(world).objects]
    assert [d.id for d in found] == [i for i in scene_ids if i in {d.id for d in found}]
    assert len(found) == len(scene_ids)  # S3 seed 0: everything in view of the robot camera
    assert all(d.mask is not None and d.mask.shape == robot.segmentation.shape for d in found)


def test_human_view_labels_hide_the_ids_but_truth_maps_them_back(world: World, rendered) -> None:
    _, frame, _, _, _ = rendered
    det = SimDetector(world)
    found = det.detect(frame, None, "human")
    assert [d.id for d in found] == [f"h{i}" for i in range(len(found))]
    assert not {d.id for d in found} & set(world.object_ids)
    centres = [0.5 * (d.box[0] + d.box[2]) for d in found]
    assert centres == sorted(centres)  # left to right
    ids = [det.truth(frame.t_us, d.id) for d in found]
    assert len(set(ids)) == len(ids) and set(ids) <= set(world.object_ids)
    assert all(world.objects[i].kind.category == d.category for i, d in zip(ids, found))
    assert det.truth(frame.t_us, "h99") is None and det.truth(123, "h0") is None


def test_categories_filter_and_labels_stay_put(world: World, rendered) -> None:
    _, frame, robot, _, _ = rendered
    det = SimDetector(world)
    every = {d.id: d for d in det.detect(frame, None, "human")}
    cups = det.detect(frame, ("cup",), "human")
    assert cups and all(d.category == "cup" for d in cups)
    assert all(every[d.id].box == d.box for d in cups)  # same label for the same object
    assert {d.category for d in det.detect(robot, ("plate", "fruit"), "robot")} == {"plate", "fruit"}
    assert det.detect(robot, ("pawn",), "robot") == []


def test_detector_noise_misses_and_jitters(world: World, rendered) -> None:
    _, _, robot, _, _ = rendered
    assert SimDetector(world, DetectorNoise(miss_prob=1.0)).detect(robot, None, "robot") == []
    clean = {d.id: d.box for d in SimDetector(world).detect(robot, None, "robot")}
    noisy = SimDetector(world, DetectorNoise(box_jitter_px=3.0, seed=1)).detect(robot, None, "robot")
    shifts = np.array([np.subtract(d.box, clean[d.id]) for d in noisy])
    assert 0.5 < np.abs(shifts).mean() < 10.0
    assert all(0 <= d.box[0] < d.box[2] <= 1280 and 0 <= d.box[1] < d.box[3] <= 720 for d in noisy)


def test_a_frame_without_segmentation_is_refused(world: World) -> None:
    with pytest.raises(ValueError, match="segmentation"):
        SimDetector(world).detect(Frame(0, np.zeros((4, 4, 3), np.uint8)), None, "robot")


def test_robot_frame_function_renders_without_a_source_and_without_touching_the_world(world: World) -> None:
    before = _state(world)
    frame = robot_frame(world, t_us=42)
    assert frame.t_us == 42 and frame.rgb.shape == (720, 1280, 3) and frame.camera is None
    assert all(np.array_equal(v, _state(world)[k]) for k, v in before.items())


# -- confirmer -------------------------------------------------------------------------------------

def test_the_confirmer_tells_the_truth_after_a_simulated_delay() -> None:
    c = SimConfirmer({"plate_1"})
    assert c.ask("Is it this one?", "plate_1", 5.0) is True
    assert c.ask("Is it this one?", "plate_2", 5.0) is False
    assert c.waited_s == pytest.approx(1.6)
    assert [(e.object_id, e.answer, e.truth) for e in c.log] == [("plate_1", True, True), ("plate_2", False, False)]


def test_no_answer_is_none_after_the_timeout() -> None:
    c = SimConfirmer({"cup_1"}, options=ConfirmerOptions(never_answer=True))
    assert c.ask("This one?", "cup_1", 3.0) is None and c.waited_s == pytest.approx(3.0)
    slow = SimConfirmer({"cup_1"}, answer_delay_s=2.0)
    assert slow.ask("This one?", "cup_1", 1.5) is None and slow.waited_s == pytest.approx(1.5)


def test_a_lying_user_flips_answers_at_the_given_rate() -> None:
    always = SimConfirmer({"cup_1"}, options=ConfirmerOptions(lie_prob=1.0))
    assert always.ask("?", "cup_1", 5.0) is False and always.ask("?", "cup_2", 5.0) is True
    assert all(e.lied for e in always.log)
    some = SimConfirmer({"cup_1"}, options=ConfirmerOptions(lie_prob=0.3, seed=4))
    lies = sum(some.ask("?", "cup_1", 5.0) is False for _ in range(400))
    assert 80 < lies < 160


def test_table_points_are_confirmed_where_the_hand_hovers() -> None:
    hand = [0.50, 0.10, 0.30]
    c = SimConfirmer([(0.52, 0.12)], hover=lambda: hand)
    assert c.ask("Here?", None, 5.0) is True
    hand[:2] = [0.40, -0.10]
    assert c.ask("Here?", None, 5.0) is False
    assert c.ask("This one?", "cup_1", 5.0) is False
    assert SimConfirmer([(0.5, 0.1, 0.0)]).ask("Here?", None, 5.0) is True  # no hover: any meant point
    assert SimConfirmer({"cup_1"}).ask("Here?", None, 5.0) is False
    assert c.questions == 3


def test_a_question_about_one_target_is_answered_for_that_target() -> None:
    """The user means fruit_1 for the first target and fruit_2 for the second: fruit_1 offered for the second
    target is a no, though the user means it elsewhere."""
    c = SimConfirmer(["fruit_1", "plate_1", "fruit_2", "plate_2"])
    assert c.ask("Do you mean this mango?", "fruit_1", 5.0, target=0) is True
    assert c.ask("Do you mean this peach?", "fruit_1", 5.0, target=2) is False
    assert c.ask("Do you mean this peach?", "fruit_2", 5.0, target=2) is True
    assert c.ask("Do you mean this one?", "fruit_1", 5.0) is True  # no target named: any meant object
