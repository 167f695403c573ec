"""Geometry (FAM3xx): workspace, clearance, the ``move`` rules, and out-of-range numbers.

Clearance (ARCHITECTURE.md): during horizontal travel the lowest point of the
fingers and of a held object stays above the tallest object's top + margin
(default 0.05 m). A move ends above the table (with any held object) and inside
the workspace; a move with a horizontal part may not start or end below
clearance; a purely vertical move below clearance is fine. ``move`` offsets are
metres: up = +z, forward = +x, right = -y of the robot base.
"""

from __future__ import annotations

import json

import pytest
from dsl_cases import (
    CLOSE,
    FREE_SPOT,
    OPEN,
    RuleCase,
    check_rule_case,
    doc,
    make_scene,
    move,
    move_to,
    pick,
    put,
    rotate,
    table,
)

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.parse import parse
from famhri_rt.dsl.verify import VerifyConfig, verify

LIFT = [OPEN, pick("apple_1"), CLOSE, move(up=0.10)]

CASES = [
    RuleCase("FAM301", "put-off-the-table", [OPEN, pick("apple_1"), CLOSE, put(table(0.95, 0.0)), OPEN], [OPEN, pick("apple_1"), CLOSE, put(table(*FREE_SPOT)), OPEN], 3, "target"),
    RuleCase("FAM301", "move-to-far-position", [move_to(table(0.5, -0.7))], [move_to(table(0.5, -0.3))], 0, "target"),
    RuleCase("FAM301", "object-out-of-reach", [OPEN, pick("cup_far"), CLOSE], [OPEN, pick("cup_1"), CLOSE], 1, "target", scene="far_cup"),
    RuleCase("FAM302", "down-into-the-table", [OPEN, pick("apple_1"), CLOSE, move(up=-0.30)], LIFT, 3, "offset"),
    RuleCase("FAM302", "held-object-below-the-table", [OPEN, pick("apple_1"), CLOSE, move(up=-0.16)], [OPEN, pick("apple_1"), CLOSE, move(up=-0.10)], 3, "offset"),
    RuleCase("FAM303", "beyond-workspace-front", [move(forward=0.60)], [move(forward=0.30)], 0, "offset"),
    RuleCase("FAM303", "above-workspace-top", [move(up=0.20)], [move(up=0.10)], 0, "offset"),
    RuleCase(
        "FAM304",
        "sideways-at-place-height",
        [OPEN, pick("apple_1"), CLOSE, put("plate_1"), move(right=0.1)],
        [OPEN, pick("apple_1"), CLOSE, put("plate_1"), OPEN, move(right=0.1)],
        4,
        "offset",
    ),
    RuleCase("FAM304", "starts-low", [move_to("cup_1"), move(up=-0.1), move(forward=0.05)], [move_to("cup_1"), move(up=-0.1), move(up=0.1), move(forward=0.05)], 2, "offset"),
    RuleCase("FAM304", "ends-low", [move_to("cup_1"), move(up=-0.1, forward=0.05)], [move_to("cup_1"), move(up=0.02, forward=0.05)], 1, "offset"),
    RuleCase("FAM304", "at-the-grasp-pose", [OPEN, pick("apple_1"), move(right=0.05)], [OPEN, pick("apple_1"), move(up=0.05)], 2, "offset"),
    RuleCase("FAM305", "beyond-180", [rotate(181)], [rotate(180)], 0, "degrees"),
    RuleCase("FAM305", "beyond-minus-180", [rotate(-270)], [rotate(-180)], 0, "degrees"),
    RuleCase("FAM306", "absurd-offset", [move(up=0.1, forward=3.0)], [move(up=0.1, forward=0.3)], 0, "offset"),
    RuleCase("FAM307", "nan-degrees", '{"steps": [{"action": "rotate", "degrees": NaN}]}', '{"steps": [{"action": "rotate", "degrees": 45}]}', 0),
    RuleCase("FAM307", "infinite-offset", '{"steps": [{"action": "move", "offset": {"up": Infinity}}]}', '{"steps": [{"action": "move", "offset": {"up": 0.05}}]}', 0),
    RuleCase("FAM307", "huge-integer", '[{"Rotate": [[1' + "0" * 400 + "]]}]", '[{"Rotate": [[10]]}]', 0),
    RuleCase("FAM307", "nan-pixel", '[{"MoveTo": [[NaN, 300]]}]', '[{"MoveTo": [[640, 360]]}]', 0),
    RuleCase("FAM308", "clearance-above-the-workspace", [OPEN, pick("apple_1"), CLOSE], [OPEN, rotate(10)], 1, scene="low_ceiling"),
]


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.id)
def test_rule(case: RuleCase) -> None:
    check_rule_case(case)


