"""Grounding a spoken noun into one of the scene's categories ("mug" -> cup, "dish" -> plate).

Two stages, the cheap one first:

1. the lexicon (:data:`.lexicon.CATEGORY_NOUNS`, :data:`.lexicon.COMPOUNDS`),
   plural folding (``-s``, ``-es``, ``-ies``) and the category names themselves;
2. otherwise the sentence embeddings: the noun's unit embedding ``e`` against
   the prototypes ``p_ck`` of each category ``c`` (its name, a few synonyms and
   a short description), score ``s_c = max_k e . p_ck``. The noun grounds to
   ``c* = argmax s_c`` when ``s_c* >= ACCEPT`` or when ``s_c* >= WEAK`` and
   ``s_c* - s_second >= MARGIN``, and it is nearer to ``c*`` than to every
   prototype of the reject class :data:`OTHER_THINGS` (cutlery, devices,
   furniture, ...); else it is no scene object.

The thresholds were set on words that are and are not scene objects
(``tests/agents/test_grounding.py`` lists them). Only the scene's categories are
candidates, so "apple" grounds to nothing in a scene without fruit.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from .embedder import Embedder
from .lexicon import CATEGORY_NOUNS, COMPOUNDS, FUNCTION_WORDS, LIQUIDS, NON_TARGETS, PLACE_NOUNS, QUANTIFIERS, TABLE_NOUNS

ACCEPT = 0.55
WEAK = 0.42
MARGIN = 0.10

#: Prototype phrases of the known categories (any other category is described by its name).
PROTOTYPES: dict[str, tuple[str, ...]] = {
    "cup": ("cup", "mug", "drinking glass", "a cup to drink from", "a container for drinks"),
    "fruit": ("fruit", "a piece of fruit", "tropical fruit", "exotic fruit", "mango", "apple", "berry"),
    "plate": ("plate", "dish", "a dinner plate", "a flat dish to eat from", "a bowl"),
    "pawn": ("pawn", "chess piece", "a chess pawn", "a game figure", "a board game token"),
}

#: The reject class: things on or near a table that are none of the scene's objects.
OTHER_THINGS: tuple[str, ...] = ("cutlery", "a spoon", "a fork", "a knife", "a napkin", "an electronic device",
                                 "a mobile phone", "a book", "furniture", "a bottle", "a tool", "a person", "a toy",
                                 "a piece of paper", "a box")


def singular(word: str) -> str:
    """A cheap singular: ``dishes`` -> ``dish``, ``cherries`` -> ``cherry``, ``cups`` -> ``cup``."""
    if word.endswith("ies") and len(word) > 4:
        return word[:-3] + "y"
    if word.endswith(("ches", "shes", "sses", "xes", "oes")) and len(word) > 4:
        return word[:-2]
    if word.endswith("s") and not word.endswith("ss") and len(word) > 3:
        return word[:-1]
    return word


def is_plural(word: str) -> bool:
    """Whether a grounded noun is plural by its form (``fruits``, ``cups``, ``dishes``)."""
    return singular(word) != word


class Grounder:
    """Grounds nouns into ``categories`` (lexicon first, then embeddings through ``embedder``)."""

    def __init__(self, categories: Sequence[str], embedder: Embedder | None = None) -> None:
        self.categories = tuple(categories)
        self.embedder = embedder
        self._lexicon: dict[str, str] = {}
        for c in self.categories:
            for w in CATEGORY_NOUNS.get(c, ()):
                self._lexicon.setdefault(w, c)
            self._lexicon.setdefault(c, c)
        self._proto: tuple[np.ndarray, np.ndarray] | None = None

    def lexical(self, word: str, before: str | None = None) -> str | None:
        """The category of ``word`` (``before`` = the previous word, for compounds) by the lexicon, or ``None``."""
        if before is not None and (before, word) in COMPOUNDS and COMPOUNDS[(before, word)] in self.categories:
            return COMPOUNDS[(before, word)]
        for w in (word, singular(word)):
            if w in self._lexicon:
                return self._lexicon[w]
        return None

    def candidate(self, word: str) -> bool:
        """Whether an unknown ``word`` is worth an embedding look-up (a content word, not a known non-object)."""
        if word.endswith(("er", "est", "ly", "ed", "ing")):
            return False  # comparatives, adverbs and verb forms ("riper", "gently", "served") are no objects
        return (len(word) > 2 and word.isalpha() and word not in FUNCTION_WORDS and word not in NON_TARGETS
                and word not in LIQUIDS and word not in PLACE_NOUNS and word not in TABLE_NOUNS and word not in QUANTIFIERS)

    def _prototypes(self) -> tuple[np.ndarray, np.ndarray]:
        if self._proto is None:
            assert self.embedder is not None
            texts, owners = [], []
            for k, c in enumerate(self.categories):
                for t in PROTOTYPES.get(c, (c, f"a {c}")):
                    texts.append(t)
                    owners.append(k)
            texts += [t for t in OTHER_THINGS if t not in texts]
            owners += [len(self.categories)] * (len(texts) - len(owners))
            self._proto = (self.embedder.encode(texts), np.asarray(owners))
        return self._proto

    def by_embedding(self, words: Iterable[str]) -> dict[str, str | None]:
        """Categories of unknown ``words`` by their embeddings (one model batch for all of them)."""
        words = [w for w in dict.fromkeys(words)]
        if not words or self.embedder is None or not self.categories:
            return {w: None for w in words}
        protos, owners = self._prototypes()
        sims = self.embedder.encode(words) @ protos.T  # (n_words, n_prototypes)
        out: dict[str, str | None] = {}
        for w, row in zip(words, sims):
            per = np.full(len(self.categories) + 1, -1.0)
            np.maximum.at(per, owners, row)
            other, per = per[-1], per[:-1]
            order = np.argsort(per)[::-1]
            best = per[order[0]]
            second = per[order[1]] if len(order) > 1 else -1.0
            ok = (best >= ACCEPT or (best >= WEAK and best - second >= MARGIN)) and best > other
            out[w] = self.categories[order[0]] if ok else None
        return out

    def __call__(self, name: str) -> str | None:
        """One name (possibly two words) grounded, lexicon then embeddings."""
        parts = name.lower().split()
        if not parts:
            return None
        found = self.lexical(parts[-1], parts[-2] if len(parts) > 1 else None)
        if found is not None:
            return found
        return self.by_embedding([name.lower()]).get(name.lower()) if self.embedder is not None else None
