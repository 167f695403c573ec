"""Spoken distances and angles, in words and digits, to metres and degrees."""

from __future__ import annotations

import pytest

from famhri_rt.agents.language.quantities import find_quantities


@pytest.mark.parametrize("text,kind,value", [
    ("ten centimetres", "length", 0.10), ("5 cm", "length", 0.05), ("half a metre", "length", 0.5),
    ("twenty five centimeters", "length", 0.25), ("twenty millimetres", "length", 0.02), ("0.1 m", "length", 0.1),
    ("10cm", "length", 0.10), ("7,5 cm", "length", 0.075), ("seven point five cm", "length", 0.075),
    ("a hundred mm", "length", 0.1), ("one and a half centimetres", "length", 0.015), ("an inch", "length", 0.0254),
    ("ninety degrees", "angle", 90.0), ("forty-five degrees", "angle", 45.0), ("90°", "angle", 90.0),
    ("a quarter turn", "angle", 90.0), ("half a turn", "angle", 180.0), ("one hundred and twenty degrees", "angle", 120.0),
])
def test_one_quantity(text, kind, value):
    (q,) = find_quantities(text.split())
    assert q.kind == kind and q.value == pytest.approx(value)


def test_spans_and_several_in_one_command():
    qs = find_quantities("lift it up ten centimetres then turn it ninety degrees".split())
    assert [(q.kind, q.first, q.last) for q in qs] == [("length", 3, 4), ("angle", 8, 9)]


@pytest.mark.parametrize("text", ["put the two cups on the plate", "pick one up", "a bit higher", "ten"])
def test_numbers_without_a_unit_are_no_quantity(text):
    assert find_quantities(text.split()) == []
