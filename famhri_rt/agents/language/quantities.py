"""Distances and angles spoken in words or digits: "ten centimetres", "5 cm", "half a metre", "ninety degrees".

:func:`find_quantities` scans folded tokens for a number followed by a unit
and returns each :class:`Quantity` in SI units (metres, degrees) with the token
span it covers. Numbers: digits (``5``, ``0.1``, ``7,5``), digits glued to a
unit (``10cm``, ``90°``), number words up to the hundreds (``twenty five``,
``forty-five``, ``a hundred``, ``seven point five``), ``a``/``an`` for one, ``half``/``quarter``
(``half a metre``, ``a quarter turn`` = 90 degrees, ``half a turn`` = 180).
A number with no unit is no quantity. Never raises.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Literal

_UNITS: dict[str, tuple[Literal["length", "angle"], float]] = {
    **{u: ("length", 0.01) for u in ("cm", "cms", "centimetre", "centimetres", "centimeter", "centimeters")},
    **{u: ("length", 0.001) for u in ("mm", "millimetre", "millimetres", "millimeter", "millimeters")},
    **{u: ("length", 1.0) for u in ("m", "metre", "metres", "meter", "meters")},
    **{u: ("length", 0.0254) for u in ("inch", "inches")},
    **{u: ("angle", 1.0) for u in ("degree", "degrees", "deg", "degs", "°")},
    **{u: ("angle", 360.0) for u in ("turn", "turns", "revolution")},
}
_ONES = {"zero": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8,
         "nine": 9, "ten": 10, "eleven": 11, "twelve": 12, "thirteen": 13, "fourteen": 14, "fifteen": 15,
         "sixteen": 16, "seventeen": 17, "eighteen": 18, "nineteen": 19}
_TENS = {"twenty": 20, "thirty": 30, "forty": 40, "fifty": 50, "sixty": 60, "seventy": 70, "eighty": 80, "ninety": 90}
_FRACTIONS = {"half": 0.5, "quarter": 0.25}
_GLUED = re.compile(r"^(\d+(?:[.,]\d+)?)([a-z°]+)$")
_DIGITS = re.compile(r"^\d+(?:[.,]\d+)?$")


@dataclass(frozen=True)
class Quantity:
    """A spoken amount: ``kind`` length (``value`` m) or angle (degrees), over tokens ``[first, last]``."""

    kind: Literal["length", "angle"]
    value: float
    first: int
    last: int


def _split(tokens: list[str]) -> list[tuple[str, int]]:
    """Tokens with glued units and hyphenated numbers split, each with its source index."""
    out: list[tuple[str, int]] = []
    for i, t in enumerate(tokens):
        m = _GLUED.match(t)
        if m and m.group(2) in _UNITS:
            out += [(m.group(1), i), (m.group(2), i)]
        elif "-" in t and all(p in _ONES or p in _TENS for p in t.split("-") if p):
            out += [(p, i) for p in t.split("-") if p]
        else:
            out.append((t, i))
    return out


def _number(parts: list[tuple[str, int]], j: int) -> tuple[float, int] | None:
    """The number starting at ``parts[j]`` and the index after it."""
    t = parts[j][0]
    if _DIGITS.match(t):
        return float(t.replace(",", ".")), j + 1
    if t in ("a", "an") and j + 1 < len(parts) and parts[j + 1][0] in ("hundred", "quarter", "half"):
        return _number(parts, j + 1)
    if t in _FRACTIONS:
        k = j + 1
        if k < len(parts) and parts[k][0] in ("a", "an", "of"):
            k += 1
        return _FRACTIONS[t], k
    if t in ("a", "an", "one") and j + 1 < len(parts) and parts[j + 1][0] in _UNITS:
        return 1.0, j + 1
    total, k, seen = 0.0, j, False
    while k < len(parts):
        w = parts[k][0]
        if w in _TENS and (not seen or total % 100 == 0):
            total += _TENS[w]
        elif w in _ONES and (not seen or (total % 10 == 0 and total % 100 != 0) or total % 100 == 0):
            total += _ONES[w]
        elif w == "hundred":
            total = (total or 1) * 100
        elif w == "point" and seen and k + 1 < len(parts) and parts[k + 1][0] in _ONES:
            digits = ""
            k += 1
            while k < len(parts) and parts[k][0] in _ONES and _ONES[parts[k][0]] < 10:
                digits += str(_ONES[parts[k][0]])
                k += 1
            return total + float("0." + digits), k
        elif w == "and" and seen and k + 1 < len(parts) and (parts[k + 1][0] in _ONES or parts[k + 1][0] in _TENS):
            k += 1
            continue
        elif w == "and" and seen and k + 2 < len(parts) and parts[k + 1][0] in ("a", "an") and parts[k + 2][0] == "half":
            total += 0.5
            k += 3
            break
        else:
            break
        seen = True
        k += 1
    return (total, k) if seen else None


def find_quantities(tokens: list[str]) -> list[Quantity]:
    """Every number-and-unit in the folded ``tokens``, left to right."""
    parts = _split(tokens)
    out: list[Quantity] = []
    j = 0
    while j < len(parts):
        num = _number(parts, j)
        if num is None:
            j += 1
            continue
        value, k = num
        if k < len(parts) and parts[k][0] in _UNITS:
            kind, scale = _UNITS[parts[k][0]]
            out.append(Quantity(kind, value * scale, parts[j][1], parts[k][1]))
            j = k + 1
        else:
            j = max(k, j + 1)
    return out
