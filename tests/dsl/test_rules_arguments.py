"""Arguments (FAM1xx): objects that exist and can take the action; targets that resolve.

A target is an object id, a robot-image pixel (the smallest object whose image
box contains it, else the table point under it through the camera), or a table
position. pick, pour and swap need objects; put and move_to also take positions.
"""

from __future__ import annotations

import pytest
from dsl_cases import (
    CLOSE,
    CUP_SPOTS,
    FREE_SPOT,
    OPEN,
    RuleCase,
    check_rule_case,
    doc,
    move_to,
    pick,
    pixel,
    pixel_of,
    pour,
    put,
    scene_named,
    swap,
    table,
    table_pixel,
)

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.parse import parse
from famhri_rt.dsl.verify import verify

S3 = scene_named("s3")
NO_CAM = scene_named("s3_no_camera")
assert S3 is not None and NO_CAM is not None
APPLE_PX = pixel(pixel_of(S3, "apple_1"))
TABLE_PX = pixel(table_pixel(S3, FREE_SPOT))
PUT_APPLE = [OPEN, pick("apple_1"), CLOSE, put("plate_1"), OPEN]
POUR_ON_BANANA = [OPEN, pick("banana_1"), CLOSE, put("plate_1"), OPEN, pick("cup_1"), CLOSE, pour("banana_1"), put(table(*CUP_SPOTS["cup_1"])), OPEN]

