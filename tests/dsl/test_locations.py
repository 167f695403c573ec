"""Locations: JSON Pointer -> 1-based line and column of the value as written.

Every diagnostic points into the document as written (``/steps/3/target``,
``/3/Pick`` for a bare list) and carries the line and column where that value
starts in the text, also when the JSON sits in prose or a code fence.
"""

from __future__ import annotations

import json
from typing import Any

from dsl_cases import resolve_pointer
from hypothesis import given, settings
from hypothesis import strategies as st

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.jsonpos import Locator, escape_token, join, line_column, value_offsets
from famhri_rt.dsl.parse import parse

_DECODER = json.JSONDecoder()


def where(text: str, needle: str, nth: int = 0) -> tuple[int, int]:
    """1-based (line, column) of the ``nth`` occurrence of ``needle``."""
    k = -1
    for _ in range(nth + 1):
        k = text.index(needle, k + 1)
    return text.count("\n", 0, k) + 1, k - (text.rfind("\n", 0, k) + 1) + 1


def test_line_column() -> None:
    text = "ab\ncd\n\tef"
    assert line_column(text, 0) == (1, 1)
    assert line_column(text, 4) == (2, 2)
    assert line_column(text, 7) == (3, 2)  # a tab is one column


def test_pointer_escaping() -> None:
    assert escape_token("a/b~c") == "a~1b~0c"
    assert join("/steps", 3, "target") == "/steps/3/target"
    assert join("", "x/y") == "/x~1y"


JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False, allow_infinity=False) | st.text(max_size=6),
    lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=5), kids, max_size=4),
    max_leaves=20,
)


def _pointers(value: Any, pointer: str = "") -> list[tuple[str, Any]]:
    out = [(pointer, value)]
    if isinstance(value, dict):
        for k, v in value.items():
            out += _pointers(v, join(pointer, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            out += _pointers(v, join(pointer, i))
    return out


@settings(max_examples=150, deadline=None)
@given(value=JSON, indent=st.sampled_from([None, 1, 4, "\t"]), ascii_only=st.booleans(), lead=st.sampled_from(["", "  ", "\n\n", "Plan:\n"]))
def test_every_pointer_finds_where_its_value_starts(value: Any, indent: Any, ascii_only: bool, lead: str) -> None:
    body = json.dumps(value, indent=indent, ensure_ascii=ascii_only)
    text = lead + body
    offsets = value_offsets(text, len(lead))
    expected = _pointers(value)
    assert set(offsets) == {p for p, _ in expected}
    for pointer, v in expected:
        decoded, _ = _DECODER.raw_decode(text, offsets[pointer])
        assert decoded == v, pointer
        assert resolve_pointer(value, pointer) == v


def test_locator_falls_back_to_the_nearest_written_ancestor() -> None:
    text = '{"steps": [\n  {"action": "pick"}\n]}'
    loc = Locator(text)
    assert loc.locate("/steps/0/target") == where(text, '{"action"')
    assert loc.locate("/steps/0/action") == where(text, '"pick"')
    assert loc.locate("") == (1, 1)


def test_diagnostics_inside_a_fence_are_located_in_the_whole_text() -> None:
    text = 'Here you go:\n\n```json\n[\n  {"OpenGripper": []},\n  {"Pikc": [[622, 296]]},\n  {"Rotate": [[400]]}\n]\n```\n'
    r = parse(text)
    got = {(d.code, d.pointer): (d.line, d.column) for d in r.diagnostics}
    assert got == {("FAM006", "/1/Pikc"): where(text, "[[622"), ("FAM305", "/2/Rotate"): where(text, "[[400")}


def test_diagnostics_inside_prose_are_located_in_the_whole_text() -> None:
    text = 'I will do this.\nPlan: {"plan": [{"OpenGripper": []},\n {"Rotate": [[270]]}]} Done.'
    (d,) = parse(text).diagnostics
    assert (d.code, d.pointer, d.step, (d.line, d.column)) == ("FAM305", "/plan/1/Rotate", 1, where(text, "[[270"))


def test_verifier_findings_are_located_like_parser_findings() -> None:
    text = '[\n  {"Pick": [[622, 296]]},\n  {"CloseGripper": []},\n  {"Put": "plate_1"},\n  {"OpenGripper": []}\n]'
    a = analyse(text)
    got = {(d.code, d.step): (d.pointer, d.line, d.column) for d in a.diagnostics}
    assert got[("FAM201", 0)] == ("/0", *where(text, '{"Pick"'))


def test_keys_that_need_escaping() -> None:
    text = '{"steps": [{"action": "open_gripper", "a/b~c": 1}]}'
    (d,) = parse(text).diagnostics
    assert d.code == "FAM009" and d.pointer == "/steps/0/a~1b~0c" and (d.line, d.column) == where(text, "1}")


def test_crlf_and_unicode_before_the_value() -> None:
    text = '{"steps": [\r\n  {"action": "rotate", "note": "\u00e9\u00e9", "degrees": 999}\r\n]}'
    ds = parse(text).diagnostics
    (d,) = [d for d in ds if d.code == "FAM305"]
    assert (d.line, d.column) == where(text, "999")


def test_whole_document_findings() -> None:
    text = '\n\n   {"robot": "panda"}'
    (d,) = parse(text).diagnostics
    assert (d.code, d.pointer, d.step, (d.line, d.column)) == ("FAM004", "", None, where(text, "{"))