@pytest.mark.parametrize(
    ("offset", "ok"),
    [
        ({"up": 0.15}, True),  # +z: 0.40 -> 0.55
        ({"up": 0.25}, False),  # 0.65 > 0.60
        ({"forward": 0.45}, True),  # +x: 0.30 -> 0.75
        ({"forward": -0.15}, False),  # 0.15 < 0.20
        ({"right": 0.75}, True),  # -y: 0.30 -> -0.45
        ({"right": -0.25}, False),  # 0.55 > 0.50
    ],
)
def test_move_axes_are_up_z_forward_x_right_minus_y(offset: dict[str, float], ok: bool) -> None:
    """From TCP (0.30, 0.30, 0.40) m in an empty workspace x 0.2..0.8, y -0.5..0.5, z 0..0.6."""
    scene = make_scene((), tcp=[0.30, 0.30, 0.40])
    a = analyse(doc([{"action": "move", "offset": offset}]), scene)
    assert a.ok is ok, a.diagnostics
    if not ok:
        assert [d.code for d in a.diagnostics] == ["FAM303"]


@pytest.mark.parametrize(
    ("xyz", "ok"),
    [([0.15, 0.0, 0.0], True), ([0.25, 0.0, 0.0], False), ([0.0, 0.75, 0.0], True), ([0.0, -0.25, 0.0], False), ([0.0, 0.0, 0.45], True), ([0.0, 0.0, -0.15], False)],
)
def test_paper_movexyz_is_x_up_y_right_z_forward(xyz: list[float], ok: bool) -> None:
    scene = make_scene((), tcp=[0.30, 0.30, 0.40])
    a = analyse(json.dumps([{"MoveXYZ": [xyz]}]), scene)
    assert a.ok is ok, a.diagnostics


def test_tcp_starts_at_the_ready_pose_without_a_scene_tcp() -> None:
    """Ready TCP (0.307, 0.0, 0.487): up 0.11 stays under the 0.60 top, up 0.12 does not."""
    scene = make_scene(())
    assert analyse(doc([move(up=0.11)]), scene).ok
    assert [d.code for d in analyse(doc([move(up=0.12)]), scene).diagnostics] == ["FAM303"]


def test_clearance_counts_the_held_object() -> None:
    """Same TCP height, once empty and once holding the 9.5 cm cup: only the cup sweeps through cup_2."""
    tcp = [0.45, 0.0, 0.18]  # fingertips 0.17 m, cup bottom 0.1325 m; clearance level 0.095 + 0.05 = 0.145 m
    empty = make_scene(gripper={"state": "open", "holding": None}, tcp=tcp)
    holding = make_scene(gripper={"state": "closed", "holding": "cup_1"}, tcp=tcp)
    sideways = doc([move(right=0.1)])
    assert analyse(sideways, empty).ok
    codes = [(d.code, d.step) for d in analyse(sideways, holding).diagnostics]
    assert ("FAM304", 0) in codes
    assert analyse(doc([move(up=-0.03)]), holding).ok  # vertical below clearance is fine


def test_purely_vertical_moves_below_clearance_are_fine(s3) -> None:
    a = analyse(doc([OPEN, pick("apple_1"), move(up=0.02), move(up=-0.02), CLOSE]), s3)
    assert not any(d.code.startswith("FAM30") for d in a.diagnostics), a.diagnostics


@pytest.mark.parametrize(("margin", "ok"), [(0.05, True), (0.0, True), (0.10, False)])
def test_margin_is_configurable(margin: float, ok: bool) -> None:
    """Fingertips at 0.16 m over cups 0.095 m tall: clear by 0.065 m."""
    scene = make_scene(gripper={"state": "open", "holding": None}, tcp=[0.45, 0.0, 0.17])
    plan = parse(doc([move(forward=0.05)])).plan
    assert plan is not None
    report = verify(plan, scene, config=VerifyConfig(margin=margin))
    assert report.ok is ok
    assert ("FAM304" in report.codes()) is (not ok)


def test_travel_height_follows_the_margin(s3) -> None:
    """After a grasp the object is lifted to clearance; a larger margin lifts it higher (FAM303 at the top)."""
    steps = doc([OPEN, pick("apple_1"), CLOSE, move(up=0.40)])
    assert analyse(steps, s3, config=VerifyConfig(margin=0.05)).ok  # 0.1725 + 0.40 <= 0.60
    a = analyse(steps, s3, config=VerifyConfig(margin=0.10))  # 0.2225 + 0.40 > 0.60
    assert [(d.code, d.step) for d in a.diagnostics if d.is_error] == [("FAM303", 3)]


def test_clearance_above_the_workspace_depends_on_the_margin() -> None:
    """Workspace top 0.15 m over 0.095 m cups: the lift with the apple needs 0.095 + margin + 0.0275 m of TCP height."""
    plan = parse(doc([OPEN, pick("apple_1"), CLOSE])).plan
    assert plan is not None
    low = make_scene(workspace={"min": [0.2, -0.5, 0.0], "max": [0.8, 0.5, 0.15]}, tcp=[0.3, 0.0, 0.14])
    assert "FAM308" in verify(plan, low).codes()
    assert "FAM308" not in verify(plan, low, config=VerifyConfig(margin=0.02)).codes()
    assert verify(plan, make_scene(tcp=[0.3, 0.0, 0.14])).ok
