"""Read a command agent's answer text into a :class:`~.contracts.CommandAnalysis`, in either shape.

Two shapes are accepted, converted here and nowhere else:

- ours: ``{"targets": [{"word", "index", "start"?, "end"?, "noun", "category", "kind", "same_as"}, ...]}``;
  ``start``/``end`` are filled from the words when missing, and an ``index``
  that does not point at ``word`` is moved to the nearest occurrence of it;
- the authors' released agent: ``{"words": [...], "object_name": [...], "lexeme": ["object"|"position", ...]}``,
  with ``"other object"`` for unknown names. Each word is found in the command
  left to right; ``object_name`` is grounded into the scene's categories
  (``table`` stays, an unknown name becomes ``stuff``). Their agent merges
  repeated mentions, so no entry has ``same_as``.

The JSON may stand alone, in a code fence or inside prose (:func:`famhri_rt.dsl.extract.extract`).
:func:`read_analysis` never raises: it returns the analysis or a message that
says what is wrong and where, for the regeneration prompt.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from pydantic import ValidationError

from famhri_rt.dsl.diagnostics import Diagnostic
from famhri_rt.dsl.extract import extract
from famhri_rt.gaze.words import clean_word

from .contracts import STUFF, TABLE, CommandAnalysis, SpokenWord, TargetMention

#: Grounds a spoken name into a category of the scene, or ``None``.
Grounder = Callable[[str], "str | None"]

_PRONOUNS = frozenset({"this", "that", "it", "these", "those", "them", "one", "here", "there", "stuff", "thing"})


def _norm(s: str) -> str:
    return s.strip().strip(".,;:!?\"'").lower()


def find_word(words: Sequence[SpokenWord], word: str, near: int = 0, start_at: int = 0) -> int | None:
    """Index of the occurrence of ``word`` (case and punctuation folded) closest to ``near``, at or after ``start_at``."""
    w = _norm(word)
    hits = [i for i in range(start_at, len(words)) if _norm(words[i].word) == w]
    if not hits and " " in w:  # a multi-word answer ("dragon fruit"): its last word carries the gaze
        return find_word(words, w.split()[-1], near, start_at)
    return min(hits, key=lambda i: abs(i - near)) if hits else None


def _category(name: str, categories: Sequence[str], ground: Grounder | None) -> str:
    n = _norm(name)
    if n in categories or n in (STUFF, TABLE):
        return n
    if n.endswith("s") and n[:-1] in categories:
        return n[:-1]
    if n in ("other object", "object", "thing", "something", "") or n in _PRONOUNS:
        return STUFF
    found = ground(n) if ground else None
    return found or STUFF


def _ours(value: dict[str, Any], words: Sequence[SpokenWord], categories: Sequence[str],
          ground: Grounder | None) -> CommandAnalysis | str:
    items = value.get("targets")
    if not isinstance(items, list):
        return "'targets' must be a list of objects"
    out: list[dict[str, Any]] = []
    for k, item in enumerate(items):
        if not isinstance(item, dict):
            return f"targets[{k}] must be an object"
        t = dict(item)
        word = t.get("word")
        idx = t.get("index")
        if not isinstance(word, str) or not word.strip():
            if isinstance(idx, int) and 0 <= idx < len(words):
                word = t["word"] = words[idx].word
            else:
                return f"targets[{k}] needs 'word', one word of the command"
        at = find_word(words, word, near=idx if isinstance(idx, int) else 0)
        if at is None:
            return f"targets[{k}].word {word!r} is not a word of the command"
        t["index"], t["word"] = at, clean_word(words[at].word)
        t.setdefault("start", words[at].start)
        t.setdefault("end", words[at].end)
        t["start"], t["end"] = words[at].start, words[at].end  # the window is the word's, whatever was written
        t.setdefault("noun", None)
        t.setdefault("same_as", None)
        t["category"] = _category(str(t.get("category", STUFF)), categories, ground)
        if t.get("kind") not in ("object", "position"):
            t["kind"] = "position" if t["category"] == TABLE else "object"
        out.append(t)
    try:
        return CommandAnalysis(targets=[TargetMention(**t) for t in out])
    except (ValidationError, TypeError) as exc:
        return f"targets do not validate: {_first_error(exc)}"


def _authors(value: dict[str, Any], words: Sequence[SpokenWord], categories: Sequence[str],
             ground: Grounder | None) -> CommandAnalysis | str:
    ws, names, lex = value.get("words"), value.get("object_name"), value.get("lexeme")
    if not (isinstance(ws, list) and isinstance(names, list) and isinstance(lex, list)):
        return "'words', 'object_name' and 'lexeme' must be lists"
    if not (len(ws) == len(names) == len(lex)):
        return f"'words', 'object_name' and 'lexeme' must have one item per target ({len(ws)}, {len(names)}, {len(lex)})"
    targets: list[TargetMention] = []
    cursor = 0
    for k, (w, name, kind) in enumerate(zip(ws, names, lex)):
        if not isinstance(w, str) or not isinstance(name, str):
            return f"words[{k}] and object_name[{k}] must be strings"
        at = find_word(words, w, near=cursor, start_at=cursor)
        at = at if at is not None else find_word(words, w)
        if at is None:
            return f"words[{k}] {w!r} is not a word of the command"
        cursor = at
        kind = str(kind).strip().lower()
        if kind not in ("object", "position"):
            return f"lexeme[{k}] must be 'object' or 'position', got {kind!r}"
        category = _category(name, categories, ground)
        if kind == "position":
            category = TABLE
        noun = None if _norm(words[at].word) in _PRONOUNS else _norm(words[at].word)
        targets.append(TargetMention(word=clean_word(words[at].word), index=at, start=words[at].start, end=words[at].end,
                                     noun=noun, category=category, kind=kind))  # type: ignore[arg-type]
    return CommandAnalysis(targets=targets)


def _first_error(exc: Exception) -> str:
    if isinstance(exc, ValidationError):
        e = exc.errors()[0]
        return f"{'.'.join(str(p) for p in e['loc'])}: {e['msg']}"
    return str(exc)


def read_analysis(text: str, words: Sequence[SpokenWord], categories: Sequence[str],
                  ground: Grounder | None = None) -> CommandAnalysis | str:
    """The analysis written in ``text``, in our shape or the authors', or what is wrong with it."""
    found = extract(text)
    if isinstance(found, Diagnostic):
        return f"{found.code}: {found.message}"
    value = found.value
    if isinstance(value, list) and all(isinstance(v, dict) for v in value):
        value = {"targets": value}
    if not isinstance(value, dict):
        return "expected one JSON object"
    if "targets" in value:
        return _ours(value, words, categories, ground)
    if "words" in value and "object_name" in value:
        return _authors(value, words, categories, ground)
    return "expected {\"targets\": [...]} or the authors' {\"words\", \"object_name\", \"lexeme\"}"
