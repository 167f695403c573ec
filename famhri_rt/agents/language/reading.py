"""One reading of a command by the embedded grammar: clauses, their intents, the targets.

:meth:`Reader.read` runs, in order: tokens and clauses (:mod:`.clauses`);
grounding of the words the lexicon does not know, in one embedding batch
(:mod:`.grounding`); mentions (:mod:`.mentions`); coreference into target
entries (:mod:`.coreference`); the final intent of each clause: its verb's,
refined by what the clause holds ("lift it 5 cm" is a ``move``, "take it to the
plate" a ``put``), or for a verbless clause with targets, its cue or its
embedding (:mod:`.intents`, one more batch).

Readings are memoised per process by (words, categories): the planning agent
reads the command again "with the command agent's grammar" at no cost.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass

from famhri_rt.gaze.words import clean_word

from ..contracts import DEFAULT_CATEGORIES, CommandAnalysis, SpokenWord, TargetMention
from .clauses import Clause, Token, lemma, quantity_tokens, split_clauses, tokenize, verb_intent
from .coreference import Entry, resolve
from .embedder import Embedder
from .grounding import Grounder
from .intents import IntentClassifier, cue_intent
from .lexicon import DEST_PREPS, DIRECTIONS, FUNCTION_WORDS, INTENT_VERBS, POUR_AMOUNTS, SOURCE_PREPS, WITH_PREPS
from .mentions import find_mentions, liquid_in

_MEMO_SIZE = 512
_CARRY = INTENT_VERBS["pick"] | {"move", "bring", "carry", "transfer", "get", "take"}
#: Verbs that say an object goes somewhere without saying where ("move it"), unlike "pick it up".
_MOVERS = frozenset({"move", "bring", "carry", "transfer", "shift", "slide", "push", "drag", "relocate", "put",
                     "place", "set"})


@dataclass
class Reading:
    """Tokens, clauses (with final intents) and target entries of one command."""

    tokens: list[Token]
    clauses: list[Clause]
    entries: list[Entry]
    analysis: CommandAnalysis


class Reader:
    """The embedded grammar over one shared embedder (``None``: the lexicon alone)."""

    def __init__(self, embedder: Embedder | None) -> None:
        self.embedder = embedder
        self._grounders: dict[tuple[str, ...], Grounder] = {}
        self._intents = IntentClassifier(embedder) if embedder is not None else None
        self._memo: OrderedDict[tuple[tuple[str, ...], tuple[str, ...]], Reading] = OrderedDict()
        if embedder is not None:  # encode the prototypes now, not in the first command
            self.grounder(DEFAULT_CATEGORIES).by_embedding(["mug"])

    def grounder(self, categories: Sequence[str]) -> Grounder:
        """The grounder of one category set (built once)."""
        key = tuple(categories)
        if key not in self._grounders:
            self._grounders[key] = Grounder(key, self.embedder)
        return self._grounders[key]

    def read(self, words: Sequence[SpokenWord], categories: Sequence[str]) -> Reading:
        """The reading of ``words`` against ``categories`` (memoised)."""
        key = (tuple(w.word for w in words), tuple(categories))
        hit = self._memo.get(key)
        if hit is not None:
            self._memo.move_to_end(key)
            return hit
        reading = self._read(list(words), self.grounder(categories))
        self._memo[key] = reading
        if len(self._memo) > _MEMO_SIZE:
            self._memo.popitem(last=False)
        return reading

    def _read(self, words: list[SpokenWord], grounder: Grounder) -> Reading:
        tokens = tokenize([w.word for w in words])
        clauses = split_clauses(tokens)
        skip = quantity_tokens(clauses)
        unknown = [t.text for t in tokens
                   if t.i not in skip and t.text not in DIRECTIONS and verb_intent(tokens, t.i) is None
                   and grounder.lexical(t.text, tokens[t.i - 1].text if t.i else None) is None and grounder.candidate(t.text)]
        embedded = grounder.by_embedding(unknown) if unknown and self.embedder is not None else {}
        mentions = find_mentions(tokens, clauses, skip, grounder, embedded)
        entries = resolve(mentions, clauses)
        self._final_intents(tokens, clauses, entries)
        targets = [TargetMention(word=clean_word(words[e.mention.index].word), index=e.mention.index,
                                 start=words[e.mention.index].start, end=words[e.mention.index].end, noun=e.noun,
                                 category=e.category, kind=e.kind, same_as=e.same_as)  # type: ignore[arg-type]
                   for e in entries]
        return Reading(tokens, clauses, entries, CommandAnalysis(targets=targets))

    def _final_intents(self, tokens: list[Token], clauses: list[Clause], entries: list[Entry]) -> None:
        ask: list[int] = []
        for k, c in enumerate(clauses):
            here = [e for e in entries if e.mention.clause == k]
            kinds = {q.kind for q in c.quantities}
            if c.intent is None:
                c.intent = cue_intent(tokens, c)
                if c.intent is None and any(tokens[i].text in POUR_AMOUNTS for i in range(c.first, c.last + 1)) \
                        and any(e.mention.role == "source" for e in here):
                    c.intent = "pour"
                patients = {e.same_as if e.same_as is not None else id(e) for e in here if e.mention.role == "patient"}
                roles = {e.mention.role for e in here
                         if e.mention.role != "dest" or e.same_as is None or e.same_as not in patients}
                if c.intent is None and "patient" in roles and ("dest" in roles or any(e.kind == "position" for e in here)):
                    c.intent = "put"  # "this belongs over there", "this goes on that"
                if c.intent is None and here and _has_content(tokens, c, here):
                    ask.append(k)  # only the embeddings can tell; a bare list of objects is no step
                continue
            amounts = any(tokens[i].text in POUR_AMOUNTS for i in range(c.first, c.last + 1))
            from_source = any(e.mention.role == "source" for e in here)
            if c.intent not in ("pour", "swap", "show") and (liquid_in(tokens, c) is not None or (amounts and from_source)):
                c.intent = "pour"  # "a splash of milk from the glass", "give it a splash from this one"
                continue
            if c.intent == "pick" and any(e.kind == "position" for e in here):
                c.intent = "put"  # "take it there"
            verb = tokens[c.verb].text if c.verb is not None else ""
            if c.intent in ("lift", "put", "pick") and "angle" in kinds:
                c.intent = "turn"  # "give it a quarter turn"
            elif c.intent in ("lift", "put", "pick") and "length" in kinds:
                c.intent = "move"
            elif c.intent == "lift":
                c.intent = "pick"
            elif c.intent == "turn" and "length" in kinds and "angle" not in kinds:
                c.intent = "move"
            if c.intent in ("pick", "put") and verb in _CARRY | {"put", "place", "set"}:
                has_dest = any(e.mention.role in ("dest",) for e in here)
                c.intent = "put" if has_dest else ("pick" if c.intent == "pick" or verb in _CARRY else "put")
            if c.intent in ("put", "pick") and lemma(verb) in _MOVERS and not any(e.mention.role == "dest" for e in here):
                c.intent = None  # "please move it": where to comes from another clause, or nothing is to be done
        if ask and self._intents is not None:
            found = self._intents.classify([_masked(tokens, clauses[k], entries) for k in ask])
            for k, intent in zip(ask, found):
                clauses[k].intent = None if intent == "none" else intent


def _masked(tokens: list[Token], clause: Clause, entries: list[Entry]) -> str:
    """The clause's words with each named target replaced by its category ("the mug ..." -> "the cup ...")."""
    named = {e.mention.index: e.category for e in entries if e.mention.form == "noun" and e.kind == "object"}
    return " ".join(named.get(i, tokens[i].raw) for i in range(clause.first, clause.last + 1))


def _has_content(tokens: list[Token], clause: Clause, entries: list[Entry]) -> bool:
    """Whether a clause says more than its noun phrases ("the pear and the banana," says nothing to do)."""
    inside = {i for e in entries for i in range(e.mention.first, e.mention.index + 1)}
    return any(i not in inside and tokens[i].text not in FUNCTION_WORDS | DEST_PREPS | SOURCE_PREPS | WITH_PREPS
               for i in range(clause.first, clause.last + 1))
