"""The plan's JSON Schema, for constrained decoding (e.g. OpenAI strict structured outputs).

Strict mode accepts a subset of JSON Schema: the root is an object (not a
union), every object lists all its properties as ``required`` and sets
``additionalProperties: false``, unions are ``anyOf`` (never ``oneOf``). This
schema therefore writes only the canonical shapes: ``{"steps": [...]}`` with
one object per step, the action a one-value ``enum``, targets an ``anyOf`` of
an id string, ``{"pixel": [u, v]}`` and ``{"table": [x, y]}``.
"""

from __future__ import annotations

from typing import Any

from .primitives import ARGUMENTS


def _obj(props: dict[str, Any], description: str | None = None) -> dict[str, Any]:
    out: dict[str, Any] = {"type": "object", "properties": props, "required": list(props), "additionalProperties": False}
    if description:
        out["description"] = description
    return out


def _pair(what: str) -> dict[str, Any]:
    return {"type": "array", "items": {"type": "number"}, "description": what}


_TARGET = {
    "anyOf": [
        {"type": "string", "description": "object id, e.g. cup_1"},
        _obj({"pixel": _pair("robot-camera pixel [u, v]")}),
        _obj({"table": _pair("table position [x, y] in metres, robot base frame")}),
    ]
}

_ARG_SCHEMAS: dict[str, dict[str, Any]] = {
    "target": {"$ref": "#/$defs/target"},
    "a": {"$ref": "#/$defs/target"},
    "b": {"$ref": "#/$defs/target"},
    "offset": _obj(
        {"up": {"type": "number"}, "right": {"type": "number"}, "forward": {"type": "number"}},
        "metres: up = +z, forward = +x, right = -y of the robot base",
    ),
    "degrees": {"type": "number", "description": "relative, + = counter-clockwise seen from above, at most 180 in size"},
}


def plan_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a canonical plan document."""
    steps = [_obj({"action": {"type": "string", "enum": [action]}, **{a: _ARG_SCHEMAS[a] for a in args}}) for action, args in ARGUMENTS.items()]
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "famhri-rt plan",
        **_obj({"steps": {"type": "array", "items": {"anyOf": steps}}}),
        "$defs": {"target": _TARGET},
    }
