"""Reading plans (FAM0xx): the canonical JSON, the paper's loose shapes, JSON in prose or fences.

Every primitive reads the same from its canonical form and from the shape an
LLM following the paper's prompt writes; action names match in any case and
spacing; what cannot be read becomes a located diagnostic, never an exception.
"""

from __future__ import annotations

import json

import pytest
from dsl_cases import OPEN, RuleCase, check_rule_case, resolve_pointer

from famhri_rt.dsl.parse import parse, parse_value
from famhri_rt.dsl.primitives import CloseGripper, Move, MoveTo, Offset, OpenGripper, Pick, Plan, Pour, Put, Rotate, Swap
from famhri_rt.dsl.targets import PixelTarget, TableTarget


def one_step(text: str):  # type: ignore[no-untyped-def]
    r = parse(text)
    assert r.ok, r.diagnostics
    assert r.plan is not None and len(r.plan.steps) == 1
    return r.plan.steps[0]


PX = PixelTarget(pixel=(622.0, 296.0))
PX2 = PixelTarget(pixel=(687.0, 394.0))

#: (typed step, canonical step JSON, paper-shape step JSONs)
PRIMITIVES = [
    (OpenGripper(), {"action": "open_gripper"}, [{"OpenGripper": []}, {"open_gripper": {}}, "OpenGripper", {"OpenGripper": None}]),
    (CloseGripper(), {"action": "close_gripper"}, [{"CloseGripper": []}, {"closeGripper": [[]]}, "close gripper"]),
    (Pick(target=PX), {"action": "pick", "target": {"pixel": [622, 296]}}, [{"pick": [[622, 296]]}, {"Pick": [622, 296]}, {"PICK": [["apple", [622, 296]]]}, ["pick", [[622, 296]]]]),
    (Pick(target="cup_1"), {"action": "pick", "target": "cup_1"}, [{"Pick": "cup_1"}, {"Pick": [["cup_1"]]}, {"Pick": {"id": "cup_1"}}]),
    (Put(target=PX), {"action": "put", "target": {"pixel": [622, 296]}}, [{"Put": [[622, 296]]}, {"put": {"pixel": [[622, 296]]}}]),
    (Put(target=TableTarget(table=(0.5, 0.1))), {"action": "put", "target": {"table": [0.5, 0.1]}}, [{"Put": {"table": [0.5, 0.1]}}, {"Put": [{"Table": [[0.5, 0.1]]}]}]),
    (Pour(target=PX), {"action": "pour", "target": {"pixel": [622, 296]}}, [{"Pour": [[622, 296]]}, {"pour": [[[622, 296]]]}]),
    (
        Swap(a=PX, b=PX2),
        {"action": "swap", "a": {"pixel": [622, 296]}, "b": {"pixel": [687, 394]}},
        [{"Swap": [[[622, 296]], [[687, 394]]]}, {"swap": [[622, 296], [687, 394]]}, {"Swap": [[[[622, 296]], [[687, 394]]]]}, {"Swap": {"a": [622, 296], "b": [[687, 394]]}}],
    ),
    (Swap(a="cup_1", b="cup_2"), {"action": "swap", "a": "cup_1", "b": "cup_2"}, [{"Swap": ["cup_1", "cup_2"]}, {"Swap": [["cup_1"], ["cup_2"]]}]),
    (MoveTo(target=PX), {"action": "move_to", "target": {"pixel": [622, 296]}}, [{"MoveTo": [[622, 296]]}, {"move to": [[622, 296]]}, {"Move_To": [622, 296]}]),
    (
        Move(offset=Offset(up=0.1, right=0.2, forward=0.3)),
        {"action": "move", "offset": {"up": 0.1, "right": 0.2, "forward": 0.3}},
        [{"MoveXYZ": [[0.1, 0.2, 0.3]]}, {"movexyz": [0.1, 0.2, 0.3]}, {"MoveXYZ": {"x": 0.1, "y": 0.2, "z": 0.3}}, {"action": "MoveXYZ", "offset": [[0.1, 0.2, 0.3]]}],
    ),
    (Move(offset=Offset(up=0.1)), {"action": "move", "offset": {"up": 0.1}}, [{"MoveX": [[0.1]]}, {"Move X": 0.1}, {"MoveXYZ": [[0.1, 0, 0]]}]),
    (Move(offset=Offset(right=-0.05)), {"action": "move", "offset": {"right": -0.05}}, [{"MoveY": [[-0.05]]}, {"move_y": [-0.05]}]),
    (Move(offset=Offset(forward=0.2)), {"action": "move", "offset": {"forward": 0.2, "up": 0, "right": 0}}, [{"MoveZ": [[0.2]]}, {"MOVEZ": 0.2}]),
    (Rotate(degrees=90), {"action": "rotate", "degrees": 90}, [{"rotate": [[90]]}, {"Rotate": [90]}, {"Rotate": 90}, {"rotate": [[90.0]]}]),
    (Rotate(degrees=-45), {"action": "rotate", "degrees": -45}, [{"Rotate": [[-45]]}]),
]


