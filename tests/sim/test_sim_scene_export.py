"""The perception channel and ``famhri scene``: scene JSON the DSL and its linter accept."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from famhri_rt.cli import main
from famhri_rt.dsl.scene import Scene
from famhri_rt.sim import cameras, faults, perception
from famhri_rt.sim.render import Renderer
from famhri_rt.sim.world import World, build_world

FLAGS = {"pawn": (True, False, False), "cup": (True, False, True), "fruit": (True, False, False),
         "plate": (False, True, False)}


def test_current_scene_describes_the_world(s4: World) -> None:
    scene = perception.current_scene(s4)
    assert Scene.model_validate_json(scene.model_dump_json()) == scene
    assert scene.ids == s4.object_ids
    for obj in scene.objects:
        pos, _ = s4.object_pose(obj.id)
        np.testing.assert_allclose(obj.position, pos, atol=1e-5)
        assert (obj.graspable, obj.receptacle, obj.pourable) == FLAGS[obj.category]
        assert obj.shape == "cylinder" and obj.size[0] == obj.size[1]
        assert abs(obj.bottom_z - scene.table_height) < 0.002  # everything stands on the table
        # the box holds the object's centre pixel, through the DSL camera model
        u, v = scene.camera.project(pos)
        assert obj.box_contains_pixel(u, v)
        assert scene.object_at_pixel(u, v).id == obj.id
    assert scene.camera.width == 1280 and scene.camera.height == 720
    np.testing.assert_allclose(scene.camera.matrix, cameras.robot_camera_pose(), atol=1e-9)
    assert scene.gripper.state == "open" and scene.gripper.holding is None
    np.testing.assert_allclose(scene.start_tcp, (0.307, 0.0, 0.487), atol=1e-3)
    tallest = max(o.top_z for o in scene.objects)
    assert scene.tallest_top == pytest.approx(tallest) and 0.09 < tallest < 0.1


def test_pixel_on_the_table_maps_back_through_the_exported_camera(s4: World) -> None:
    scene = perception.current_scene(s4)
    for x, y in [(0.4, -0.3), (0.6, 0.2), (0.7, 0.0)]:
        u, v = scene.camera.project((x, y, 0.0))
        assert scene.camera.in_image(u, v)
        np.testing.assert_allclose(scene.camera.pixel_to_plane(u, v, 0.0), (x, y), atol=1e-9)


def test_rendered_boxes_lie_within_the_projected_ones(s4: World, renderer_s4: Renderer) -> None:
    projected = perception.current_scene(s4)
    rendered = perception.current_scene(s4, image_boxes="rendered", robot_frame=renderer_s4.frame("robot"))
    for a, b in zip(projected.objects, rendered.objects):
        assert b.image_box[0] >= a.image_box[0] - 2 and b.image_box[2] <= a.image_box[2] + 2
        assert b.image_box[1] >= a.image_box[1] - 2 and b.image_box[3] <= a.image_box[3] + 2
        assert b.image_box_area > 0.4 * a.image_box_area  # nothing hides an object from the robot camera


def free_spot(world: World, moving: str) -> tuple[float, float]:
    """A table point at least 4 cm clear of every other object's footprint."""
    r = world.objects[moving].kind.diameter / 2
    for x in np.linspace(0.3, 0.7, 17):
        for y in np.linspace(-0.4, 0.4, 33):
            if all(np.hypot(x - p[0], y - p[1]) > r + world.objects[o].kind.diameter / 2 + 0.04
                   for o, p in world.rest_positions.items() if o != moving):
                return float(x), float(y)
    raise AssertionError("no free spot")


def test_scene_updates_follow_a_moved_object() -> None:
    world = build_world("S3", 6)
    before = perception.current_scene(world).object("fruit_2")
    x, y = free_spot(world, "fruit_2")
    faults.move_object(world, "fruit_2", (x, y, before.position[2] + 0.001))
    world.step(500)
    after = perception.current_scene(world).object("fruit_2")
    assert np.hypot(after.position[0] - x, after.position[1] - y) < 0.002
    assert after.position[2] == pytest.approx(before.position[2], abs=0.002)  # landed on the table
    assert after.image_box != before.image_box


