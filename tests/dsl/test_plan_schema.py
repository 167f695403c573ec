"""The exported plan JSON Schema: accepted by OpenAI strict structured outputs, and true to the parser.

Strict mode wants: no ``oneOf``; every object schema with
``additionalProperties: false`` and all its properties ``required``; a root
that is an object, not a union. Canonical plans validate against the schema
(jsonschema), and whatever the schema accepts the parser reads.
"""

from __future__ import annotations

import contextlib
import io
import json
from collections.abc import Iterator
from typing import Any

import jsonschema
import pytest
from dsl_cases import all_plans, make_scene
from hypothesis import given, settings
from hypothesis import strategies as st

from famhri_rt.dsl.lint import main
from famhri_rt.dsl.parse import parse_value
from famhri_rt.dsl.primitives import STEP_MODELS
from famhri_rt.dsl.schema import plan_schema


def exported() -> dict[str, Any]:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["--schema"]) == 0
    return json.loads(out.getvalue())


SCHEMA = exported()
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)


def subschemas(node: Any, path: str = "#") -> Iterator[tuple[str, Any]]:
    """Every (sub)schema and mapping in the document, with a path for messages."""
    yield path, node
    if isinstance(node, dict):
        for k, v in node.items():
            yield from subschemas(v, f"{path}/{k}")
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from subschemas(v, f"{path}/{i}")


def test_cli_prints_the_same_schema_as_the_api() -> None:
    assert SCHEMA == plan_schema()
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


def test_no_one_of_anywhere() -> None:
    assert [p for p, n in subschemas(SCHEMA) if isinstance(n, dict) and "oneOf" in n] == []


def test_every_object_is_closed_and_requires_all_its_properties() -> None:
    objects = [(p, n) for p, n in subschemas(SCHEMA) if isinstance(n, dict) and n.get("type") == "object"]
    assert len(objects) >= 1 + len(STEP_MODELS) + 3  # root, one per step, pixel, table, offset
    for path, node in objects:
        assert node.get("additionalProperties") is False, path
        assert isinstance(node.get("properties"), dict), path
        assert sorted(node["required"]) == sorted(node["properties"]), path
    # and nothing declares properties without being an object schema
    with_properties = [p for p, n in subschemas(SCHEMA) if isinstance(n, dict) and isinstance(n.get("properties"), dict)]
    assert sorted(with_properties) == sorted(p for p, _ in objects)


def test_the_root_is_an_object_not_a_union() -> None:
    assert SCHEMA["type"] == "object"
    assert not {"anyOf", "oneOf", "allOf", "$ref"} & set(SCHEMA)
    assert SCHEMA["required"] == ["steps"]


def test_one_step_schema_per_action() -> None:
    steps = SCHEMA["properties"]["steps"]["items"]["anyOf"]
    actions = [s["properties"]["action"]["enum"] for s in steps]
    assert sorted(a for (a,) in actions) == sorted(STEP_MODELS)


SCENE = make_scene()


@pytest.mark.parametrize("case", all_plans(SCENE), ids=lambda c: c.name)
def test_canonical_plans_validate(case) -> None:  # type: ignore[no-untyped-def]
    document = {"steps": case.steps}
    VALIDATOR.validate(document)
    assert parse_value(document).ok


@pytest.mark.parametrize(
    "document",
    [
        {"plan": [{"action": "open_gripper"}]},  # only the canonical root
        {"steps": [{"action": "pick"}]},  # target is required
        {"steps": [{"action": "pick", "target": "cup_1", "speed": 1}]},  # closed objects
        {"steps": [{"action": "move", "offset": {"up": 0.1}}]},  # strict: every component written
        {"steps": [{"action": "jump"}]},
        {"steps": [{"pick": [[600, 300]]}]},  # the paper's loose shapes are read, not emitted
        {"steps": [{"action": "rotate", "degrees": "90"}]},
        {"steps": [{"action": "put", "target": {"pixel": [1, 2], "table": [0.5, 0.0]}}]},
    ],
)
def test_non_canonical_documents_do_not_validate(document: dict[str, Any]) -> None:
    assert not VALIDATOR.is_valid(document)


NUM = st.floats(min_value=-1.0, max_value=1.0)
TARGET = st.sampled_from(["cup_1", "plate_2", "apple_1"]) | st.builds(lambda u, v: {"pixel": [u, v]}, st.integers(0, 1280), st.integers(0, 720)) | st.builds(lambda x, y: {"table": [x, y]}, NUM, NUM)
STEP = st.one_of(
    st.just({"action": "open_gripper"}),
    st.just({"action": "close_gripper"}),
    *[st.builds(lambda t, a=a: {"action": a, "target": t}, TARGET) for a in ("pick", "put", "pour", "move_to")],
    st.builds(lambda a, b: {"action": "swap", "a": a, "b": b}, TARGET, TARGET),
    st.builds(lambda u, r, f: {"action": "move", "offset": {"up": u, "right": r, "forward": f}}, NUM, NUM, NUM),
    st.builds(lambda d: {"action": "rotate", "degrees": d}, st.floats(-180, 180)),
)


@settings(max_examples=80, deadline=None)
@given(steps=st.lists(STEP, min_size=1, max_size=8))
def test_what_the_schema_accepts_the_parser_reads(steps: list[dict[str, Any]]) -> None:
    document = {"steps": steps}
    VALIDATOR.validate(document)
    r = parse_value(document)
    assert r.ok, r.diagnostics
    assert r.plan is not None and [s.action for s in r.plan.steps] == [s["action"] for s in steps]