@pytest.mark.parametrize(("typed", "canonical", "paper"), PRIMITIVES, ids=lambda x: x.action if hasattr(x, "action") else "")
def test_every_primitive_reads_the_same_in_canonical_and_paper_shapes(typed, canonical, paper) -> None:  # type: ignore[no-untyped-def]
    assert one_step(json.dumps({"steps": [canonical]})) == typed
    for loose in paper:
        assert one_step(json.dumps([loose])) == typed, loose
        assert one_step(json.dumps({"plan": [loose]})) == typed, loose


def test_every_action_has_a_primitive_row() -> None:
    from famhri_rt.dsl.primitives import STEP_MODELS

    assert {t.action for t, _, _ in PRIMITIVES} == set(STEP_MODELS)


@pytest.mark.parametrize("name", ["OpenGripper", "open_gripper", "open gripper", "OPEN-GRIPPER", "Open Gripper", "openGripper", " open_Gripper "])
def test_names_in_any_case_or_spacing(name: str) -> None:
    assert one_step(json.dumps([{name: []}])) == OpenGripper()
    assert one_step(json.dumps({"steps": [{"action": name}]})) == OpenGripper()
    assert one_step(json.dumps({"steps": [{"Action": name}]})) == OpenGripper()


def test_paper_movexyz_converts_to_base_axes() -> None:
    """MoveXYZ [x, y, z] is x up, y right, z forward; in the base frame: dx = forward, dy = -right, dz = up."""
    step = one_step('[{"MoveXYZ": [[0.1, 0.2, 0.3]]}]')
    assert isinstance(step, Move)
    assert step.offset.base_vector() == pytest.approx((0.3, -0.2, 0.1))
    for axis, base in (("X", (0.0, 0.0, 0.07)), ("Y", (0.0, -0.07, 0.0)), ("Z", (0.07, 0.0, 0.0))):
        s = one_step(json.dumps([{f"Move{axis}": [[0.07]]}]))
        assert isinstance(s, Move) and s.offset.base_vector() == pytest.approx(base)


@pytest.mark.parametrize("root", ["steps", "plan", "actions", "Steps", "PLAN"])
def test_root_objects(root: str) -> None:
    r = parse(json.dumps({root: [{"OpenGripper": []}, {"Rotate": [[10]]}]}))
    assert r.ok and r.plan == Plan(steps=[OpenGripper(), Rotate(degrees=10)])
    assert r.sources[1].pointer == f"/{root}/1"


def test_bare_list_pointers_point_into_the_list() -> None:
    r = parse('[{"OpenGripper": []}, {"Pick": [[622, 296]]}]')
    assert [s.pointer for s in r.sources] == ["/0", "/1"]
    assert r.sources[1].of("target") == "/1/Pick"


def test_parse_value_takes_decoded_json() -> None:
    r = parse_value([{"OpenGripper": []}, {"pick": "cup_1"}, "CloseGripper"])
    assert r.ok and r.plan is not None
    assert r.plan.steps == [OpenGripper(), Pick(target="cup_1"), CloseGripper()]


PROSE = """Sure! The user wants the apple put here on the table. Here is the plan:
{"plan": [{"OpenGripper": []}, {"Pick": [[622, 296]]}, {"CloseGripper": []}]}
Let me know if anything should change (see step [1])."""

FENCE = """Here is the plan:

```json
[{"OpenGripper": []},
 {"Pick": [[622, 296]]}]
```
Done."""


def test_json_inside_prose() -> None:
    r = parse(PROSE)
    assert r.ok and r.plan is not None and len(r.plan.steps) == 3


def test_json_inside_a_code_fence() -> None:
    r = parse(FENCE)
    assert r.ok and r.plan is not None and r.plan.steps[1] == Pick(target=PX)


def test_a_fence_without_a_language_tag_and_a_non_json_fence() -> None:
    assert parse("```\n[{\"OpenGripper\": []}]\n```").ok
    r = parse('Run this:\n```bash\nls -l\n```\nplan: {"steps": [{"action": "rotate", "degrees": 5}]}')
    assert r.ok and r.plan == Plan(steps=[Rotate(degrees=5)])