def test_famhri_scene_prints_the_scene_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scene", "S3", "--seed", "1"]) == 0
    scene = Scene.model_validate_json(capsys.readouterr().out)
    assert sorted(o.category for o in scene.objects) == ["cup", "cup", "fruit", "fruit", "plate", "plate"]
    assert all(o.image_box is not None for o in scene.objects)
    assert scene.camera is not None
    assert main(["scene", "S3", "--seed", "1", "--indent", "0"]) == 0
    again = Scene.model_validate_json(capsys.readouterr().out)
    assert again == scene  # the same seed gives the same scene


def test_cli_lists_the_simulator_scenarios() -> None:
    from famhri_rt.commands import scene as command
    from famhri_rt.sim.scenarios import SCENARIOS

    assert command.SCENARIOS == SCENARIOS


def test_famhri_scene_refuses_bad_arguments(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scene", "S2", "--seed", "-1"]) == 2
    assert main(["scene", "S2", "--glasses", "2.0,0.5,45,0"]) == 2
    with pytest.raises(SystemExit) as exc:
        main(["scene", "S7"])
    assert exc.value.code == 2
    capsys.readouterr()


def test_famhri_scene_render_writes_pngs_of_both_cameras(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scene", "S1", "--seed", "4", "--render", str(tmp_path), "--glasses", "0.6,0.5,50,45"]) == 0
    capsys.readouterr()
    sizes = {"robot": (720, 1280), "glasses": (1408, 1408)}
    for cam, (h, w) in sizes.items():
        rgb = cv2.imread(str(tmp_path / f"S1_seed4_{cam}_rgb.png"))
        seg = cv2.imread(str(tmp_path / f"S1_seed4_{cam}_seg.png"))
        assert rgb.shape == (h, w, 3) and seg.shape == (h, w, 3)
        assert rgb.std() > 20  # a textured picture, not a blank frame
        assert np.abs(seg.astype(int) - rgb.astype(int)).sum() > 0  # the overlay marks something


def _lint(plan: dict, scene_path: Path, tmp_path: Path) -> subprocess.CompletedProcess[str]:
    plan_path = tmp_path / "plan.json"
    plan_path.write_text(json.dumps(plan))
    exe = shutil.which("famhri-lint")
    cmd = [exe] if exe else [sys.executable, "-m", "famhri_rt.dsl.lint"]
    return subprocess.run([*cmd, str(plan_path), "--scene", str(scene_path)], capture_output=True, text=True,
                          timeout=120)


@pytest.mark.parametrize("scenario,seed", [("S1", 3), ("S3", 1), ("S4", 17)])
def test_exported_scene_passes_famhri_lint_with_a_one_step_plan(scenario: str, seed: int, tmp_path: Path,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("famhri_rt.dsl.lint")
    assert main(["scene", scenario, "--seed", str(seed)]) == 0
    scene_path = tmp_path / "scene.json"
    scene_path.write_text(capsys.readouterr().out)
    scene = Scene.model_validate_json(scene_path.read_text())
    first = scene.objects[0]
    ok = _lint({"steps": [{"action": "move_to", "target": first.id}]}, scene_path, tmp_path)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    # the paper's form: a robot-image point inside the object's box
    x0, y0, x1, y1 = first.image_box
    point = _lint({"plan": [{"MoveTo": [[round((x0 + x1) / 2), round((y0 + y1) / 2)]]}]}, scene_path, tmp_path)
    assert point.returncode == 0, point.stdout + point.stderr
    # and the linter really reads the scene: an id it does not hold is an error
    bad = _lint({"steps": [{"action": "move_to", "target": f"{first.category}_99"}]}, scene_path, tmp_path)
    assert bad.returncode == 1
