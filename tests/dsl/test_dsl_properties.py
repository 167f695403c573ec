"""Property-based tests: the parser, the verifier and the linter never raise, whatever they are fed.

Random JSON values, random text and randomly mutated valid plans (steps
deleted, duplicated, swapped; fields set to NaN, infinities, huge numbers,
wrong types) go to ``parse``/``parse_value``/``analyse`` and to the CLI entry
``famhri_rt.dsl.lint.main``. Every answer is a list of well-formed, located
diagnostics and, from the CLI, an exit code: 0 without errors, 1 with errors
(an unreadable plan is one).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
from pathlib import Path
from typing import Any

import pytest
from dsl_cases import Obj, all_plans, doc, make_scene, resolve_pointer, scene_dict, scene_named
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.codes import CODES
from famhri_rt.dsl.lint import main
from famhri_rt.dsl.parse import parse, parse_value

SCENES = {name: scene_named(name) for name in ("s3", "none", "s3_no_camera", "s3_open", "s3_closed", "s3_holding_apple", "fruit_on_plate", "far_cup", "low_ceiling")}
PLANS = all_plans(SCENES["s3"])
FAST = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])

KEYS = st.sampled_from(
    ["steps", "plan", "action", "target", "pixel", "table", "a", "b", "offset", "up", "right", "forward", "degrees", "id",
     "pick", "Put", "pour", "Swap", "MoveXYZ", "MoveZ", "move_to", "OpenGripper", "close gripper", "rotate", "Rotate", "comment"]
) | st.text(max_size=6)
NASTY_NUMBERS = st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 10**400, -(10**400), 0, -0.0, 181, 1e-320, 2**63])
SCALARS = (
    st.none() | st.booleans() | st.integers(min_value=-(10**30), max_value=10**30) | st.floats() | NASTY_NUMBERS
    | st.text(max_size=8) | st.sampled_from(["cup_1", "apple_1", "plate_1", "OpenGripper", "pick", "mug_2", ""])
)
JSON = st.recursive(SCALARS, lambda kids: st.lists(kids, max_size=4) | st.dictionaries(KEYS, kids, max_size=4), max_leaves=25)


def _dumps(value: Any, indent: int | None) -> str:
    return json.dumps(value, indent=indent, allow_nan=True)


def check_diagnostics(diags: list[Any], document: Any | None = None, n_steps: int | None = None) -> None:
    """Every diagnostic is well formed: a known code with its fixed severity, located, pointing into the document."""
    for d in diags:
        assert d.code in CODES and d.severity is CODES[d.code].severity
        assert isinstance(d.message, str) and d.message
        assert d.line is not None and d.line >= 1 and d.column is not None and d.column >= 1
        assert d.pointer == "" or d.pointer.startswith("/")
        if d.step is not None:
            assert d.step >= 0 and (n_steps is None or d.step < n_steps)
        if document is not None and d.code not in ("FAM001", "FAM002", "FAM003"):
            resolve_pointer(document, d.pointer)


def _n_steps(value: Any) -> int | None:
    if isinstance(value, list):
        return len(value)
    if isinstance(value, dict):
        for k, v in value.items():
            if k.lower() in ("steps", "plan", "actions") and isinstance(v, list):
                return len(v)
    return None


@FAST
@given(value=JSON, indent=st.sampled_from([None, 0, 2]), scene=st.sampled_from(sorted(SCENES)))
def test_random_json_values(value: Any, indent: int | None, scene: str) -> None:
    r = parse_value(value)
    assert (r.plan is None) == any(d.is_error for d in r.diagnostics)
    text = _dumps(value, indent)
    a = analyse(text, SCENES[scene])
    assert a.ok == (a.plan is not None and not any(d.is_error for d in a.diagnostics))
    check_diagnostics(a.diagnostics, json.loads(text) if text.lstrip()[:1] in ("{", "[") else None, _n_steps(value))
    if isinstance(value, (dict, list)):  # a bare scalar is "no payload" in text
        assert {d.code for d in r.diagnostics} <= {d.code for d in a.diagnostics}


PLANISH = st.sampled_from(['{"steps": [', "]}", "[", "]", "{", "}", '"action"', ":", ",", '"pick"', '"OpenGripper"', "[[622, 296]]", "```json\n", "```", "\n", " ", "NaN", "1e999", '"cup_1"', '{"Pick": [[1, 2]]}', "Sure, here it is: "])


@FAST
@given(text=st.text(max_size=200) | st.lists(PLANISH, max_size=20).map("".join), scene=st.sampled_from(sorted(SCENES)))
def test_random_text(text: str, scene: str) -> None:
    r = parse(text)
    assert (r.plan is None) == any(d.is_error for d in r.diagnostics)
    a = analyse(text, SCENES[scene])
    check_diagnostics(a.diagnostics)
    for d in a.diagnostics:  # a location inside the text (or just past its end)
        assert d.line <= text.count("\n") + 1


FIELDS = ["action", "target", "a", "b", "offset", "degrees"]
BAD_VALUES = JSON | NASTY_NUMBERS | st.builds(lambda x, y: {"pixel": [x, y]}, NASTY_NUMBERS, NASTY_NUMBERS) | st.builds(lambda x: {"up": x}, NASTY_NUMBERS)


@st.composite
def mutated_plans(draw: st.DrawFn) -> list[Any]:
    steps: list[Any] = json.loads(json.dumps(draw(st.sampled_from(PLANS)).steps))
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["delete", "duplicate", "swap", "set", "drop_field", "rename_action", "raw"]))
        if not steps:
            steps.append(draw(JSON))
            continue
        k = draw(st.integers(0, len(steps) - 1))
        if op == "delete":
            del steps[k]
        elif op == "duplicate":
            steps.insert(k, json.loads(json.dumps(steps[k])))
        elif op == "swap":
            j = draw(st.integers(0, len(steps) - 1))
            steps[k], steps[j] = steps[j], steps[k]
        elif op == "set" and isinstance(steps[k], dict):
            steps[k][draw(st.sampled_from(FIELDS))] = draw(BAD_VALUES)
        elif op == "drop_field" and isinstance(steps[k], dict) and len(steps[k]) > 1:
            steps[k].pop(draw(st.sampled_from(sorted(steps[k]))))
        elif op == "rename_action" and isinstance(steps[k], dict):
            steps[k]["action"] = draw(st.sampled_from(["Pick", "PUT", "move to", "MoveXYZ", "MoveX", "jump", "", "open-gripper", "Rotate"]))
        elif op == "raw":
            steps[k] = draw(BAD_VALUES)
    return steps


@FAST
@given(steps=mutated_plans(), shape=st.sampled_from(["steps", "list"]), scene=st.sampled_from(sorted(SCENES)))
def test_mutated_valid_plans(steps: list[Any], shape: str, scene: str) -> None:
    try:
        text = doc(steps, shape) if shape == "steps" else _dumps(steps, 1)
    except (KeyError, TypeError):  # a step the paper-shape writer cannot express: write it canonically
        text = doc(steps, "steps")
    a = analyse(text, SCENES[scene])
    document = json.loads(text)
    check_diagnostics(a.diagnostics, document, len(steps))
    again = analyse(text, SCENES[scene])
    assert again.diagnostics == a.diagnostics  # deterministic


IDS = ["cup_1", "cup_2", "apple_1", "banana_1", "plate_1", "plate_2"]


@st.composite
def random_scenes(draw: st.DrawFn) -> Any:
    """Valid scenes of the pool's ids with random places, sizes, flags, stacking, camera, gripper and TCP."""
    ids = draw(st.lists(st.sampled_from(IDS), unique=True, max_size=6))
    objects: list[Obj] = []
    for i in ids:
        on = draw(st.sampled_from([None] + [o.id for o in objects]))
        size = tuple(draw(st.floats(0.005, 0.3)) for _ in range(3))
        objects.append(
            Obj(i, i.split("_")[0], (draw(st.floats(0.0, 1.0)), draw(st.floats(-0.7, 0.7))), size,  # type: ignore[arg-type]
                draw(st.sampled_from(["box", "cylinder"])), draw(st.booleans()), draw(st.booleans()), draw(st.booleans()), on, draw(st.floats(-3.2, 3.2)))
        )
    held = draw(st.sampled_from([None] + ids))
    gripper = draw(st.sampled_from([None, {"state": "open"}, {"state": "closed"}] + ([{"state": "closed", "holding": held}] if held else [])))
    tcp = draw(st.none() | st.tuples(st.floats(-0.2, 1.2), st.floats(-0.8, 0.8), st.floats(-0.2, 1.0)).map(list))
    return make_scene(objects, camera=draw(st.booleans()), image_boxes=draw(st.booleans()), gripper=gripper, tcp=tcp, table_height=draw(st.sampled_from([0.0, 0.02, -0.01])))


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scene=random_scenes(), steps=mutated_plans(), margin=st.sampled_from([0.0, 0.05, 0.3]))
def test_random_scenes_and_mutated_plans(scene: Any, steps: list[Any], margin: float) -> None:
    from famhri_rt.dsl.verify import VerifyConfig

    text = doc(steps, "steps")
    a = analyse(text, scene, config=VerifyConfig(margin=margin))
    check_diagnostics(a.diagnostics, json.loads(text), len(steps))