TWO_FENCES = '```json\n[{"OpenGripper": []}]\n```\nor\n```json\n[{"CloseGripper": []}]\n```'
TWO_IN_ONE_FENCE = '```json\n[{"OpenGripper": []}]\n[{"CloseGripper": []}]\n```'
TWO_IN_PROSE = 'First {"steps": [{"action": "open_gripper"}]} or else {"steps": [{"action": "close_gripper"}]}.'
TRAILING_SECOND = '[{"OpenGripper": []}]\nalternatively: [{"CloseGripper": []}]'


def _line_col(text: str, offset: int) -> tuple[int, int]:
    before = text[:offset]
    return before.count("\n") + 1, offset - (before.rfind("\n") + 1) + 1


@pytest.mark.parametrize(
    ("text", "second"),
    [(TWO_FENCES, '[{"CloseGripper"'), (TWO_IN_ONE_FENCE, '[{"CloseGripper"'), (TWO_IN_PROSE, '{"steps": [{"action": "close'), (TRAILING_SECOND, '[{"CloseGripper"')],
)
def test_two_payloads_are_an_error_at_the_second(text: str, second: str) -> None:
    r = parse(text)
    assert not r.ok
    (d,) = r.diagnostics
    assert (d.code, d.step) == ("FAM003", None)
    assert (d.line, d.column) == _line_col(text, text.index(second))


def test_syntax_error_is_located() -> None:
    text = '{"steps": [\n  {"action": "open_gripper"},\n  {"action": "pick" "target": "cup_1"}\n]}'
    (d,) = parse(text).diagnostics
    assert d.code == "FAM001" and (d.line, d.column) == (3, 21)


def test_syntax_error_inside_a_fence_is_located_in_the_text() -> None:
    text = 'plan:\n```json\n[{"OpenGripper": []},\n {"Pick": [[1, 2]]]\n```'
    (d,) = parse(text).diagnostics
    assert d.code == "FAM001" and (d.line, d.column) == (4, 19)  # the third "]"


def test_unreadable_step_stops_the_plan_but_not_the_reading() -> None:
    r = parse('[{"OpenGripper": []}, {"Jump": []}, {"Pick": []}, {"Rotate": [[10]]}]')
    assert r.plan is None
    assert [(d.code, d.step) for d in r.diagnostics] == [("FAM006", 1), ("FAM007", 2)]
    assert r.readable_prefix == Plan(steps=[OpenGripper()])


def test_wrong_types_are_not_numbers() -> None:
    """``true`` and ``"90"`` are not numbers (pydantic would coerce them)."""
    for bad in ('{"steps": [{"action": "rotate", "degrees": true}]}', '{"steps": [{"action": "rotate", "degrees": "90"}]}',
                '{"steps": [{"action": "move", "offset": {"up": false}}]}', '{"steps": [{"action": "pick", "target": {"pixel": [true, 5]}}]}',
                '[{"Rotate": [[true]]}]', '[{"MoveXYZ": [["0.1", 0, 0]]}]'):
        r = parse(bad)
        assert not r.ok and [d.code for d in r.diagnostics] == ["FAM008"], (bad, r.diagnostics)


def test_unknown_action_suggests_the_closest() -> None:
    (d,) = parse('{"steps": [{"action": "pik", "target": "cup_1"}]}').diagnostics
    assert d.code == "FAM006" and d.pointer == "/steps/0/action" and d.hint is not None and "pick" in d.hint


