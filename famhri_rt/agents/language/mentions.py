"""Mentions of targets in a tokenised command, before coreference.

A :class:`Mention` is a phrase that may name a physical target:

- ``noun``: a noun grounded into a scene category ("the ripe mango", "both cups");
- ``one``: "one" standing for a noun ("this one", "the other one");
- ``pronoun``: a bare demonstrative ("this", "that", "these two") pointing through gaze;
- ``anaphor``: "it", "them", referring back to a target named earlier;
- ``place``: "here", "there", "that spot", or "on the table".

Each has the index of its gaze word (the head noun, the pronoun, the place
word), its determiner, whether "other"/"same" qualifies it, its number of
objects (``count``: 2 for "these two", "the fruits", "both plates") and the
preposition in front of it, which gives its role (destination, source,
companion). Non-referential uses are skipped: "it is", "there is", "I think
that this ...", "the cup that is ...".
"""

from __future__ import annotations

from dataclasses import dataclass

from .clauses import Clause, Token
from .grounding import Grounder, is_plural
from .lexicon import (ABSTRACT_VERBS, ANAPHORS, COMPOUNDS, COUNT_WORDS, DEICTIC_PLACES, DEMONSTRATIVES, DEST_PREPS, DETERMINERS, DIRECTIONS,
                      EVALUATIVE, FUNCTION_WORDS, INDEFINITES, INTENT_VERBS, LIGHT_VERBS, LIQUIDS, OTHER_CUES, PLACE_NOUNS, PLURAL_DEMONSTRATIVES, SAME_CUES,
                      QUANTIFIERS, SOURCE_PREPS, TABLE_NOUNS, WITH_PREPS)

_BE = frozenset({"is", "are", "was", "were", "would", "will", "could", "should", "might", "must", "seems", "looks",
                 "'s", "has", "had", "does"})
_COPULA = frozenset({"is", "was", "'s", "seems", "looks", "feels"})
_MODALS = frozenset({"would", "will", "could", "should", "might", "must", "may"})
_NUMBER_NAMES = frozenset({"one", "two", "three", "four", "1", "2", "3", "4", "a", "b"})
_GREETINGS = frozenset({"hey", "hi", "hello", "oh"})
_THINK = frozenset({"think", "thinks", "guess", "say", "believe", "know", "sure", "so", "such", "feel", "hope", "mean"})
_SUBJECT_AFTER = frozenset({"this", "the", "it", "i", "you", "he", "she", "we", "they", "a", "one", "my", "there"})
_PREPS = DEST_PREPS | SOURCE_PREPS | WITH_PREPS
#: Words a noun phrase never reaches back over (verbs, subjects).
_STOPS = (_BE | LIGHT_VERBS | ANAPHORS | DEMONSTRATIVES - DETERMINERS | {"am", "are", "be", "been", "i", "you", "we", "me"}
          | frozenset().union(*INTENT_VERBS.values())) - {"empty"}  # "that empty spot": an adjective here


@dataclass
class Mention:
    """One phrase that may name a target (see the module docstring)."""

    form: str  # noun | one | pronoun | anaphor | place
    index: int  # gaze word
    first: int  # phrase start
    clause: int
    category: str | None = None  # noun: grounded category; place: "table"
    noun: str | None = None
    det: str | None = None
    other: bool = False
    same: bool = False
    count: int = 1
    prep: str | None = None
    numbered: bool = False  # "plate one", "cup 2": a name by number, never a repeat

    @property
    def role(self) -> str:
        """``dest``, ``source``, ``with`` or ``patient``, by the preposition in front."""
        if self.form == "place" or self.prep in DEST_PREPS:
            return "dest"
        if self.prep in SOURCE_PREPS:
            return "source"
        if self.prep in WITH_PREPS:
            return "with"
        return "patient"