CASES = [
    RuleCase("FAM101", "pick", [OPEN, pick("mug_2"), CLOSE], [OPEN, pick("cup_2"), CLOSE], 1, "target"),
    RuleCase("FAM101", "put", [OPEN, pick("apple_1"), CLOSE, put("plate_9"), OPEN], PUT_APPLE, 3, "target"),
    RuleCase("FAM101", "swap-b", [OPEN, swap("apple_1", "kiwi_1")], [OPEN, swap("apple_1", "banana_1")], 1, "b"),
    RuleCase("FAM101", "move-to", [move_to("bowl_1")], [move_to("cup_1")], 0, "target"),
    RuleCase("FAM102", "pick-on-table", [OPEN, pick(TABLE_PX), CLOSE], [OPEN, pick(APPLE_PX), CLOSE], 1, "target"),
    RuleCase("FAM102", "swap-on-table", [OPEN, swap(APPLE_PX, TABLE_PX)], [OPEN, swap(APPLE_PX, pixel(pixel_of(S3, "banana_1")))], 1, "b"),
    RuleCase(
        "FAM103",
        "put-no-camera",
        [OPEN, pick("apple_1"), CLOSE, put(TABLE_PX), OPEN],
        [OPEN, pick("apple_1"), CLOSE, put(table(*FREE_SPOT)), OPEN],
        3,
        "target",
        scene="s3_no_camera",
    ),
    RuleCase("FAM103", "move-to-no-camera", [move_to(TABLE_PX)], [move_to(pixel(pixel_of(NO_CAM, "cup_1")))], 0, "target", scene="s3_no_camera"),
    RuleCase("FAM104", "put-onto-held", [OPEN, pick("apple_1"), CLOSE, put("apple_1"), OPEN], PUT_APPLE, 3, "target"),
    RuleCase("FAM104", "put-onto-held-pixel", [OPEN, pick(APPLE_PX), CLOSE, put(APPLE_PX), OPEN], [OPEN, pick(APPLE_PX), CLOSE, put(TABLE_PX), OPEN], 3, "target"),
    RuleCase("FAM104", "pour-onto-held", [OPEN, pick("cup_1"), CLOSE, pour("cup_1")], [OPEN, pick("cup_1"), CLOSE, pour("plate_1")], 3, "target"),
    RuleCase("FAM104", "no-scene", [OPEN, pick("apple_1"), CLOSE, put("apple_1"), OPEN], PUT_APPLE, 3, "target", scene="none"),
    RuleCase("FAM105", "pick-plate", [OPEN, pick("plate_1"), CLOSE], [OPEN, pick("apple_1"), CLOSE], 1, "target"),
    RuleCase("FAM105", "swap-plate", [OPEN, swap("plate_1", "apple_1")], [OPEN, swap("cup_1", "apple_1")], 1, "a"),
    RuleCase("FAM106", "pour-from-fruit", [OPEN, pick("apple_1"), CLOSE, pour("plate_1")], [OPEN, pick("cup_1"), CLOSE, pour("plate_1")], 3),
    RuleCase(
        "FAM107",
        "onto-fruit-on-table",
        [OPEN, pick("cup_1"), CLOSE, pour("banana_1"), put(table(*CUP_SPOTS["cup_1"])), OPEN],
        POUR_ON_BANANA,
        3,
        "target",
    ),
    RuleCase("FAM107", "onto-cup", [OPEN, pick("cup_1"), CLOSE, pour("cup_2")], [OPEN, pick("cup_1"), CLOSE, pour("plate_2")], 3, "target"),
    RuleCase("FAM108", "same-id", [OPEN, swap("apple_1", "apple_1")], [OPEN, swap("apple_1", "banana_1")], 1, "b"),
    RuleCase(
        "FAM108",
        "pixels-naming-one-object",
        [OPEN, swap(APPLE_PX, pixel([APPLE_PX["pixel"][0] + 2, APPLE_PX["pixel"][1] + 2]))],
        [OPEN, swap(APPLE_PX, pixel(pixel_of(S3, "banana_1")))],
        1,
        "b",
    ),
    RuleCase("FAM108", "same-id-no-scene", [OPEN, swap("apple_1", "apple_1")], [OPEN, swap("apple_1", "banana_1")], 1, "b", scene="none"),
    RuleCase("FAM109", "pick-table-position", [OPEN, pick(table(*FREE_SPOT)), CLOSE], [OPEN, pick("apple_1"), CLOSE], 1, "target"),
    RuleCase("FAM109", "pour-table-position", [OPEN, pick("cup_1"), CLOSE, pour(table(*FREE_SPOT))], [OPEN, pick("cup_1"), CLOSE, pour("plate_1")], 3, "target"),
    RuleCase("FAM110", "off-image", [OPEN, pick(pixel([1400, 300])), CLOSE], [OPEN, pick(APPLE_PX), CLOSE], 1, "target"),
    RuleCase("FAM110", "negative", [move_to(pixel([-5, 360]))], [move_to(pixel([640, 360]))], 0, "target"),
    RuleCase("FAM111", "put-on-cup", [OPEN, pick("apple_1"), CLOSE, put("cup_2"), OPEN], PUT_APPLE, 3, "target"),
    RuleCase(
        "FAM112",
        "spot-of-a-scene-object",
        [OPEN, pick("apple_1"), CLOSE, put(table(0.455, 0.215)), OPEN],
        [OPEN, pick("apple_1"), CLOSE, put(table(*FREE_SPOT)), OPEN],
        3,
        "target",
    ),
    RuleCase(
        "FAM112",
        "spot-filled-by-the-plan",
        [OPEN, pick("apple_1"), CLOSE, put(table(*FREE_SPOT)), OPEN, pick("banana_1"), CLOSE, put(table(FREE_SPOT[0] + 0.01, FREE_SPOT[1])), OPEN],
        [OPEN, pick("apple_1"), CLOSE, put(table(*FREE_SPOT)), OPEN, pick("banana_1"), CLOSE, put(table(FREE_SPOT[0] + 0.1, FREE_SPOT[1])), OPEN],
        7,
        "target",
    ),
    RuleCase(
        "FAM112",
        "pixel-on-the-spot-the-plan-filled",
        [OPEN, pick("apple_1"), CLOSE, put(table(*FREE_SPOT)), OPEN, pick("banana_1"), CLOSE, put(TABLE_PX), OPEN],
        [OPEN, pick("apple_1"), CLOSE, put(TABLE_PX), OPEN, pick("banana_1"), CLOSE, put("plate_2"), OPEN],
        7,
        "target",
    ),
]


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.id)
def test_rule(case: RuleCase) -> None:
    check_rule_case(case)


