"""Words with timestamps, from the three formats a FAM-HRI user has.

| format | shape | confidence |
|---|---|---|
| faster-whisper JSON | a list of segments (or ``{"segments": [...]}``), each with ``start``, ``end``, ``text`` and ``words``: ``start``, ``end``, ``word``, ``probability`` | ``probability`` |
| the paper's CSV | ``word,start,end`` (seconds; header optional) | none |
| Aria Everyday Activities ``speech.csv`` | ``startTime_ns,endTime_ns,written,confidence`` (device time, ns) | ``confidence`` |

All become :class:`Word` (text, start_s, end_s, confidence) in seconds, in file
order. Whisper words carry a leading space and punctuation (``" this,"``) and AEA
words carry punctuation (``"masters,"``): ``text`` is the word with surrounding
whitespace and punctuation removed (inner apostrophes and hyphens stay: ``I'm``),
``raw`` keeps what the file said. A word whose end precedes its start, a missing
field or a bad number raises :class:`GazeFormatError` with the file and line (for
JSON, the line of the offending segment).
"""

from __future__ import annotations

import json
import math
import string
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from famhri_rt.dsl import json_limits

from .csv_table import parse_float, read_csv_table
from .errors import GazeFormatError

_STRIP = string.whitespace + string.punctuation + "\u2019\u2018\u201c\u201d\u2026\u00bf\u00a1"


@dataclass(frozen=True)
class Word:
    """One spoken word: ``text`` (clean), ``start_s``/``end_s`` seconds, ``confidence`` in [0, 1] or None."""

    text: str
    start_s: float
    end_s: float
    confidence: float | None = None
    raw: str = ""


def clean_word(raw: str) -> str:
    """``raw`` without surrounding whitespace and punctuation: ``" this,"`` -> ``"this"``."""
    return raw.strip(_STRIP)


def _word(path: str, line: int | None, raw: str, start: float, end: float, conf: float | None,
          where: str = "") -> Word:
    if not (math.isfinite(start) and math.isfinite(end)):
        raise GazeFormatError(path, line, f"{where}word {raw!r}: times must be finite")
    if end < start:
        raise GazeFormatError(path, line, f"{where}word {raw!r} ends ({end}) before it starts ({start})")
    try:
        raw.encode("utf-8")
    except UnicodeEncodeError:  # a JSON escape such as "\ud800": no text, and no tokenizer takes it
        raise GazeFormatError(path, line, f"{where}word {raw!r} is not valid Unicode text") from None
    return Word(text=clean_word(raw), start_s=start, end_s=end, confidence=conf, raw=raw)


def read_aea_speech(path: str | Path) -> list[Word]:
    """Aria Everyday Activities ``speech.csv``: nanoseconds -> seconds."""
    t = read_csv_table(path, ("startTime_ns", "endTime_ns", "written"), what="AEA speech.csv")
    starts, ends = t.ints("startTime_ns"), t.ints("endTime_ns")
    conf = t.floats("confidence", allow_empty=True) if t.has("confidence") else [math.nan] * len(t.rows)
    return [_word(t.path, ln, w, s / 1e9, e / 1e9, None if math.isnan(c) else c)
            for ln, w, s, e, c in zip(t.lines, t.strings("written"), starts, ends, conf)]


def read_words_csv(path: str | Path) -> list[Word]:
    """The paper's CSV of ``word,start,end`` in seconds (a header row is optional)."""
    p = str(path)
    t = read_csv_table(p, what="word CSV")
    cols = tuple(c.lower() for c in t.header)
    rows, lines = list(t.rows), list(t.lines)
    if cols[:3] != ("word", "start", "end"):
        if len(cols) < 3:
            raise GazeFormatError(p, 1, "expected the columns word,start,end")
        rows.insert(0, t.header)
        lines.insert(0, 1)  # no header: the first row is a word
    return [_word(p, ln, r[0], parse_float(r[1], p, ln, "start"), parse_float(r[2], p, ln, "end"), None)
            for r, ln in zip(rows, lines)]


def read_whisper_json(path: str | Path) -> list[Word]:
    """faster-whisper output saved as JSON (segments with word timestamps)."""
    p = str(path)
    try:
        text = Path(p).read_text(encoding="utf-8-sig")
        data = json_limits.loads(text)
    except OSError as exc:
        raise GazeFormatError(p, None, f"cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise GazeFormatError(p, None, f"not a UTF-8 text file ({exc.reason} at byte {exc.start})") from None
    except json.JSONDecodeError as exc:
        raise GazeFormatError(p, exc.lineno, f"not valid JSON ({exc.msg})") from None
    segments = data.get("segments") if isinstance(data, dict) else data
    if not isinstance(segments, list):
        raise GazeFormatError(p, 1, "expected a list of segments or an object with 'segments'")
    seg_lines = _element_lines(text, segments is data)
    words: list[Word] = []
    for i, seg in enumerate(segments):
        line = seg_lines[i] if i < len(seg_lines) else None
        words.extend(_segment_words(p, line, i, seg))
    return words


def _segment_words(path: str, line: int | None, i: int, seg: Any) -> list[Word]:
    if not isinstance(seg, dict):
        raise GazeFormatError(path, line, f"segment {i}: expected an object")
    items = seg.get("words")
    if not isinstance(items, list):
        raise GazeFormatError(path, line, f"segment {i} has no 'words' list (transcribe with word_timestamps=True)")
    out: list[Word] = []
    for j, w in enumerate(items):
        try:
            raw, start, end = str(w["word"]), float(w["start"]), float(w["end"])
            prob = w.get("probability")
            conf = None if prob is None else float(prob)
        except (KeyError, TypeError, ValueError, OverflowError) as exc:  # OverflowError: an integer beyond float range
            raise GazeFormatError(path, line, f"segment {i}, word {j}: needs word/start/end numbers ({exc})") from None
        out.append(_word(path, line, raw, start, end, conf, where=f"segment {i}, word {j}: "))
    return out


def _element_lines(text: str, top_level_list: bool) -> list[int]:
    """1-based line of each segment object, by decoding the segment list element by element."""
    start = text.find("[") if top_level_list else text.find("[", max(text.find('"segments"'), 0))
    lines: list[int] = []
    pos = start + 1
    while 0 < pos < len(text):
        while pos < len(text) and text[pos] in " \t\r\n,":
            pos += 1
        if pos >= len(text) or text[pos] == "]":
            break
        lines.append(text.count("\n", 0, pos) + 1)
        try:
            _, pos = json_limits.raw_decode(text, pos)
        except json.JSONDecodeError:
            break
    return lines


def read_words(path: str | Path) -> list[Word]:
    """Any of the three formats, told by extension (``.json``) or header (``startTime_ns``)."""
    p = str(path)
    if p.lower().endswith(".json"):
        return read_whisper_json(p)
    try:
        with open(p, encoding="utf-8-sig") as f:
            first = f.readline()
    except OSError as exc:
        raise GazeFormatError(p, None, f"cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise GazeFormatError(p, 1, f"not a UTF-8 text file ({exc.reason})") from None
    if "startTime_ns" in first:
        return read_aea_speech(p)
    return read_words_csv(p)
