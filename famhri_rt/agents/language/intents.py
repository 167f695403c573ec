"""The intent of a clause that has no action verb, from cues and then from sentence embeddings.

Cues first, in this order: an angle ("a quarter turn") is a ``turn``; a length
is a ``move``; a liquid ("some cream from the cup on it") is a ``pour``; "in
the wrong places" / "mixed up" is a ``swap``; a question "where is ...", "which
one is ...", "what is that" is a ``show``. Otherwise the clause's unit
embedding ``e`` is compared with the prototype sentences ``p_ik`` of each
intent ``i`` (:data:`PROTOTYPES`), score ``s_i = max_k e . p_ik``; the intent is
``argmax s_i`` when that score is at least :data:`MIN_SCORE`, and ``none`` (no
step: "I'm hungry", "I think this is better") otherwise or when ``none`` wins.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .clauses import Clause, Token
from .embedder import Embedder
from .lexicon import LIQUIDS, SWAP_CUES

MIN_SCORE = 0.35

PROTOTYPES: dict[str, tuple[str, ...]] = {
    "put": ("put the fruit on the plate", "I want the apple on the dish", "the mango should go on the plate",
            "place it over there", "I would like this on that plate", "serve the fruit on a plate",
            "that one belongs on the plate", "move it onto the dish", "the cup should be on the plate",
            "the fruit needs to be on the other plate"),
    "eat": ("I want to eat this", "I would like to eat the fruit from a plate", "I am going to have this for lunch",
            "let me eat the mango with the plate"),
    "pour": ("pour the cup onto the fruit", "some cream from the cup on it", "add a little milk from the mug on top",
             "a bit of sauce from that cup over the fruit", "fill it with what is in the cup"),
    "swap": ("the fruits are in the wrong places", "swap the two plates", "these two should trade places",
             "the cups are mixed up", "exchange their positions", "put each one where the other one is"),
    "show": ("show me the cup", "where is the mango", "which one is the plate", "let me see that cup",
             "I am looking for the apple", "point at that one", "can you find the plate for me"),
    "pick": ("pick up the cup", "I need that cup", "I will take this one", "get me the apple", "hold that mug",
             "grab this for me"),
    "none": ("I am hungry", "I think this one is better", "this looks nicer", "thank you", "that would be great",
             "I prefer that one", "I am thirsty", "good job", "okay", "this is the ripe one"),
}


def cue_intent(tokens: list[Token], clause: Clause) -> str | None:
    """The intent a verbless clause's words give away, or ``None``."""
    kinds = {q.kind for q in clause.quantities}
    if "angle" in kinds:
        return "turn"
    if "length" in kinds:
        return "move"
    words = {tokens[i].text for i in range(clause.first, clause.last + 1)}
    if words & LIQUIDS:
        return "pour"
    if tokens[clause.first].text in ("where", "where's", "which", "what"):
        return "show"
    if words & SWAP_CUES and words & {"place", "places", "spot", "spots", "positions", "up", "around", "order"}:
        return "swap"
    return None


class IntentClassifier:
    """Nearest-prototype intents over the shared embedder (prototypes encoded once and cached)."""

    def __init__(self, embedder: Embedder) -> None:
        self.embedder = embedder
        self.names = list(PROTOTYPES)
        texts = [t for n in self.names for t in PROTOTYPES[n]]
        self.owner = np.array([k for k, n in enumerate(self.names) for _ in PROTOTYPES[n]])
        self.protos = embedder.encode(texts)

    def classify(self, sentences: Sequence[str]) -> list[str]:
        """The intent of each sentence (``none`` for no step)."""
        if not sentences:
            return []
        sims = self.embedder.encode(list(sentences)) @ self.protos.T
        out = []
        for row in sims:
            per = np.full(len(self.names), -1.0)
            np.maximum.at(per, self.owner, row)
            best = int(np.argmax(per))
            out.append(self.names[best] if per[best] >= MIN_SCORE else "none")
        return out