CASES = [
    RuleCase("FAM001", "unclosed", '{"steps": [{"action": "open_gripper"}', '{"steps": [{"action": "open_gripper"}]}', None),
    RuleCase("FAM001", "trailing-comma", '[{"OpenGripper": []},]', '[{"OpenGripper": []}]', None),
    RuleCase("FAM002", "prose-only", "I am sorry, I cannot see the apple.", 'I see it: [{"OpenGripper": []}]', None),
    RuleCase("FAM002", "empty", "   \n", "[]", None),
    RuleCase("FAM003", "two-fences", TWO_FENCES, FENCE, None),
    RuleCase("FAM004", "not-a-plan", '{"robot": "panda"}', '{"steps": [{"action": "open_gripper"}]}', None),
    RuleCase("FAM004", "steps-not-a-list", '{"steps": {"action": "open_gripper"}}', '{"steps": [{"action": "open_gripper"}]}', None),
    RuleCase("FAM005", "number-step", "[5]", "[[\"OpenGripper\"]]", 0),
    RuleCase("FAM005", "two-actions", '[{"pick": "cup_1", "put": "plate_1"}]', '[{"OpenGripper": []}, {"pick": "cup_1", "comment": "the red cup"}, {"CloseGripper": []}]', 0),
    RuleCase("FAM005", "action-not-a-string", '{"steps": [{"action": 3}]}', '{"steps": [{"action": "rotate", "degrees": 3}]}', 0),
    RuleCase("FAM005", "empty-step", "[{}]", '[{"OpenGripper": {}}]', 0),
    RuleCase("FAM006", "unknown-action", '[{"OpenGripper": []}, {"Jump": [[1]]}]', '[{"OpenGripper": []}, {"MoveZ": [[0.1]]}]', 1),
    RuleCase("FAM007", "canonical-missing-target", '{"steps": [{"action": "pick"}]}', '{"steps": [{"action": "open_gripper"}, {"action": "pick", "target": "cup_1"}, {"action": "close_gripper"}]}', 0),
    RuleCase("FAM007", "paper-empty-args", '[{"Put": []}]', '[{"MoveTo": [[640, 360]]}]', 0),
    RuleCase("FAM007", "bare-name-with-args", '["Pick"]', '["OpenGripper"]', 0),
    RuleCase("FAM007", "swap-missing-b", '{"steps": [{"action": "swap", "a": "cup_1"}]}', '{"steps": [{"action": "open_gripper"}, {"action": "swap", "a": "cup_1", "b": "cup_2"}]}', 0),
    RuleCase("FAM007", "move-missing-offset", '{"steps": [{"action": "move"}]}', '{"steps": [{"action": "move", "offset": {"up": 0.1}}]}', 0),
    RuleCase("FAM008", "target-number", '{"steps": [{"action": "move_to", "target": 5}]}', '{"steps": [{"action": "move_to", "target": "cup_2"}]}', 0),
    RuleCase("FAM008", "pixel-three-numbers", '[{"MoveTo": [[640, 360, 0]]}]', '[{"MoveTo": [[640, 360]]}]', 0),
    RuleCase("FAM008", "rotate-text", '[{"Rotate": "ninety"}]', '[{"Rotate": 90}]', 0),
    RuleCase("FAM008", "offset-list", '{"steps": [{"action": "move", "offset": [0.1, 0, 0]}]}', '{"steps": [{"action": "move", "offset": {"up": 0.1}}]}', 0),
    RuleCase("FAM008", "offset-unknown-axis", '{"steps": [{"action": "move", "offset": {"down": 0.1}}]}', '{"steps": [{"action": "move", "offset": {"up": -0.1}}]}', 0),
    RuleCase("FAM009", "unknown-field", '{"steps": [{"action": "open_gripper", "speed": 1}]}', '{"steps": [{"action": "open_gripper"}]}', 0),
    RuleCase("FAM009", "unknown-top-level", '{"steps": [{"action": "open_gripper"}], "why": "x"}', '{"steps": [{"action": "open_gripper"}]}', None),
    RuleCase("FAM009", "gripper-with-args", '[{"OpenGripper": [[1]]}]', '[{"OpenGripper": []}]', 0),
    RuleCase("FAM010", "empty-list", "[]", "[\"OpenGripper\"]", None),
    RuleCase("FAM010", "empty-steps", '{"steps": []}', '{"steps": [{"action": "open_gripper"}]}', None),
]


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.id)
def test_rule(case: RuleCase) -> None:
    check_rule_case(case)


def test_document_diagnostics_have_no_step() -> None:
    for text in ("nothing here", "[", '{"robot": 1}', TWO_FENCES):
        for d in parse(text).diagnostics:
            assert d.step is None and d.line is not None and d.column is not None


def test_parse_never_returns_half_a_plan() -> None:
    r = parse(json.dumps([OPEN, {"action": "pick"}, OPEN]))
    assert r.plan is None and not r.ok


@pytest.mark.parametrize(
    ("text", "code", "pointer"),
    [
        ('[{"Swap": {}}]', "FAM007", "/0/Swap"),
        ('[{"Swap": {"a": "cup_1"}}]', "FAM007", "/0/Swap"),
        ('[{"Swap": [[622, 296]]}]', "FAM008", "/0/Swap"),  # one pixel is not two targets
        ('[{"Swap": [622, 296]}]', "FAM008", "/0/Swap"),
        ('[{"Swap": ["cup_1", 5]}]', "FAM008", "/0/Swap/1"),
    ],
)
def test_swap_needs_two_targets(text: str, code: str, pointer: str) -> None:
    r = parse(text)
    assert [(d.code, d.pointer) for d in r.diagnostics] == [(code, pointer)]
    resolve_pointer(json.loads(text), pointer)  # the pointer is into the document as written
