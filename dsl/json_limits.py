"""JSON decoding with the limits outside data needs: nesting depth and integer size.

Python's decoder recurses once per nesting level, so ``[[[[...]]]]`` 1,000 levels
deep ends in a :class:`RecursionError`, and an integer of more than 4,300 digits
in a :class:`ValueError` (CPython's ``int_max_str_digits``); neither is a
:class:`json.JSONDecodeError`, so callers that report syntax errors with a line
and column let them through as tracebacks. Here:

- a document nested deeper than :data:`MAX_DEPTH` arrays and objects raises
  :class:`JsonLimitError` (a :class:`json.JSONDecodeError`, so ``msg``, ``pos``,
  ``lineno`` and ``colno`` say where the limit was crossed); nothing a plan,
  a scene, a calibration or a transcript holds is deeper than 10 levels;
- an integer literal beyond :data:`MAX_INT_DIGITS` digits decodes as
  ``inf`` (``-inf``), as ``1e999`` already does: it is far outside the float
  range either way, and every reader's finiteness check then names it.

``NaN`` and ``Infinity`` are decoded as Python's decoder does (as floats); the
readers reject them where a finite number is needed.
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

#: Deepest nesting of arrays and objects accepted.
MAX_DEPTH = 100
#: Longest integer literal (digits) decoded as an ``int``; longer ones become +-inf.
MAX_INT_DIGITS = 4300

_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"?|[\[\]{}]', re.DOTALL)


class JsonLimitError(json.JSONDecodeError):
    """A JSON document beyond a limit of this module; ``pos`` is where it was crossed."""


def _int(digits: str) -> int | float:
    if len(digits) - digits.startswith("-") > MAX_INT_DIGITS:
        return -math.inf if digits.startswith("-") else math.inf
    return int(digits)


_DECODER = json.JSONDecoder(parse_int=_int)


def _too_deep_at(text: str, start: int) -> int | None:
    """Offset of the first bracket that opens level ``MAX_DEPTH + 1`` (strings skipped), else ``None``."""
    depth = 0
    for m in _TOKEN.finditer(text, start):
        ch = m.group()[0]
        if ch in "[{":
            depth += 1
            if depth > MAX_DEPTH:
                return m.start()
        elif ch in "]}":
            depth -= 1
            if depth <= 0:
                return None
    return None


def _deeper_than_limit(value: Any) -> bool:
    stack = [(value, 1)]
    while stack:
        node, depth = stack.pop()
        if isinstance(node, dict):
            node = node.values()
        elif not isinstance(node, list):
            continue
        if depth > MAX_DEPTH:
            return True
        stack.extend((child, depth + 1) for child in node if isinstance(child, (list, dict)))
    return False


def _limit_error(text: str, start: int) -> JsonLimitError:
    at = _too_deep_at(text, start)
    return JsonLimitError(f"nested deeper than {MAX_DEPTH} levels", text, start if at is None else at)


def raw_decode(text: str, start: int = 0) -> tuple[Any, int]:
    """The JSON value starting at ``start`` and the offset after it, within the limits.

    Raises :class:`json.JSONDecodeError` (:class:`JsonLimitError` for a limit).
    """
    try:
        value, end = _DECODER.raw_decode(text, start)
    except RecursionError:
        raise _limit_error(text, start) from None
    if text.count("[", start, end) + text.count("{", start, end) > MAX_DEPTH and _deeper_than_limit(value):
        raise _limit_error(text, start)
    return value, end


_WS = re.compile(r"[ \t\n\r]*")


def loads(text: str) -> Any:
    """:func:`json.loads` within the limits; raises :class:`json.JSONDecodeError` for bad or over-limit text."""
    start = _WS.match(text, 0).end()  # type: ignore[union-attr]
    value, end = raw_decode(text, start)
    end = _WS.match(text, end).end()  # type: ignore[union-attr]
    if end != len(text):
        raise json.JSONDecodeError("Extra data", text, end)
    return value