def test_unknown_object_names_what_the_scene_has(s3) -> None:
    a = analyse(doc([OPEN, pick("mug_2"), CLOSE]), s3)
    (d,) = [d for d in a.diagnostics if d.code == "FAM101"]
    assert '"mug_2"' in d.message
    for oid in s3.ids:
        assert oid in d.message
    assert d.hint is not None and "cup_2" in d.hint  # the closest id


def test_a_fruit_lying_on_a_plate_wins_over_the_plate() -> None:
    scene = scene_named("fruit_on_plate")
    assert scene is not None
    apple, plate = scene.object("apple_1"), scene.object("plate_1")
    assert apple is not None and plate is not None and apple.image_box is not None
    x0, y0, x1, y1 = apple.image_box
    centre = [(x0 + x1) / 2, (y0 + y1) / 2]
    assert plate.box_contains_pixel(*centre)  # the pixel is on both boxes
    a = analyse(doc([OPEN, pick(pixel(centre)), CLOSE, put("cup_1"), OPEN]), scene)
    assert "FAM105" not in [d.code for d in a.diagnostics]  # the plate would not be graspable
    assert a.ok
    b = analyse(doc([OPEN, pick(pixel(pixel_of(scene, "plate_1"))), CLOSE]), scene)
    assert ("FAM105", 1) in [(d.code, d.step) for d in b.diagnostics]


def test_pour_onto_something_already_resting_on_a_plate() -> None:
    scene = scene_named("fruit_on_plate")
    a = analyse(doc([OPEN, pick("cup_1"), CLOSE, pour("apple_1"), put(table(*CUP_SPOTS["cup_1"])), OPEN]), scene)
    assert a.ok, a.diagnostics


def test_a_fruit_taken_off_its_plate_no_longer_takes_a_pour() -> None:
    """The plan's own moves count both ways: once the fruit is off the plate, pouring onto it is wrong."""
    scene = scene_named("fruit_on_plate")
    steps = [OPEN, pick("apple_1"), CLOSE, put(table(*FREE_SPOT)), OPEN, pick("cup_1"), CLOSE, pour("apple_1")]
    a = analyse(doc(steps), scene)
    assert ("FAM107", 7) in [(d.code, d.step) for d in a.diagnostics]


def test_pixel_on_the_table_is_a_table_position_through_the_camera(s3) -> None:
    """A table pixel names the table point under it: the apple put there then takes that spot."""
    a = analyse(doc([OPEN, pick("apple_1"), CLOSE, put(TABLE_PX), OPEN]), s3)
    assert a.ok, a.diagnostics
    then = [pick("banana_1"), CLOSE, put(table(FREE_SPOT[0] + 0.005, FREE_SPOT[1] - 0.005)), OPEN]
    b = analyse(doc([OPEN, pick("apple_1"), CLOSE, put(TABLE_PX), OPEN, *then]), s3)
    assert ("FAM112", 7) in [(d.code, d.step) for d in b.diagnostics]
    assert "apple_1" in next(d.message for d in b.diagnostics if d.code == "FAM112")


def test_argument_rules_are_not_invented_without_a_scene() -> None:
    """Without a scene, ids and pixels are not looked up: only the scene-free FAM104/FAM108 remain."""
    plan = parse(doc([OPEN, pick("mug_9"), CLOSE, put({"pixel": [1, 1]}), OPEN, swap({"pixel": [1, 1]}, {"pixel": [900, 400]})])).plan
    assert plan is not None
    report = verify(plan, None)
    assert report.ok, report.diagnostics


def test_swap_of_the_same_pixel_without_a_scene() -> None:
    plan = parse(doc([OPEN, swap({"pixel": [5, 5]}, {"pixel": [5, 5]})])).plan
    assert plan is not None
    assert [(d.code, d.step) for d in verify(plan, None).diagnostics] == [("FAM108", 1)]