# ---------------------------------------------------------------- the CLI


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("lint")
    scene = d / "scene.json"
    scene.write_text(json.dumps(scene_dict()), encoding="utf-8")
    return {"dir": d, "scene": scene}


def run_cli(args: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(args)
    return rc, out.getvalue(), err.getvalue()


REQUIRED = {"code", "severity", "message", "pointer", "step", "line", "column"}


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(
    text=st.text(max_size=120) | st.lists(PLANISH, max_size=16).map("".join) | mutated_plans().map(lambda s: _dumps(s, 1)) | JSON.map(lambda v: _dumps(v, None)),
    fmt=st.sampled_from(["text", "json", "sarif"]),
    with_scene=st.booleans(),
)
def test_cli_never_raises_and_answers_with_an_exit_code(files: dict[str, Path], text: str, fmt: str, with_scene: bool) -> None:
    plan = files["dir"] / "plan.txt"
    plan.write_text(text, encoding="utf-8")
    args = [str(plan), "--format", fmt] + (["--scene", str(files["scene"])] if with_scene else [])
    rc, out, err = run_cli(args)
    assert rc in (0, 1, 2)
    assert rc != 2, err  # a readable file and a valid scene: never a usage error
    expected = analyse(text, make_scene() if with_scene else None)
    assert rc == (0 if expected.ok else 1)
    if parse(text).plan is None:
        assert rc == 1  # an unreadable plan is an error
    assert ("no --scene" in err) is (not with_scene)
    if fmt == "json":
        rows = [json.loads(line) for line in out.splitlines()]
        assert all(REQUIRED <= set(r) for r in rows)
        assert (rc == 1) == any(r["severity"] == "error" for r in rows)
    elif fmt == "sarif":
        log = json.loads(out)
        assert log["version"] == "2.1.0"
        assert (rc == 1) == any(r["level"] == "error" for r in log["runs"][0]["results"])
    else:
        assert len(out.splitlines()) == len(expected.diagnostics)
