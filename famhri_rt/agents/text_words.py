"""Words with timestamps for a command typed as text (``famhri command --text``).

Each whitespace-separated word gets :data:`WORD_S` seconds, with :data:`GAP_S`
between words, the first starting at :data:`FIRST_S`: word ``k`` (0-based)
spans ``[FIRST_S + k (WORD_S + GAP_S), FIRST_S + k (WORD_S + GAP_S) + WORD_S]``,
so word 1 spans 0.70-0.95 s. Times are rounded to the microsecond.
"""

from __future__ import annotations

from .contracts import SpokenWord

FIRST_S = 0.4
WORD_S = 0.25
GAP_S = 0.05


def words_from_text(text: str, first_s: float = FIRST_S, word_s: float = WORD_S, gap_s: float = GAP_S) -> list[SpokenWord]:
    """The words of ``text`` with evenly spaced synthetic timestamps (s)."""
    out = []
    for k, raw in enumerate(text.split()):
        t0 = first_s + k * (word_s + gap_s)
        out.append(SpokenWord(word=raw, start=round(t0, 6), end=round(t0 + word_s, 6)))
    return out
