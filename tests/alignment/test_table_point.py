"""A gazed table point maps into the robot image through the local table plane, within a few pixels.

One robot render and three glasses renders of S3 seed 0 (glasses at 45, 90
and 135 deg from the robot camera; about 2-3 s). The true robot pixel of a
free table point comes from the simulator's cameras (evaluation only: no pose
reaches :func:`map_table_point`).
"""

from __future__ import annotations

import json
import os

os.environ.setdefault("MUJOCO_GL", "egl")

from dataclasses import dataclass  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from famhri_rt.alignment import TablePointResult, map_table_point, robot_features  # noqa: E402

YAWS: tuple[float, ...] = (45.0, 90.0, 135.0)
#: Largest error allowed (robot px); measured errors are about 0.3-2 px.
TOLERANCE_PX: float = 4.0


@dataclass(frozen=True)
class Views:
    """Robot RGB and, per yaw, the glasses RGB with one free table point in both views (px)."""

    robot_rgb: np.ndarray
    robot_feats: tuple
    human_rgb: dict[float, np.ndarray]
    points: dict[float, tuple[np.ndarray, np.ndarray]]  # yaw -> (human uv, robot uv)


def _free(seg: np.ndarray, uv: np.ndarray, table: np.ndarray, half: int = 12) -> bool:
    """Whether the pixel and the square around it see the table only."""
    c, r = int(uv[0]), int(uv[1])
    if not (half <= c < seg.shape[1] - half and half <= r < seg.shape[0] - half):
        return False
    return bool(np.isin(seg[r - half:r + half + 1, c - half:c + half + 1], table).all())


@pytest.fixture(scope="module")
def views() -> Views:
    from famhri_rt.sim.cameras import GLASSES_INTRINSICS, ROBOT_INTRINSICS, HeadPose, project
    from famhri_rt.sim.render import Renderer, camera_pose, place_glasses
    from famhri_rt.sim.table import TABLE_HEIGHT, table_centre
    from famhri_rt.sim.world import build_world

    world = build_world("S3", 0)
    table = np.array([g for g, thing in enumerate(world.geom_thing) if thing == "table"])
    cx, cy = table_centre()[:2]
    grid = [np.array([cx + dx, cy + dy, TABLE_HEIGHT]) for dx in np.linspace(-0.2, 0.2, 9)
            for dy in np.linspace(-0.3, 0.3, 13)]
    grid.sort(key=lambda p: np.hypot(p[0] - cx, p[1] - cy))  # nearest the centre first
    with Renderer(world) as r:
        robot_rgb, robot_seg, T_robot = r.rgb("robot"), r.segmentation("robot"), camera_pose(world, "robot")
        human_rgb, points = {}, {}
        for yaw in YAWS:
            T = place_glasses(world, HeadPose(distance=0.7, height=0.5, pitch_deg=45.0, yaw_deg=yaw))
            human_rgb[yaw], seg = r.rgb("glasses"), r.segmentation("glasses")
            for X in grid:
                uh = project(GLASSES_INTRINSICS, T, X[None])[0][0]
                ur = project(ROBOT_INTRINSICS, T_robot, X[None])[0][0]
                if _free(seg, uh, table) and _free(robot_seg, ur, table):
                    points[yaw] = (uh, ur)
                    break
    return Views(robot_rgb, robot_features(robot_rgb), human_rgb, points)


@pytest.mark.parametrize("yaw", YAWS)
def test_a_free_table_point_lands_within_a_few_pixels(views: Views, yaw: float) -> None:
    uh, ur = views.points[yaw]
    res = map_table_point(views.human_rgb[yaw], views.robot_rgb, (float(uh[0]), float(uh[1])))
    assert not res.weak, res.reason
    assert res.robot_uv is not None and res.local_inliers >= 4
    assert np.hypot(res.robot_uv[0] - ur[0], res.robot_uv[1] - ur[1]) < TOLERANCE_PX


def test_precomputed_robot_features_give_the_same_point(views: Views) -> None:
    uh, _ = views.points[90.0]
    cold = map_table_point(views.human_rgb[90.0], views.robot_rgb, tuple(uh))
    warm = map_table_point(views.human_rgb[90.0], views.robot_rgb, tuple(uh), robot_feats=views.robot_feats)
    assert warm.robot_uv == pytest.approx(cold.robot_uv, abs=1e-6)


def test_excluded_boxes_remove_their_keypoints(views: Views) -> None:
    uh, _ = views.points[90.0]
    u, v = float(uh[0]), float(uh[1])
    res = map_table_point(views.human_rgb[90.0], views.robot_rgb, (u, v), robot_feats=views.robot_feats,
                          human_exclude=[(u - 400, v - 400, u + 400, v + 400)])
    assert res.weak and res.robot_uv is None and res.matches == 0


def test_a_blank_or_empty_image_is_weak_and_never_raises(views: Views) -> None:
    blank = np.full((1408, 1408, 3), 128, np.uint8)
    res = map_table_point(blank, views.robot_rgb, (700.0, 700.0))
    assert isinstance(res, TablePointResult) and res.weak and res.robot_uv is None and res.reason
    assert map_table_point(views.human_rgb[90.0], np.zeros((0, 0, 3), np.uint8), (700.0, 700.0)).weak
    assert map_table_point(np.zeros((0, 0)), views.robot_rgb, (1.0, 1.0)).reason == "an input image is empty"


def test_a_point_outside_the_image_is_weak(views: Views) -> None:
    for uv in ((-5.0, 10.0), (10.0, 2000.0), (float("nan"), 3.0)):
        res = map_table_point(views.human_rgb[45.0], views.robot_rgb, uv)
        assert res.weak and "outside the human image" in res.reason


def test_the_result_is_json_ready(views: Views) -> None:
    uh, _ = views.points[45.0]
    d = map_table_point(views.human_rgb[45.0], views.robot_rgb, tuple(uh), robot_feats=views.robot_feats).to_dict()
    back = json.loads(json.dumps(d))
    assert len(back["robot_uv"]) == 2 and np.shape(back["H"]) == (3, 3) and back["weak"] is False


def test_a_prepared_robot_view_gives_the_same_point(views: Views) -> None:
    from famhri_rt.alignment import prepare_robot_view

    uh, ur = views.points[135.0]
    view = prepare_robot_view(views.robot_rgb, eager=False)
    warm = map_table_point(views.human_rgb[135.0], views.robot_rgb, tuple(uh), robot_feats=views.robot_feats)
    fast = map_table_point(views.human_rgb[135.0], view, tuple(uh))
    assert not fast.weak and fast.robot_uv is not None and warm.robot_uv is not None
    # the same keypoints in another order: FLANN's trees differ a little, the point does not
    assert np.hypot(*np.subtract(fast.robot_uv, warm.robot_uv)) < 0.5
    assert np.hypot(fast.robot_uv[0] - ur[0], fast.robot_uv[1] - ur[1]) < TOLERANCE_PX
