"""The scene model: the world a plan is checked against (robot base frame, metres, radians).

Objects are boxes or upright cylinders with the centre of the shape as
``position`` and full extents as ``size``; the tallest top is derived; the
optional camera uses OpenCV axes and maps table pixels to table points.
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from dsl_cases import CAMERA, S3_OBJECTS, fruit, make_scene, plate, project, scene_dict
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from famhri_rt.dsl.scene import READY_TCP, Camera, Scene, SceneObject
from famhri_rt.dsl.scene_io import SceneError, load_scene, load_scene_text
from famhri_rt.dsl.state import initial_state, support_of

MINIMAL = {"workspace": {"min": [0.2, -0.5, 0.0], "max": [0.8, 0.5, 0.6]}, "objects": [{"id": "cup_1", "category": "cup", "position": [0.5, 0.2, 0.05], "size": [0.08, 0.08, 0.10]}]}


def test_defaults_of_a_minimal_scene() -> None:
    s = Scene.model_validate(MINIMAL)
    (o,) = s.objects
    assert (o.shape, o.yaw, o.image_box, o.graspable, o.receptacle, o.pourable) == ("box", 0.0, None, True, False, False)
    assert s.table_height == 0.0 and s.camera is None and s.gripper is None and s.tcp is None
    assert s.start_tcp == READY_TCP == (0.307, 0.0, 0.487)


def test_the_issue_example_scene_validates() -> None:
    d = copy.deepcopy(MINIMAL)
    d["objects"][0].update({"shape": "cylinder", "yaw": 0.0, "image_box": [610, 300, 700, 390], "graspable": True, "receptacle": False, "pourable": True})
    d.update({"camera": CAMERA, "gripper": {"state": "open", "holding": None}, "tcp": [0.307, 0.0, 0.487]})
    s = Scene.model_validate(d)
    assert s.camera is not None and s.gripper is not None and s.start_tcp == (0.307, 0.0, 0.487)


def test_tallest_top_is_derived_from_the_objects() -> None:
    s = make_scene()
    assert s.tallest_top == pytest.approx(max(o.position[2] + o.size[2] / 2 for o in s.objects)) == pytest.approx(0.095)
    assert make_scene(()).tallest_top == 0.0
    assert make_scene((), table_height=0.1).tallest_top == pytest.approx(0.1)
    assert "tallest_top" not in Scene.model_fields


def _invalid(mutate: Any) -> dict[str, Any]:
    d = scene_dict()
    mutate(d)
    return d


@pytest.mark.parametrize(
    ("what", "mutate"),
    [
        ("workspace inverted", lambda d: d["workspace"].update(min=[0.8, -0.5, 0.0], max=[0.2, 0.5, 0.6])),
        ("duplicate ids", lambda d: d["objects"].append(dict(d["objects"][0]))),
        ("holding an unknown object", lambda d: d.update(gripper={"state": "closed", "holding": "mug_9"})),
        ("holding with an open gripper", lambda d: d.update(gripper={"state": "open", "holding": "cup_1"})),
        ("gripper state", lambda d: d.update(gripper={"state": "ajar"})),
        ("image box inverted", lambda d: d["objects"][0].update(image_box=[10, 10, 5, 20])),
        ("zero size", lambda d: d["objects"][0].update(size=[0.1, 0.0, 0.1])),
        ("nan position", lambda d: d["objects"][0].update(position=[math.nan, 0.0, 0.0])),
        ("infinite table", lambda d: d.update(table_height=math.inf)),
        ("unknown shape", lambda d: d["objects"][0].update(shape="sphere")),
        ("bad id", lambda d: d["objects"][0].update(id="cup 1")),
        ("unknown field", lambda d: d["objects"][0].update(colour="red")),
        ("camera not rigid", lambda d: d["camera"].update(T_base_camera=[[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])),
        ("camera mirrored", lambda d: d["camera"].update(T_base_camera=[[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])),
        ("camera last row", lambda d: d["camera"].update(T_base_camera=[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]])),
        ("camera 3 rows", lambda d: d["camera"].update(T_base_camera=[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]])),
        ("camera focal", lambda d: d["camera"].update(fx=0.0)),
        ("no workspace", lambda d: d.pop("workspace")),
    ],
)
def test_invalid_scenes_are_refused(what: str, mutate: Any) -> None:
    with pytest.raises(ValidationError):
        Scene.model_validate(_invalid(mutate))
    with pytest.raises(SceneError):
        load_scene_text(json.dumps(_invalid(mutate), allow_nan=True), "s.json")


def test_scene_errors_name_file_line_and_column() -> None:
    text = json.dumps(_invalid(lambda d: d["objects"][3].update(size=[0.1, 0.1, -1])), indent=2)
    with pytest.raises(SceneError) as e:
        load_scene_text(text, "scene.json")
    k = text.index("-1")
    line, col = text.count("\n", 0, k) + 1, k - text.rfind("\n", 0, k)
    assert f"scene.json:{line}:{col}: [/objects/3/size/2]" in str(e.value)


def test_unreadable_scene_file(tmp_path: Path) -> None:
    with pytest.raises(SceneError, match="cannot read"):
        load_scene(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_bytes(b"\xff\xfe{")
    with pytest.raises(SceneError):
        load_scene(bad)


def test_smallest_box_wins_and_misses_are_none() -> None:
    s = make_scene((plate("plate_1", 0.45, -0.28), fruit("apple_1", 0.45, -0.28, on="plate_1")))
    apple, dish = s.object("apple_1"), s.object("plate_1")
    assert apple is not None and dish is not None and apple.image_box is not None and dish.image_box is not None
    u, v = (apple.image_box[0] + apple.image_box[2]) / 2, (apple.image_box[1] + apple.image_box[3]) / 2
    assert dish.box_contains_pixel(u, v)
    assert s.object_at_pixel(u, v) is apple
    assert s.object_at_pixel(dish.image_box[0] + 1, dish.image_box[1] + 1) is dish
    assert s.object_at_pixel(5, 5) is None


def test_equal_boxes_keep_scene_order() -> None:
    box = [100, 100, 200, 200]
    s = Scene.model_validate({**MINIMAL, "objects": [{"id": i, "category": "cup", "position": [0.5, 0.0, 0.05], "size": [0.1, 0.1, 0.1], "image_box": box} for i in ("b_1", "a_1")]})
    assert s.object_at_pixel(150, 150).id == "b_1"  # type: ignore[union-attr]


def test_a_fruit_on_a_plate_rests_on_the_plate() -> None:
    s = make_scene((plate("plate_1", 0.45, -0.28), fruit("apple_1", 0.45, -0.28, on="plate_1"), fruit("kiwi_1", 0.6, 0.1)))
    assert support_of(s.object("apple_1"), s) == "plate_1"  # type: ignore[arg-type]
    assert support_of(s.object("kiwi_1"), s) == "table"  # type: ignore[arg-type]
    assert initial_state(s).objects["apple_1"].support == "plate_1"


def test_footprint_follows_shape_and_yaw() -> None:
    long_box = SceneObject(id="b", category="box", position=(0.5, 0.0, 0.05), size=(0.2, 0.04, 0.1))
    assert long_box.footprint_contains(0.59, 0.0) and not long_box.footprint_contains(0.5, 0.05)
    turned = long_box.model_copy(update={"yaw": math.pi / 2})
    assert turned.footprint_contains(0.5, 0.09) and not turned.footprint_contains(0.59, 0.0)
    can = SceneObject(id="c", category="cup", shape="cylinder", position=(0.5, 0.0, 0.05), size=(0.1, 0.1, 0.1))
    assert can.footprint_contains(0.5 + 0.049, 0.0) and not can.footprint_contains(0.5 + 0.04, 0.04)  # corner of the box, off the disc


def test_camera_projection_agrees_with_the_reference_pinhole() -> None:
    cam = Camera.model_validate(CAMERA)
    for o in S3_OBJECTS:
        p = (o.xy[0], o.xy[1], 0.03)
        assert cam.project(p) == pytest.approx(project(p), abs=1e-9)


@settings(max_examples=60, deadline=None)
@given(x=st.floats(0.2, 0.8), y=st.floats(-0.5, 0.5), z=st.floats(0.0, 0.2))
def test_pixel_to_plane_inverts_projection(x: float, y: float, z: float) -> None:
    cam = Camera.model_validate(CAMERA)
    uv = cam.project((x, y, z))
    assert uv is not None
    xy = cam.pixel_to_plane(uv[0], uv[1], z)
    assert xy is not None and xy == pytest.approx((x, y), abs=1e-7)


def test_rays_that_miss_the_table() -> None:
    level = Camera.model_validate({**CAMERA, "T_base_camera": [[0, 0, 1, 0], [-1, 0, 0, 0], [0, -1, 0, 0.5], [0, 0, 0, 1]]})  # looking along +x
    assert level.pixel_to_plane(640.0, 360.0, 0.0) is None  # parallel to the table
    assert level.pixel_to_plane(640.0, 100.0, 0.0) is None  # above the horizon: behind the camera
    assert level.pixel_to_plane(640.0, 600.0, 0.0) is not None
    o, d = level.ray(640.0, 360.0)
    assert np.allclose(o, [0, 0, 0.5]) and np.allclose(d, [1, 0, 0])


def test_in_image_edges() -> None:
    cam = Camera.model_validate(CAMERA)
    assert cam.in_image(0, 0) and cam.in_image(1280, 720) and not cam.in_image(-0.1, 5) and not cam.in_image(5, 720.5)


def test_the_example_scene_file_loads(repo_root: Path) -> None:
    s = load_scene(repo_root / "examples" / "scene.json")
    assert s.camera is not None and {o.category for o in s.objects} >= {"cup", "fruit", "plate"}
    assert all(o.image_box is not None for o in s.objects)