def _phrase(tokens: list[Token], head: int, floor: int) -> tuple[int, str | None, bool, bool, int | None, str | None]:
    """Scan back from ``head``: (first, determiner, other, same, count, preposition)."""
    j, det, other, same, count = head, None, False, False, None
    while j - 1 >= floor:
        w = tokens[j - 1].text
        if w in OTHER_CUES:
            other = True
        elif w in SAME_CUES:
            same = True
        elif w in COUNT_WORDS:
            count = COUNT_WORDS[w]
        elif w == "of" and j - 2 >= floor and tokens[j - 2].text in ("one", "either", "each", "any", "which"):
            count = 1  # "one of the plates": one object of a plural
        elif w in DETERMINERS:
            det = det or w
        elif w in QUANTIFIERS:
            pass  # "a piece of fruit": the determiner is the quantifier's
        elif w in _STOPS:
            break
        elif w in FUNCTION_WORDS and w not in _PREPS and w not in ("and", "or", "then") or w.endswith(("ed", "est")):
            pass  # an adjective ("red", "ripe", "closest", "chopped")
        else:
            break
        j -= 1
        if tokens[j].boundary and j != head:
            j += 1
            break
    prep = tokens[j - 1].text if j - 1 >= floor and tokens[j - 1].text in _PREPS else None
    if prep is None and j - 2 >= floor and tokens[j - 2].text in _PREPS and tokens[j - 1].text in ("of", "to"):
        prep = tokens[j - 2].text  # "out of the cup", "next to the plate"
    return j, det, other, same, count, prep


def find_mentions(tokens: list[Token], clauses: list[Clause], skip: set[int], grounder: Grounder,
                  embedded: dict[str, str | None]) -> list[Mention]:
    """Every mention, left to right (``embedded``: categories of unknown words from the embeddings)."""
    clause_of = {i: k for k, c in enumerate(clauses) for i in range(c.first, c.last + 1)}
    cats: list[str | None] = []
    for t in tokens:
        prev = tokens[t.i - 1].text if t.i > 0 else None
        c = None if t.i in skip or t.text in DIRECTIONS else grounder.lexical(t.text, prev)
        cats.append(c if c is not None else (None if t.i in skip else embedded.get(t.text)))
    out: list[Mention] = []
    n = len(tokens)
    for t in tokens:
        i, w, k = t.i, t.text, clause_of[t.i]
        floor = clauses[k].first
        nxt = tokens[i + 1].text if i + 1 < n else ""
        if cats[i] is not None:
            if i + 1 < n and cats[i + 1] is not None and not t.boundary:
                continue  # a modifier: "coffee mug", "orange cup"
            if nxt == "of" and w in QUANTIFIERS | {"pieces", "piece"}:
                continue  # "a piece of fruit": the fruit is the mention
            compound = i > floor and (tokens[i - 1].text, w) in COMPOUNDS
            first, det, other, same, count, prep = _phrase(tokens, i - 1 if compound else i, floor)
            plural = is_plural(w)
            noun = f"{tokens[i - 1].text} {w}" if compound else w
            count = count if plural else None  # "both the peach and the mango": "both" counts the pair, not the peach
            m = Mention("noun", i, first, k, cats[i], noun, det, other, same,
                        count or (2 if plural and det not in INDEFINITES else 1), prep,
                        numbered=nxt in _NUMBER_NAMES or nxt.isdigit())
            out.append(m)
        elif w in ("other", "another") and (nxt in ("", "please", "thanks", "and", "then") or t.boundary) \
                and cats[i + 1 if i + 1 < n else i] is None and "than" not in (prev_word(tokens, i), prev_word(tokens, i - 1)):
            first, det, _, same, _, prep = _phrase(tokens, i, floor)
            out.append(Mention("one", i, first, k, None, None, det or w, True, same, 1, prep))  # "on the other"
        elif w == "one" and i > floor and tokens[i - 1].text not in ("no",) and nxt != "of" and cats[i + 1 if i + 1 < n else i] is None:
            first, det, other, same, _, prep = _phrase(tokens, i, floor)
            if det == "which" or (det is None and not other and not same and first == i):
                continue  # a number: "one plate" is a noun phrase, "one more" is not a target
            if first > floor and tokens[first - 1].text in _BE | {"am", "are"} and not other and det in (None, "the"):
                continue  # a predicate: "this is the one" names no second object
            out.append(Mention("one", i, first, k, None, None, det, other, same, 1, prep))
        elif w in DEMONSTRATIVES and not _determines(tokens, cats, i):
            prev = tokens[i - 1].text if i > 0 else ""
            if w == "that" and (prev in _THINK or nxt in _SUBJECT_AFTER or (i > 0 and cats[i - 1] is not None)):
                continue  # complementiser or relative: "I think that this ...", "the cup that is ..."
            if prev in ("after", "before", "like", "than") or (w == "that" and nxt in ("way", "much")):
                continue  # "after that", "like this": no object
            if prev in ABSTRACT_VERBS:
                continue  # "sort that out": the situation, no object
            if _judges_situation(tokens, i):
                continue  # "when that is done", "wouldn't that be nice"
            count = COUNT_WORDS.get(nxt, 2 if w in PLURAL_DEMONSTRATIVES else 1)
            first, _, other, same, _, prep = _phrase(tokens, i, floor)
            out.append(Mention("pronoun", i, first, k, None, None, w, other, same, count, prep))
        elif w in ANAPHORS or w == "it's":
            prev = tokens[i - 1].text if i > 0 else ""
            if w == "it's":  # "once it's on the dish": "it" and its copula in one word
                w, nxt, nxt2 = "it", "is", nxt
            else:
                nxt2 = tokens[i + 2].text if i + 2 < n else ""
            if prev in ABSTRACT_VERBS:
                continue
            expletive = (nxt in _COPULA or (nxt in _MODALS and nxt2 in ("be", "look", "seem"))) and nxt2 not in _PREPS
            if w == "it" and expletive and prev not in _PREPS | {"of"} and not _after_verb(tokens, clauses[k], i):
                continue  # expletive: "it would be better", "it is nice"
            _, _, _, _, _, prep = _phrase(tokens, i, floor)
            out.append(Mention("anaphor", i, i, k, None, None, w, False, False, 2 if w == "them" else 1, prep))
        elif w in DEICTIC_PLACES:
            if w == "there" and (nxt in _BE | {"are", "'re"} or prev_word(tokens, i) in _GREETINGS):
                continue  # existential ("there is a cup") or a greeting ("hey there")
            if out and out[-1].form in ("noun", "pronoun", "one") and out[-1].role == "dest" and \
                    all(tokens[j].text in ("over", "right", "just") for j in range(out[-1].index + 1, i)) and i - out[-1].index <= 2:
                continue  # it locates the destination: "onto the plate over there"
            out.append(Mention("place", i, i, k, "table", None, w))
        elif w in PLACE_NOUNS and _phrase(tokens, i, floor)[1] in DEMONSTRATIVES:
            first, det, *_ = _phrase(tokens, i, floor)
            out.append(Mention("place", i, first, k, "table", w, det))
        elif w in TABLE_NOUNS:
            first, det, *_rest, prep = _phrase(tokens, i, floor)
            anchored = any(m.form == "place" and m.clause == k and m.noun not in TABLE_NOUNS for m in out)
            if prep in DEST_PREPS and not anchored:
                out.append(Mention("place", i, first, k, "table", w, det, prep=prep))
    return out


