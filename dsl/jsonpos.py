"""Where each value of a JSON document starts: JSON Pointer -> 1-based line, column.

The fast path parses with :mod:`json`; positions are only needed when there is
something to report, so this scanner runs on demand. It walks a document that
:func:`json.loads` has already accepted, recording the character offset at
which every value begins, keyed by its JSON Pointer (RFC 6901).
"""

from __future__ import annotations

import json
import re

_WS = re.compile(r"[ \t\n\r]*")
_NUMBER_OR_LITERAL = re.compile(r"-?(?:Infinity|NaN|\d+(?:\.\d+)?(?:[eE][+-]?\d+)?)|true|false|null|Infinity|NaN")
_STRING = json.decoder.scanstring  # (text, index after the opening quote) -> (value, end)


def escape_token(token: str | int) -> str:
    """RFC 6901 escaping of one reference token (``~`` -> ``~0``, ``/`` -> ``~1``)."""
    return str(token).replace("~", "~0").replace("/", "~1")


def join(pointer: str, *tokens: str | int) -> str:
    """``pointer`` extended by ``tokens``: ``join("/steps", 3, "target") == "/steps/3/target"``."""
    return pointer + "".join("/" + escape_token(t) for t in tokens)


def value_offsets(text: str, start: int = 0) -> dict[str, int]:
    """Offsets (0-based, into ``text``) of every value of the JSON document at ``start``."""
    out: dict[str, int] = {}
    _scan(text, _WS.match(text, start).end(), "", out)
    return out


def _scan(text: str, i: int, pointer: str, out: dict[str, int]) -> int:
    """Record the value at ``i`` (and its children); return the offset after it."""
    out[pointer] = i
    ch = text[i]
    if ch == "{":
        i = _WS.match(text, i + 1).end()
        if text[i] == "}":
            return i + 1
        while True:
            key, i = _STRING(text, i + 1)
            i = _WS.match(text, i).end() + 1  # the colon
            i = _WS.match(text, i).end()
            i = _WS.match(text, _scan(text, i, join(pointer, key), out)).end()
            if text[i] == "}":
                return i + 1
            i = _WS.match(text, i + 1).end()  # after the comma
    if ch == "[":
        i = _WS.match(text, i + 1).end()
        if text[i] == "]":
            return i + 1
        k = 0
        while True:
            i = _WS.match(text, _scan(text, i, join(pointer, k), out)).end()
            k += 1
            if text[i] == "]":
                return i + 1
            i = _WS.match(text, i + 1).end()
    if ch == '"':
        return _STRING(text, i + 1)[1]
    m = _NUMBER_OR_LITERAL.match(text, i)
    return m.end() if m else i + 1


def line_column(text: str, offset: int) -> tuple[int, int]:
    """1-based ``(line, column)`` of character ``offset`` in ``text``."""
    line = text.count("\n", 0, offset) + 1
    return line, offset - (text.rfind("\n", 0, offset) + 1) + 1


class Locator:
    """Maps JSON Pointers of a payload inside ``text`` to 1-based line and column.

    ``start`` is the offset of the payload in ``text`` (non-zero when the JSON
    sits in prose or a code fence). A pointer with no exact value falls back to
    its longest existing prefix.
    """

    def __init__(self, text: str, start: int = 0) -> None:
        self._text = text
        self._start = start
        self._offsets: dict[str, int] | None = None

    def locate(self, pointer: str) -> tuple[int, int]:
        """Line and column of the value at ``pointer`` (or its nearest ancestor)."""
        if self._offsets is None:
            try:
                self._offsets = value_offsets(self._text, self._start)
            except (IndexError, ValueError):  # not a JSON document after all
                self._offsets = {"": self._start}
        p = pointer
        while p not in self._offsets and p:
            p = p.rsplit("/", 1)[0]
        return line_column(self._text, self._offsets.get(p, self._start))
