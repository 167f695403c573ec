"""A :class:`~famhri_rt.interaction.interfaces.Confirmer` that gives an episode's answers again, in order.

The k-th question gets the k-th recorded answer (``True``, ``False`` or
``None`` for no answer), whatever it asks about: the user answered that
question at that point of the interaction. What was asked is kept, so the
replay can say whether the same objects were asked about
(:attr:`RecordedConfirmer.asked`). A question past the recorded ones gets
``None`` (no answer: it counts as "no") and is counted in
:attr:`RecordedConfirmer.extra`. Time is not spent: answers come at once.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any


class RecordedConfirmer:
    """Answers from a list of recorded confirmations (``{"object": ..., "answer": ...}``), in order."""

    def __init__(self, recorded: Iterable[Mapping[str, Any]]) -> None:
        self.recorded = [dict(c) for c in recorded]
        self.asked: list[dict[str, Any]] = []
        self.extra = 0

    def ask(self, question: str, object_id: str | None, timeout_s: float, target: int | None = None) -> bool | None:
        """The next recorded answer (``None`` once they are used up)."""
        k = len(self.asked)
        answer = self.recorded[k].get("answer") if k < len(self.recorded) else None
        if k >= len(self.recorded):
            self.extra += 1
        self.asked.append({"object": object_id, "question": question, "answer": answer})
        return answer if isinstance(answer, bool) else None
