"""Property: ``fuse`` never raises and always answers a line with valid JSON, whatever comes in."""

from __future__ import annotations

import json

from hypothesis import given, settings
from hypothesis import strategies as st

from famhri_rt.commands.fuse import fuse_line
from famhri_rt.fusion import FusionParams, method_names

DECISIONS = {"select", "widen", "ask_each", "give_up", "error"}
numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**12, 10**12), st.none(), st.booleans(),
    st.floats(min_value=-2000, max_value=2000),
)
points = st.lists(st.one_of(st.lists(numbers, min_size=0, max_size=3), st.none(), st.text(max_size=3)), max_size=12)
objects = st.lists(
    st.fixed_dictionaries(
        {"id": st.one_of(st.text(max_size=4), st.integers(), st.none()),
         "box": st.one_of(st.lists(numbers, min_size=3, max_size=5), st.none())},
        optional={"mask": st.one_of(points, st.none())},
    ),
    max_size=4,
)
cases = st.fixed_dictionaries(
    {"gaze": points, "objects": objects},
    optional={"px_per_cm": numbers, "widened": st.one_of(st.booleans(), numbers), "rejected": st.lists(st.text())},
)
json_values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(), st.floats(), st.text(max_size=5)),
    lambda inner: st.one_of(st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=6), inner, max_size=4)),
    max_leaves=20,
)


def check(out: dict, line_no: int) -> None:
    assert out["line"] == line_no and out["decision"] in DECISIONS and "id" in out
    json.dumps(out, allow_nan=False)


@settings(max_examples=150, deadline=None)
@given(case=cases, method=st.sampled_from(method_names()))
def test_random_cases_never_raise(case: dict, method: str) -> None:
    check(fuse_line(json.dumps(case), 3, method, FusionParams()), 3)


@settings(max_examples=100, deadline=None)
@given(value=json_values)
def test_random_json_never_raises(value) -> None:
    check(fuse_line(json.dumps(value), 1, "full", FusionParams()), 1)


@settings(max_examples=100, deadline=None)
@given(text=st.text(max_size=60))
def test_random_text_never_raises(text: str) -> None:
    check(fuse_line(text, 7, "full", FusionParams()), 7)


@settings(max_examples=60, deadline=None)
@given(gaze=st.lists(st.tuples(st.floats(0, 1400), st.floats(0, 1400)), max_size=40),
       boxes=st.lists(st.tuples(st.floats(0, 1300), st.floats(0, 1300), st.floats(1, 100), st.floats(1, 100)),
                      min_size=1, max_size=5))
def test_valid_cases_always_decide(gaze, boxes) -> None:
    objs = [{"id": f"o{i}", "box": [x, y, x + w, y + h]} for i, (x, y, w, h) in enumerate(boxes)]
    out = fuse_line(json.dumps({"gaze": [list(g) for g in gaze], "objects": objs}), 1, "full", FusionParams())
    assert out["decision"] in {"select", "widen"}
    if out["decision"] == "select":
        assert out["id"] in {o["id"] for o in objs}
