"""Pixel targets bound once to the ids and table points they name in the scene."""

from __future__ import annotations

import json

import pytest

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.bind import bind_pixels
from famhri_rt.dsl.resolve import resolve
from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.targets import PixelTarget, TableTarget


def _plan(steps: list[dict], scene: Scene):  # type: ignore[no-untyped-def]
    plan = analyse(json.dumps({"steps": steps}), scene).plan
    assert plan is not None
    return plan


def _centre(scene: Scene, oid: str) -> list[float]:
    x0, y0, x1, y1 = scene.object(oid).image_box
    return [(x0 + x1) / 2, (y0 + y1) / 2]


def test_pixel_on_an_object_becomes_its_id_and_a_table_pixel_its_table_point(s3: Scene) -> None:
    table_px = [5.0, s3.camera.height - 5.0]  # a corner of the image: table, no box
    plan = _plan([{"action": "pick", "target": {"pixel": _centre(s3, "apple_1")}}, {"action": "close_gripper"},
                  {"action": "put", "target": {"pixel": table_px}}, {"action": "open_gripper"}], s3)
    bound = bind_pixels(plan, s3)
    assert bound.steps[0].target == "apple_1"
    put = bound.steps[2].target
    assert isinstance(put, TableTarget)
    expected = resolve(PixelTarget(pixel=tuple(table_px)), s3, False)
    assert put.table == pytest.approx(expected.xy)
    assert bound.steps[1] == plan.steps[1] and bound.steps[3] == plan.steps[3]


def test_ids_table_targets_and_unresolved_pixels_are_kept(s3: Scene) -> None:
    plan = _plan([{"action": "pick", "target": "banana_1"}, {"action": "close_gripper"},
                  {"action": "put", "target": {"table": [0.5, 0.1]}}, {"action": "swap", "a": "cup_1", "b": {"pixel": [3.0, 3.0]}}], s3)
    bound = bind_pixels(plan, s3)
    assert bound.steps[0].target == "banana_1"
    assert bound.steps[2].target == TableTarget(table=(0.5, 0.1))
    assert bound.steps[3].b == PixelTarget(pixel=(3.0, 3.0))  # swap needs an object: this pixel names none


def test_binding_is_against_the_given_scene_not_a_later_one(s3: Scene) -> None:
    """Moving the object's box away after binding does not change what the plan names."""
    px = _centre(s3, "apple_1")
    plan = _plan([{"action": "pick", "target": {"pixel": px}}], s3)
    bound = bind_pixels(plan, s3)
    moved = s3.model_copy(update={"objects": [o.model_copy(update={"image_box": (0.0, 0.0, 1.0, 1.0)}) if o.id == "apple_1" else o
                                              for o in s3.objects]})
    assert resolve(plan.steps[0].target, moved, True).__class__.__name__ == "Unresolved"
    assert bound.steps[0].target == "apple_1"
