"""The paper's example and a plan for every command of its appendix table verify with no error.

Each plan is checked with object ids, with robot-image pixels instead of ids,
in the canonical ``{"steps": [...]}`` shape and in the paper's bare-list
shape, against the S3-like scene without a ``gripper`` entry (so every plan
must open the gripper before it picks). Warnings such as "ends holding" are
fine; the expected ones are listed.
"""

from __future__ import annotations

import pytest
from dsl_cases import FREE_SPOT, PlanCase, all_plans, doc, make_scene, paper_example, pixel_of, table_pixel

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.primitives import CloseGripper, OpenGripper, Pick, Put
from famhri_rt.dsl.targets import PixelTarget

SCENE = make_scene()
PLANS = all_plans(SCENE)
COMMANDS = {c.name.removesuffix("_pixels") for c in PLANS}

#: Plans that end holding what they grasped: "pick up" and "lift and turn".
ENDS_HOLDING = {"pick_up", "lift_and_turn"}


def test_the_catalogue_has_every_appendix_command() -> None:
    assert COMMANDS == {
        "pick_up",
        "put_on_plate",
        "put_then_pour",
        "put_this_there",
        "two_on_one_plate",
        "one_on_each_plate",
        "lift_and_turn",
        "swap",
        "show_me",
        "hungry",
        "hungry_cream",
        "paper_example",
    }


@pytest.mark.parametrize("shape", ["steps", "list", "plan"])
@pytest.mark.parametrize("case", PLANS, ids=lambda c: c.name)
def test_plan_verifies_without_error(case: PlanCase, shape: str) -> None:
    a = analyse(doc(case.steps, shape), SCENE)
    assert a.plan is not None and len(a.plan.steps) == len(case.steps)
    assert a.ok, [(d.code, d.step, d.message) for d in a.diagnostics]
    warnings = {d.code for d in a.diagnostics}
    expected = {"FAM208"} if case.name.removesuffix("_pixels") in ENDS_HOLDING else set()
    assert warnings == expected


def test_the_paper_example_reads_as_written() -> None:
    """"Please put the apple here on the table": open, pick(apple pixel), close, put(table pixel), open."""
    case = paper_example(SCENE)
    text = doc(case.steps, "list")
    assert '{"Pick": [[' in text and '{"OpenGripper": []}' in text
    a = analyse(text, SCENE)
    assert a.ok and a.diagnostics == []
    apple, spot = pixel_of(SCENE, "apple_1"), table_pixel(SCENE, FREE_SPOT)
    assert a.plan is not None
    assert a.plan.steps == [
        OpenGripper(),
        Pick(target=PixelTarget(pixel=tuple(apple))),
        CloseGripper(),
        Put(target=PixelTarget(pixel=tuple(spot))),
        OpenGripper(),
    ]


def test_plans_also_verify_when_the_gripper_is_known_open() -> None:
    scene = make_scene(gripper={"state": "open", "holding": None})
    for case in PLANS:
        assert analyse(doc(case.steps), scene).ok, case.name


def test_pixel_plans_resolve_to_the_objects_the_named_plans_use() -> None:
    """The pixel variant of each plan names the same objects: the same findings with the same messages ("ends holding apple_1")."""
    named = {c.name: c for c in PLANS if not c.name.endswith("_pixels")}
    for c in PLANS:
        if c.name.endswith("_pixels"):
            a = analyse(doc(c.steps), SCENE)
            b = analyse(doc(named[c.name.removesuffix("_pixels")].steps), SCENE)
            assert [(d.code, d.step, d.message) for d in a.diagnostics] == [(d.code, d.step, d.message) for d in b.diagnostics]


@pytest.mark.parametrize("case", PLANS, ids=lambda c: c.name)
def test_plans_also_lint_clean_without_a_scene(case: PlanCase) -> None:
    """Scene-free checks only (the linter without --scene): a pixel plan still tracks what it holds."""
    a = analyse(doc(case.steps, "list"), None)
    assert a.ok, [(d.code, d.step, d.message) for d in a.diagnostics]
    expected = {"FAM208"} if case.name.removesuffix("_pixels") in ENDS_HOLDING else set()
    assert {d.code for d in a.diagnostics} == expected
