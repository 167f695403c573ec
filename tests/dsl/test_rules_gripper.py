"""The gripper-state automaton (FAM2xx): each rule with a plan that breaks it and one that keeps it.

The automaton is the primitive table of ARCHITECTURE.md: pick only with an
open, empty gripper and no earlier pick waiting for its put; put and pour need a
held object; swap needs an open, empty gripper; opening while an object hangs in
mid-air drops it. Scenes without a ``gripper`` entry start in an unknown state.
"""

from __future__ import annotations

import pytest
from dsl_cases import (
    CLOSE,
    CUP_SPOTS,
    OPEN,
    RuleCase,
    check_rule_case,
    doc,
    move,
    move_to,
    pick,
    pour,
    put,
    rotate,
    swap,
    table,
)

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.parse import parse
from famhri_rt.dsl.verify import verify

PUT_APPLE = [OPEN, pick("apple_1"), CLOSE, put("plate_1"), OPEN]

CASES = [
    RuleCase("FAM201", "unknown-start", [pick("apple_1"), CLOSE, put("plate_1"), OPEN], PUT_APPLE, 0),
    RuleCase("FAM201", "closed-start", [pick("apple_1"), CLOSE], [OPEN, pick("apple_1"), CLOSE], 0, scene="s3_closed"),
    RuleCase("FAM201", "closed-by-plan", [OPEN, CLOSE, pick("apple_1"), CLOSE], [OPEN, CLOSE, OPEN, pick("apple_1"), CLOSE], 2),
    RuleCase(
        "FAM202",
        "no-put-between",
        [OPEN, pick("apple_1"), CLOSE, OPEN, pick("banana_1"), CLOSE],
        [OPEN, pick("apple_1"), CLOSE, put("plate_1"), OPEN, pick("banana_1"), CLOSE],
        4,
        "target",
    ),
    RuleCase("FAM202", "never-closed", [OPEN, pick("apple_1"), pick("banana_1"), CLOSE], [OPEN, pick("banana_1"), CLOSE], 2, "target"),
    RuleCase(
        "FAM203",
        "put-not-released",
        [OPEN, pick("apple_1"), CLOSE, put("plate_1"), pick("banana_1"), CLOSE],
        [OPEN, pick("apple_1"), CLOSE, put("plate_1"), OPEN, pick("banana_1"), CLOSE],
        4,
        "target",
    ),
    RuleCase("FAM203", "scene-holds", [pick("banana_1"), CLOSE], [put("plate_1"), OPEN, pick("banana_1"), CLOSE], 0, "target", scene="s3_holding_apple"),
    RuleCase("FAM204", "nothing-held", [OPEN, put("plate_1"), OPEN], PUT_APPLE, 1),
    RuleCase("FAM204", "pick-not-closed", [OPEN, pick("apple_1"), put("plate_1"), OPEN], PUT_APPLE, 2),
    RuleCase(
        "FAM205",
        "nothing-held",
        [OPEN, pour("plate_1")],
        [OPEN, pick("cup_1"), CLOSE, pour("plate_1"), put(table(*CUP_SPOTS["cup_1"])), OPEN],
        1,
    ),
    RuleCase("FAM206", "unknown-start", [swap("apple_1", "banana_1")], [OPEN, swap("apple_1", "banana_1")], 0),
    RuleCase(
        "FAM206",
        "holding",
        [OPEN, pick("apple_1"), CLOSE, swap("cup_1", "banana_1")],
        [OPEN, pick("apple_1"), CLOSE, put("plate_1"), OPEN, swap("cup_1", "banana_1")],
        3,
    ),
    RuleCase("FAM207", "after-grasp-lift", [OPEN, pick("apple_1"), CLOSE, OPEN], PUT_APPLE, 3),
    RuleCase(
        "FAM207",
        "after-pour",
        [OPEN, pick("cup_1"), CLOSE, pour("plate_1"), OPEN],
        [OPEN, pick("cup_1"), CLOSE, pour("plate_1"), put(table(*CUP_SPOTS["cup_1"])), OPEN],
        4,
    ),
    RuleCase(
        "FAM207",
        "lifted-after-put",
        [OPEN, pick("apple_1"), CLOSE, put("plate_1"), move(up=0.05), OPEN],
        [OPEN, pick("apple_1"), CLOSE, put("plate_1"), rotate(30), OPEN],
        5,
    ),
    RuleCase("FAM207", "after-move-to", [OPEN, pick("apple_1"), CLOSE, move_to("plate_1"), OPEN], PUT_APPLE, 4),
    RuleCase("FAM208", "ends-holding", [OPEN, pick("apple_1"), CLOSE], PUT_APPLE, 2),
    RuleCase("FAM209", "put-not-released", [OPEN, pick("apple_1"), CLOSE, put("plate_1")], PUT_APPLE, 3),
    RuleCase("FAM210", "open-twice", [OPEN, OPEN, pick("apple_1"), CLOSE], [OPEN, pick("apple_1"), CLOSE], 1),
    RuleCase("FAM210", "close-twice", [OPEN, pick("apple_1"), CLOSE, CLOSE], [OPEN, pick("apple_1"), CLOSE], 3),
    RuleCase("FAM210", "scene-closed", [CLOSE, OPEN], [OPEN, CLOSE], 0, scene="s3_closed"),
    RuleCase("FAM211", "pick-then-move", [OPEN, pick("apple_1"), move(up=0.05)], [OPEN, pick("apple_1"), CLOSE, move(up=0.05)], 1),
    RuleCase("FAM211", "plan-ends-at-grasp", [OPEN, pick("apple_1")], [OPEN, pick("apple_1"), CLOSE], 1),
]


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.id)
def test_rule(case: RuleCase) -> None:
    check_rule_case(case)


