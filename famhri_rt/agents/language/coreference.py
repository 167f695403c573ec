"""From mentions to target entries: which mention is a new target, and which repeats one.

The paper's rules (SPEC.md step 2), made deterministic:

- **New targets**: a named noun phrase, a bare demonstrative ("this", "that"),
  "one" ("the other one"), a place. A plural ("these two", "the fruits") is one
  entry per object, all on the same word.
- **Repeats** (``same_as``): "it"/"them" refer to the patient (the object acted
  on) of the nearest earlier clause, never to a target of their own clause
  ("put the fruit on the plate then pour the cup on it": it = the fruit), else
  the object named before it in its own clause ("pick up the kiwi and slide it"); a
  definite noun repeats an earlier target with the same noun, or a specific
  name when it says only the category ("the fruit" after "the mango"), unless
  "other" qualifies it; "the same plate" repeats the last plate.
- **Indefinite antecedents**: "I want some fruit, I think this is better": the
  indefinite (in a clause without an action verb) and the next bare
  demonstrative are one target, at the demonstrative's word (where the user
  looks), with the indefinite's category and noun.
- **"one"** takes the category of the last named object in the same role
  ("this fruit on the plate and the other one on ...": the other one is a
  fruit; "this one on that plate and that one on ...": stuff); with none it is ``stuff``.
- "it" with no antecedent at all is a new ``stuff`` target.
"""

from __future__ import annotations

from dataclasses import dataclass

from .clauses import Clause
from .grounding import singular
from .lexicon import INDEFINITES
from .mentions import Mention


@dataclass
class Entry:
    """One target entry: its mention, category, noun, kind, and the entry it repeats (or ``None``)."""

    mention: Mention
    category: str
    noun: str | None
    kind: str
    same_as: int | None = None


def _same_noun(a: str | None, b: str | None) -> bool:
    return a is not None and b is not None and singular(a.split()[-1]) == singular(b.split()[-1])


def _patients_before(entries: list[Entry], clauses: list[Clause], clause: int) -> list[int]:
    """Root entries acted on in the nearest earlier clause that has any (objects, not places)."""
    for k in range(clause - 1, -1, -1):
        here = [i for i, e in enumerate(entries) if e.mention.clause == k and e.kind == "object"]
        if not here:
            continue
        roots = [entries[i].same_as if entries[i].same_as is not None else i for i in here]
        for roles in (("patient",), ("dest", "with"), ("source",)):  # the object acted on, else where it went
            picked = [r for i, r in zip(here, roots) if entries[i].mention.role in roles]
            if picked:
                return list(dict.fromkeys(picked))
        return list(dict.fromkeys(roots))
    return []


def resolve(mentions: list[Mention], clauses: list[Clause]) -> list[Entry]:
    """Target entries in order of first mention (see the module docstring)."""
    entries: list[Entry] = []
    pending_indefinite: int | None = None  # entry of "some fruit", until a demonstrative claims it
    last_named: str | None = None
    last_by_role: dict[str, str] = {}
    for m in mentions:
        if m.form == "noun":
            assert m.category is not None
            last_named = last_by_role[m.role] = m.category
            if m.det in INDEFINITES and m.count == 1 and m.role == "patient" and clauses[m.clause].intent in (None, "eat"):
                pending_indefinite = len(entries)  # "I want some fruit": a demonstrative may name it later
                entries.append(Entry(m, m.category, m.noun, "object"))
                continue
            rep = None if (m.other or m.det in ("this", "that", "these", "those") or m.count > 1) else _repeat(entries, m)
            if rep is not None:
                entries.append(Entry(m, entries[rep].category, m.noun, "object", rep))
                continue
            entries.extend(Entry(m, m.category, m.noun, "object") for _ in range(m.count))
        elif m.form == "place":
            entries.append(Entry(m, "table", m.noun, "position"))
        elif m.form in ("pronoun", "one"):
            if pending_indefinite is not None and m.count == 1 and not m.other:
                entries[pending_indefinite].mention, pending_indefinite = m, None  # its gaze word is now "this"
                continue
            if m.same and entries:
                rep = next((i for i in range(len(entries) - 1, -1, -1) if entries[i].kind == "object"
                            and entries[i].same_as is None), None)
                if rep is not None:
                    entries.append(Entry(m, entries[rep].category, None, "object", rep))
                    continue
            category = (last_by_role.get(m.role) or "stuff") if m.form == "one" else "stuff"
            entries.extend(Entry(m, category, None, "object") for _ in range(m.count))
        else:  # anaphor
            ante = _patients_before(entries, clauses, m.clause) or _earlier_in_clause(entries, m)
            if not ante and m.det == "they":
                continue  # "what they were": no object of the command
            if not ante:
                entries.extend(Entry(m, "stuff", None, "object") for _ in range(1 if m.det == "it" else m.count))
                continue
            if m.det not in ("them", "they"):
                ante = ante[:1]
            entries.extend(Entry(m, entries[r].category, None, "object", r) for r in ante)
    return entries


def _earlier_in_clause(entries: list[Entry], m: Mention) -> list[int]:
    """"pick up the kiwi and slide it ...": the object named before "it" in its own clause."""
    for roles in (("patient",), ("source",)):
        here = [i for i, e in enumerate(entries) if e.mention.clause == m.clause and e.kind == "object"
                and e.mention.index < m.index and e.mention.role in roles]
        roots = list(dict.fromkeys(entries[i].same_as if entries[i].same_as is not None else i for i in here))
        if roots:
            return roots if m.det in ("them", "they") else roots[-1:]  # "the mug and the glass ... if they traded"
    return []


def _repeat(entries: list[Entry], m: Mention) -> int | None:
    """The earlier root entry a definite noun repeats, or ``None``."""
    roots = [i for i, e in enumerate(entries) if e.same_as is None and e.kind == "object"]
    if m.same:
        same_cat = [i for i in roots if entries[i].category == m.category]
        return same_cat[-1] if same_cat else None
    if m.det not in (None, "the", "my", "your") or m.numbered:
        return None  # "plate one ... plate two" are two plates
    by_noun = [i for i in roots if _same_noun(entries[i].noun, m.noun) and entries[i].category == m.category]
    if len(by_noun) == 1:
        return by_noun[0]
    if m.noun is not None and singular(m.noun) == m.category:  # "the fruit" after "the mango"
        by_cat = [i for i in roots if entries[i].category == m.category and not _same_noun(entries[i].noun, m.noun)]
        if len(by_cat) == 1 and entries[by_cat[0]].noun is not None:
            return by_cat[0]
    return None