def _determines(tokens: list[Token], cats: list[str | None], i: int) -> bool:
    """Whether the demonstrative at ``i`` is a determiner of a noun or "one" within the next three words."""
    for j in range(i + 1, min(i + 4, len(tokens))):
        if cats[j] is not None or tokens[j].text in ("one", "ones") or tokens[j].text in PLACE_NOUNS:
            return True
        if tokens[j].text in COUNT_WORDS or (tokens[j].text in FUNCTION_WORDS and tokens[j].text not in _PREPS
                                             and tokens[j].text not in ("is", "are", "and", "then", "on", "one")
                                             and tokens[j].text not in DEMONSTRATIVES and tokens[j].text not in ANAPHORS):
            if tokens[j].boundary:
                return False
            continue
        return False
    return False


def _after_verb(tokens: list[Token], clause: Clause, i: int) -> bool:
    """Whether token ``i`` directly follows the clause's action verb (or its particle): "lift it", "pick it up"."""
    return clause.verb is not None and clause.verb < i <= clause.verb + 2


def liquid_in(tokens: list[Token], clause: Clause) -> int | None:
    """Index of a liquid word ("cream", "milk") in ``clause``, or ``None``."""
    return next((i for i in range(clause.first, clause.last + 1) if tokens[i].text in LIQUIDS), None)


def prev_word(tokens: list[Token], i: int) -> str:
    """The folded word before token ``i`` ("" at the start)."""
    return tokens[i - 1].text if i > 0 else ""


def _judges_situation(tokens: list[Token], i: int) -> bool:
    """Whether the demonstrative at ``i`` is the subject of a judgement ("that is done", "that would be nice")."""
    after = ([tokens[i].clitic] if tokens[i].clitic else []) + [t.text for t in tokens[i + 1:i + 5]]
    if not after or after[0] not in _BE | _MODALS | {"be", "'s"}:
        return False
    rest = after[1:]
    if rest and rest[0] in ("be", "been", "not"):
        rest = rest[1:]
    return bool(rest) and rest[0] in EVALUATIVE
