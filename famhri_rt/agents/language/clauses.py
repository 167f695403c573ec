"""Tokens and clauses of a spoken command, and each clause's action by its verb.

A command is cut into clauses (one intended step each) before a sequence word
("then", "after that", "finally"), before a word that opens a clause to be
done first ("once", "when", "after"), after punctuation that Whisper writes
(``, . ; ! ?``), and before an "and" that starts a new verb phrase ("grab the
cup and lift it"). An "and" inside a list of objects ("the mango and the
apple") does not cut.

A clause's intent is that of its first action verb (:data:`.lexicon.INTENT_VERBS`),
refined by what the clause holds: ``lift``/``move`` with a distance is a
``move``; ``pick``/``move``/``bring`` with a destination is a ``put``. A clause
with no action verb gets its intent later, from cues (a liquid: ``pour``; "in
the wrong places": ``swap``) or from the sentence embeddings (:mod:`.intents`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from famhri_rt.gaze.words import clean_word

from .lexicon import FIRST_CLAUSE_WORDS, INTENT_VERBS, LIGHT_VERBS, SEQUENCE_WORDS
from .quantities import Quantity, find_quantities

_BOUNDARY = (",", ".", ";", "!", "?", ":")
_VERB_OF = {w: intent for intent, ws in INTENT_VERBS.items() for w in ws}
#: Words whose "'s" is folded off: "this one's", "that's" (the copula is kept as ``Token.clitic``).
_CLITIC_HOSTS = frozenset({"one", "this", "that", "here", "there", "where", "what"})
_LOOKING = frozenset({"look", "have", "take", "see", "inspect", "view", "glance"})
_SUBJECTS = frozenset({"i", "you", "we", "i'd", "i'll", "could", "can", "would", "please", "let's", "maybe"})


@dataclass(frozen=True)
class Token:
    """One word: position ``i``, ``raw`` as written, ``text`` folded (lower case, no punctuation), punctuation after it."""

    i: int
    raw: str
    text: str
    boundary: bool
    clitic: str = ""  # "'s" of "this one's", "that's" (folded off ``text``)


@dataclass
class Clause:
    """Tokens ``[first, last]`` of one step; its verb's intent and index (``None`` when it has none)."""

    first: int
    last: int
    intent: str | None = None
    verb: int | None = None
    quantities: list[Quantity] = field(default_factory=list)

    def holds(self, i: int) -> bool:
        """Whether token ``i`` is in this clause."""
        return self.first <= i <= self.last


def tokenize(raw_words: list[str]) -> list[Token]:
    """Tokens of the spoken words (each word one token, its punctuation noted)."""
    out = []
    for i, raw in enumerate(raw_words):
        r = raw.strip()
        text = clean_word(r).lower().replace("\u2019", "'")
        clitic = ""
        if text.endswith("'s") and text[:-2] in _CLITIC_HOSTS:
            text, clitic = text[:-2], "'s"
        out.append(Token(i, raw, text, r.endswith(_BOUNDARY) and len(r) > 1, clitic))
    return out


def lemma(word: str) -> str | None:
    """The action verb that ``word`` inflects ("picking", "placed", "dropping"), or ``None``.

    Third-person "-s" forms are left out: "places" and "sets" are nouns far more often in a command.
    """
    if word in _VERB_OF:
        return word
    stems: list[str] = []
    if word.endswith("ing") and len(word) > 5:
        b = word[:-3]
        stems = [b, b + "e", b[:-1] if len(b) > 2 and b[-1] == b[-2] else b]
    elif word.endswith("ed") and len(word) > 4:
        b = word[:-2]
        stems = [b, word[:-1], b[:-1] if len(b) > 2 and b[-1] == b[-2] else b, b[:-1] + "y" if b.endswith("i") else b]
    return next((st for st in stems if st in _VERB_OF), None)


def verb_intent(tokens: list[Token], i: int) -> str | None:
    """The intent of token ``i`` as an action verb, or ``None`` (particles decide "pick up" and "put down")."""
    w = tokens[i].text
    nxt = [tokens[j].text for j in range(i + 1, min(i + 4, len(tokens)))]
    if w in _LOOKING and ("at" in nxt or "look" in nxt or w in ("see", "inspect", "view")):
        return "show"  # "look at", "have a look at", "let me see"
    prev = tokens[i - 1].text if i > 0 else ""
    if w == "look" and prev not in ("would", "could", "might", "will", "'d", "does", "do") and \
            not (nxt and nxt[0] in ("better", "good", "nice", "great", "like", "lovely", "fine")):
        return "show"  # "I want look", "let me look"
    base = lemma(w)
    if base is None:
        return None
    if base == "place" and prev in ("change", "switch", "swap", "trade", "exchange", "swapping", "changing"):
        return "swap"  # "change place of this and that"
    if prev in ("the", "a", "this", "that", "my", "your") and base in ("hold", "set", "place", "spot", "turn", "hand"):
        return None  # a noun: "the place", "a turn"
    return _VERB_OF[base]


def _starts_verb_phrase(tokens: list[Token], i: int) -> bool:
    """Whether the words after an "and" at ``i - 1`` begin a new verb phrase."""
    if i >= len(tokens):
        return False
    w = tokens[i].text
    return verb_intent(tokens, i) is not None or w in _SUBJECTS or w in SEQUENCE_WORDS or w in LIGHT_VERBS


def split_clauses(tokens: list[Token]) -> list[Clause]:
    """The clauses of ``tokens`` (see the module docstring), each with its verb's intent."""
    cuts: set[int] = set()
    for t in tokens:
        if t.boundary and t.i + 1 < len(tokens):
            cuts.add(t.i + 1)
        if t.text in SEQUENCE_WORDS and t.i > 0:
            j = t.i - 1 if tokens[t.i - 1].text == "and" else t.i
            if not (t.text == "next" and t.i + 1 < len(tokens) and tokens[t.i + 1].text == "to"):
                cuts.add(j)
        if t.text == "and" and _starts_verb_phrase(tokens, t.i + 1) and t.i > 0:
            cuts.add(t.i)
        if t.text in FIRST_CLAUSE_WORDS and t.i > 0 and not (t.i + 1 < len(tokens) and tokens[t.i + 1].text == "that"):
            cuts.add(t.i)
    bounds = sorted(c for c in cuts if 0 < c < len(tokens))
    starts = [0, *bounds]
    ends = [*(b - 1 for b in bounds), len(tokens) - 1]
    quantities = find_quantities([t.text for t in tokens])
    clauses = []
    for a, b in zip(starts, ends):
        c = Clause(a, b, quantities=[q for q in quantities if a <= q.first <= b])
        for i in range(a, b + 1):
            intent = verb_intent(tokens, i)
            if intent is not None and not _instrumental(tokens, i, b):
                c.intent, c.verb = intent, i
                break
        clauses.append(c)
    return clauses


def _instrumental(tokens: list[Token], i: int, last: int) -> bool:
    """Whether the verb at ``i`` only brings another ("use this one to pour over it": the pour counts)."""
    if tokens[i].text not in ("use", "using"):
        return False
    return any(tokens[j].text == "to" and j + 1 <= last and verb_intent(tokens, j + 1) is not None
               for j in range(i + 1, min(i + 5, last)))


def quantity_tokens(clauses: list[Clause]) -> set[int]:
    """Indices of the tokens inside a spoken quantity (never a mention)."""
    return {i for c in clauses for q in c.quantities for i in range(q.first, q.last + 1)}
