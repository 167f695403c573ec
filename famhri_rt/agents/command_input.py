"""One ``famhri command`` input line -> the command's words, or an error that says what and where.

A line is a JSON object ``{"text": "..."}`` (timed as :mod:`.text_words` does)
or ``{"words": [{"word", "start", "end"}, ...], "text"?: ...}``: ``words`` wins when
both are given and not null. Times are seconds; each must be finite, with
``start <= end``. A line that is not UTF-8, not JSON (or nested deeper than
:data:`famhri_rt.dsl.json_limits.MAX_DEPTH`), or not of that shape raises
:class:`CommandInputError`, whose message starts with ``line N:`` and names the
field (``words[2].start``). :func:`read_command_line` raises nothing else.
"""

from __future__ import annotations

import json
import math
from typing import Any

from famhri_rt.dsl import json_limits

from .contracts import SpokenWord
from .errors import AgentError
from .text_words import words_from_text

#: A command longer than this many words is not a spoken command (a minute of speech is about 150 words).
#: The grammar's time grows faster than linearly with length (1,800 words: about 0.2 s; 3,600: about 1 s).
MAX_WORDS = 1_000


class CommandInputError(AgentError, ValueError):
    """A ``famhri command`` input line that cannot be read; ``line`` is 1-based, ``where`` the field."""

    def __init__(self, line: int, message: str, where: str = "") -> None:
        self.line, self.where, self.message = line, where, message
        super().__init__(f"line {line}: {where + ': ' if where else ''}{message}")


def is_text(s: str) -> bool:
    """True when ``s`` is encodable as UTF-8 (JSON escapes can make lone surrogates, which no tokenizer takes)."""
    try:
        s.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def _short(value: Any, limit: int = 40) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _word(line: int, k: int, w: Any) -> SpokenWord:
    where = f"words[{k}]"
    if not isinstance(w, dict):
        raise CommandInputError(line, f"expected {{word, start, end}}, got {_short(w)}", where)
    extra = sorted(set(w) - {"word", "start", "end"})
    if extra:
        raise CommandInputError(line, f"unknown field {_short(extra[0])}", where)
    if not isinstance(w.get("word"), str):
        raise CommandInputError(line, "expected a string", f"{where}.word")
    if not is_text(w["word"]):
        raise CommandInputError(line, "not valid Unicode text (a lone surrogate such as \\ud800)", f"{where}.word")
    times = []
    for key in ("start", "end"):
        t = w.get(key)
        if isinstance(t, bool) or not isinstance(t, (int, float)):
            raise CommandInputError(line, f"expected a number of seconds, got {_short(t)}", f"{where}.{key}")
        try:
            t = float(t)
        except OverflowError:
            t = math.inf
        if not math.isfinite(t):
            raise CommandInputError(line, f"expected a finite number of seconds, got {_short(w.get(key))}", f"{where}.{key}")
        times.append(t)
    if times[1] < times[0]:
        raise CommandInputError(line, f"ends ({times[1]:g} s) before it starts ({times[0]:g} s)", where)
    return SpokenWord(word=w["word"], start=times[0], end=times[1])


def read_command_line(raw: bytes | str, line: int) -> list[SpokenWord]:
    """The words of input line ``line`` (1-based); :class:`CommandInputError` when it cannot be read."""
    if isinstance(raw, bytes):
        try:
            raw = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise CommandInputError(line, f"not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    try:
        data = json_limits.loads(raw.strip())
    except json.JSONDecodeError as exc:
        raise CommandInputError(line, f"invalid JSON: {exc.msg} at column {exc.colno}") from None
    if not isinstance(data, dict):
        raise CommandInputError(line, 'expected an object {"text", "words"}')
    words = data.get("words")
    if words is not None:
        if not isinstance(words, list):
            raise CommandInputError(line, "must be a list of {word, start, end}", "words")
        if not words:
            raise CommandInputError(line, "the command has no words", "words")
        if len(words) > MAX_WORDS:
            raise CommandInputError(line, f"{len(words)} words; at most {MAX_WORDS}", "words")
        return [_word(line, k, w) for k, w in enumerate(words)]
    text = data.get("text")
    if not isinstance(text, str) or not text.strip():
        raise CommandInputError(line, "needs 'words' or a non-empty 'text'")
    if not is_text(text):
        raise CommandInputError(line, "not valid Unicode text (a lone surrogate such as \\ud800)", "text")
    out = words_from_text(text)
    if len(out) > MAX_WORDS:
        raise CommandInputError(line, f"{len(out)} words; at most {MAX_WORDS}", "text")
    return out
