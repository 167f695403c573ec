"""Find the one JSON payload in what an LLM wrote.

Accepted: a bare JSON document; JSON inside one Markdown code fence; JSON
inside prose (looked for when no fence holds JSON). Exactly one payload must
be present, counting every document inside a fence: a JSON object, or an array
of objects or arrays (so that "step [1]" in prose does not count). A document
that starts with ``{`` or ``[`` is taken as JSON, so its syntax error is
reported where it is instead of hunting for another payload.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from typing import Any

from .diagnostics import Diagnostic, diag
from .json_limits import JsonLimitError, raw_decode
from .jsonpos import line_column

_FENCE = re.compile(r"```[ \t]*([A-Za-z0-9_+-]*)[ \t]*\r?\n(.*?)```", re.DOTALL)


@dataclass(frozen=True)
class Payload:
    """The decoded JSON value and the offset in the text where it starts."""

    value: Any
    start: int


def _syntax_error(text: str, exc: json.JSONDecodeError, base: int) -> Diagnostic:
    line, column = line_column(text, base + exc.pos)
    if isinstance(exc, JsonLimitError):
        return diag("FAM001", f"invalid JSON: {exc.msg}", hint="a plan is a flat list of steps").at(line, column)
    return diag("FAM001", f"invalid JSON: {exc.msg}", hint="check brackets, commas and quotes").at(line, column)


def _plan_like(value: Any) -> bool:
    if isinstance(value, dict):
        return True
    return isinstance(value, list) and len(value) > 0 and all(isinstance(v, (dict, list)) for v in value)


def _scan_prose(text: str, lo: int, hi: int) -> list[Payload]:
    """Maximal, non-overlapping plan-like JSON values between ``lo`` and ``hi``.

    A value nested beyond the decoder's limit is not prose: its
    :class:`~.json_limits.JsonLimitError` propagates, to be reported where it is.
    """
    found: list[Payload] = []
    i = lo
    while i < hi:
        j_obj, j_arr = text.find("{", i, hi), text.find("[", i, hi)
        starts = [j for j in (j_obj, j_arr) if j >= 0]
        if not starts:
            break
        j = min(starts)
        try:
            value, end = raw_decode(text, j)
        except JsonLimitError:
            raise
        except json.JSONDecodeError:
            i = j + 1
            continue
        if _plan_like(value):
            found.append(Payload(value, j))
            i = end
        else:
            i = j + 1
    return found


def extract(text: str) -> Payload | Diagnostic:
    """The single JSON payload of ``text``, or the diagnostic that says why not."""
    stripped = text.lstrip()
    lead = len(text) - len(stripped)
    if not stripped:
        return diag("FAM002", "the plan is empty text; expected a JSON plan").at(1, 1)
    if stripped[0] in "{[":
        try:
            value, end = raw_decode(text, lead)
        except json.JSONDecodeError as exc:
            return _syntax_error(text, exc, 0)
        rest = text[end:].strip()
        if not rest:
            return Payload(value, lead)
        try:
            more = _scan_prose(text, end, len(text))
        except JsonLimitError as exc:
            return _syntax_error(text, exc, 0)
        if more:
            line, column = line_column(text, more[0].start)
            return diag("FAM003", "found more than one JSON payload; expected exactly one plan").at(line, column)
        return Payload(value, lead)
    try:
        return _fenced_or_prose(text)
    except JsonLimitError as exc:
        return _syntax_error(text, exc, 0)


def _fenced_or_prose(text: str) -> Payload | Diagnostic:
    """The payload of text that does not start with JSON: in code fences, else in the prose."""
    payloads: list[Payload] = []
    for m in _FENCE.finditer(text):
        body = m.group(2)
        inner = len(body) - len(body.lstrip())
        if not body.strip() or body.lstrip()[0] not in "{[":
            continue
        try:
            value, end = raw_decode(text, m.start(2) + inner)
        except json.JSONDecodeError as exc:
            return _syntax_error(text, exc, 0)
        if _plan_like(value):
            payloads.append(Payload(value, m.start(2) + inner))
        payloads.extend(_scan_prose(text, end, m.end(2)))  # a second document in the same fence
    if not payloads:  # no fence holds JSON: look in the prose
        payloads = _scan_prose(text, 0, len(text))
    if not payloads:
        return diag("FAM002", "no JSON payload found in the text", hint='write the plan as JSON: {"steps": [...]}').at(1, 1)
    if len(payloads) > 1:
        line, column = line_column(text, payloads[1].start)
        return diag("FAM003", f"found {len(payloads)} JSON payloads; expected exactly one plan").at(line, column)
    return payloads[0]
