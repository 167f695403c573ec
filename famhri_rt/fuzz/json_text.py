"""Random JSON text, including what a strict encoder never writes.

Values are built as Python data and written by :func:`dump`, our own encoder,
so that the text can hold what :func:`json.dumps` refuses or never makes:
integers of thousands of digits, ``NaN`` and ``Infinity`` (Python's decoder
accepts them), lone surrogate escapes (``"\\ud800"``), and documents nested
thousands of levels deep (:func:`deep`, written without recursion).

Every generator takes a :class:`random.Random` and nothing else global, so a
seed fixes the text.
"""

from __future__ import annotations

import random
from typing import Any

#: Numbers as text: the edges of float and int parsing.
NUMBER_TOKENS: tuple[str, ...] = (
    "0", "-0", "1", "-1", "0.5", "1e308", "-1e308", "1e309", "-1e999", "1e-400", "2.5e-324",
    "9007199254740993", "18446744073709551616", "-9223372036854775809", "NaN", "Infinity", "-Infinity",
    "1E+2", "123456789012345678901234567890", "0.1e1", "1e0001",
)
#: Strings that trip text handling: control, format and combining characters, escapes, surrogates.
STRING_TOKENS: tuple[str, ...] = (
    "", " ", "cup_1", "fruit_1", "plate_1", "\\u0000", "\\ud800", "\\udfff", "\\ud83d\\ude00", "\\n", "\\t", "\\\\",
    "\\\"", "\u202e", "\u00e9", "\u0130", "\ufeff", "\U0001f600", "e\u0301", "/", "~0~1", "..", "%s%n", "{}", "[]",
)


class Raw(str):
    """Text written into the document as is (a number token such as ``NaN`` or a 5,000-digit integer)."""


def huge_integer(rng: random.Random) -> Raw:
    """An integer of 20 to 6,000 digits (beyond float range, and beyond Python's default 4,300-digit int parsing)."""
    n = rng.choice((20, 309, 400, 4300, 4301, rng.randint(20, 6000)))
    return Raw(("-" if rng.random() < 0.3 else "") + "9" * n)


def number(rng: random.Random) -> Any:
    """A number: a plain int or float, or an edge token."""
    r = rng.random()
    if r < 0.3:
        return rng.randint(-5, 1500)
    if r < 0.55:
        return rng.uniform(-2.0, 2.0) * rng.choice((1.0, 10.0, 1000.0, 1e-6))
    if r < 0.9:
        return Raw(rng.choice(NUMBER_TOKENS))
    return huge_integer(rng)


def string(rng: random.Random, vocabulary: tuple[str, ...] = ()) -> Any:
    """A string: a word of ``vocabulary``, an odd token, random characters, or a very long run."""
    r = rng.random()
    if vocabulary and r < 0.45:
        word = rng.choice(vocabulary)
        return word.upper() if rng.random() < 0.1 else word
    if r < 0.7:
        return Raw('"' + rng.choice(STRING_TOKENS) + '"')
    if r < 0.97:
        return "".join(chr(rng.choice((rng.randint(32, 126), rng.randint(0x80, 0x2FFF), rng.randint(0x10000, 0x1FFFF))))
                       for _ in range(rng.randint(0, 12)))
    return rng.choice("xA\u00e9 ,\"") * rng.choice((1000, 65536, rng.randint(1, 300_000)))


def value(rng: random.Random, vocabulary: tuple[str, ...] = (), depth: int = 0, max_depth: int = 5) -> Any:
    """A random JSON value of at most ``max_depth`` levels, keys and strings often from ``vocabulary``."""
    r = rng.random()
    if depth >= max_depth or r < 0.35:
        kind = rng.random()
        if kind < 0.1:
            return None
        if kind < 0.2:
            return rng.random() < 0.5
        if kind < 0.6:
            return number(rng)
        return string(rng, vocabulary)
    n = rng.choice((0, 1, 1, 2, 2, 3, 4, rng.randint(0, 12)))
    if r < 0.65:
        return [value(rng, vocabulary, depth + 1, max_depth) for _ in range(n)]
    out: dict[Any, Any] = {}
    for _ in range(n):
        key = string(rng, vocabulary)
        out[key if isinstance(key, str) else str(key)] = value(rng, vocabulary, depth + 1, max_depth)
    return out


def _string_literal(s: str) -> str:
    if isinstance(s, Raw):
        return s if s.startswith('"') else '"' + s + '"'
    out = []
    for ch in s:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ord(ch) < 0x20:
            out.append(f"\\u{ord(ch):04x}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def dump(v: Any, indent: int | None = None, _level: int = 0) -> str:
    """JSON text of ``v`` (:class:`Raw` written verbatim, non-finite floats as ``NaN``/``Infinity``)."""
    if isinstance(v, Raw):
        return str(v)
    if v is None:
        return "null"
    if v is True:
        return "true"
    if v is False:
        return "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v) if v == v and abs(v) != float("inf") else ("NaN" if v != v else ("Infinity" if v > 0 else "-Infinity"))
    if isinstance(v, str):
        return _string_literal(v)
    nl = "" if indent is None else "\n" + " " * (indent * (_level + 1))
    end = "" if indent is None else "\n" + " " * (indent * _level)
    if isinstance(v, (list, tuple)):
        if not v:
            return "[]"
        return "[" + ",".join(nl + dump(x, indent, _level + 1) for x in v) + end + "]"
    if isinstance(v, dict):
        if not v:
            return "{}"
        return "{" + ",".join(nl + _string_literal(k) + ": " + dump(x, indent, _level + 1) for k, x in v.items()) + end + "}"
    return _string_literal(str(v))


def deep(rng: random.Random, inner: str = "1") -> str:
    """A document nested 50 to 100,000 levels deep (arrays, objects or both; closed or not)."""
    n = rng.choice((50, 99, 100, 101, 500, 990, 1000, 5000, rng.randint(2, 100_000)))
    style = rng.choice(("array", "object", "mixed", "plan"))
    if style == "array":
        opens, closes = "[" * n, "]" * n
    elif style == "object":
        opens, closes = '{"a":' * n, "}" * n
    elif style == "mixed":
        opens, closes = '[{"k":' * (n // 2), "}]" * (n // 2)
    else:
        opens, closes = '{"steps": [{"pick": ' + "[" * n, "]" * n + "}]}"
    if rng.random() < 0.2:
        closes = closes[: rng.randint(0, len(closes))]
    return opens + inner + closes