def test_first_open_gripper_is_never_redundant_even_when_the_scene_says_open(s3_open) -> None:
    a = analyse(doc([OPEN, pick("apple_1"), CLOSE, put("plate_1"), OPEN]), s3_open)
    assert a.ok and "FAM210" not in [d.code for d in a.diagnostics]
    b = analyse(doc([OPEN, OPEN]), s3_open)
    assert [(d.code, d.step) for d in b.diagnostics] == [("FAM210", 1)]


def test_known_open_gripper_may_pick_without_opening(s3_open) -> None:
    a = analyse(doc([pick("apple_1"), CLOSE, put("plate_1"), OPEN]), s3_open)
    assert a.ok, a.diagnostics


def test_swap_leaves_the_gripper_open_and_empty(s3) -> None:
    a = analyse(doc([OPEN, swap("apple_1", "banana_1"), pick("cup_1"), CLOSE, put(table(*CUP_SPOTS["cup_1"])), OPEN]), s3)
    assert a.ok, a.diagnostics


def test_remove_put_between_two_picks_reports_the_drop_and_the_second_pick(s3) -> None:
    a = analyse(doc([OPEN, pick("apple_1"), CLOSE, OPEN, pick("banana_1"), CLOSE, put("plate_2"), OPEN]), s3)
    errors = {(d.code, d.step) for d in a.diagnostics if d.is_error}
    assert ("FAM207", 3) in errors and ("FAM202", 4) in errors


def test_gripper_rules_run_without_a_scene() -> None:
    """The automaton is scene-free: the linter without --scene still finds these."""
    plan = parse(doc([pick("apple_1"), CLOSE, OPEN, pick("banana_1"), put("apple_1")])).plan
    assert plan is not None
    report = verify(plan, None)
    found = {(d.code, d.step) for d in report.diagnostics}
    assert {("FAM201", 0), ("FAM207", 2), ("FAM202", 3), ("FAM204", 4)} <= found
    assert "gripper" in report.checks_run and "geometry" not in report.checks_run


def test_diagnostics_of_a_step_point_at_the_step(s3) -> None:
    a = analyse(doc([pick("apple_1"), CLOSE]), s3)
    (d,) = [d for d in a.diagnostics if d.code == "FAM201"]
    assert (d.step, d.pointer, d.hint is not None) == (0, "/steps/0", True)


def test_rotating_at_the_grasp_pose_keeps_the_grasp(s3) -> None:
    """pick, rotate (align the fingers), close: the object is grasped; no FAM211, and the put is fine."""
    a = analyse(doc([OPEN, pick("apple_1"), rotate(30), CLOSE, put("plate_1"), OPEN]), s3)
    assert a.ok and a.diagnostics == []
    b = analyse(doc([OPEN, pick("apple_1"), rotate(30)]), s3)
    assert [(d.code, d.step) for d in b.diagnostics] == [("FAM211", 1)]


def test_a_moved_pick_is_never_grasped_even_without_a_scene() -> None:
    a = analyse(doc([OPEN, pick("apple_1"), move(up=0.05), CLOSE, put("plate_1"), OPEN]), None)
    found = [(d.code, d.step) for d in a.diagnostics]
    assert ("FAM211", 1) in found and ("FAM204", 4) in found
    b = analyse(doc([OPEN, pick("apple_1"), move(), CLOSE, put("plate_1"), OPEN]), None)  # a zero move
    assert b.ok and b.diagnostics == []


def test_scene_free_pixel_plans_track_the_held_object() -> None:
    px = {"pixel": [622, 296]}
    held = [OPEN, pick(px), CLOSE]
    assert analyse(doc([*held, put({"pixel": [560, 520]}), OPEN]), None).ok
    drop = analyse(doc([*held, OPEN]), None)
    assert [(d.code, d.step) for d in drop.diagnostics] == [("FAM207", 3)] and "pixel (622, 296)" in drop.diagnostics[0].message
    onto = analyse(doc([*held, put(px), OPEN]), None)
    assert [(d.code, d.step) for d in onto.diagnostics] == [("FAM104", 3)]
    ends = analyse(doc(held), None)
    assert [d.code for d in ends.diagnostics] == ["FAM208"]
