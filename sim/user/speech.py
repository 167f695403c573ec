"""The synthetic user's speech: words with timestamps for a command, and an optional misheard word.

Timing (seconds of device time), for a command split on whitespace:

* word i lasts ``d_i = 0.25 + 0.20 min(1, (n_i - 1) / 9) + U(-0.02, 0.02)`` s clipped to
  [0.25, 0.45], with ``n_i`` its letters (a one-letter word 0.25 s, ten letters or more
  0.45 s);
* a gap of U(0.03, 0.10) s follows each word; the first starts at ``start_s``.

A typical command ("put this on that plate") then runs at about 2.5 words per second,
as conversational English does.

Recognition errors: with probability ``misheard_rate`` one word of the command comes
back as a plausible wrong one (same timing, the recogniser's text): a word with an
entry in :data:`CONFUSIONS` when the command has one ("plate" -> "plane", "cup" ->
"cop"), else a word of three or more letters whose first vowel changes (a -> e -> i ->
o -> u -> a). Words keep the command's spelling and punctuation in ``raw``; ``text`` is
the cleaned word, as the readers of :mod:`famhri_rt.gaze.words` produce.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.gaze.words import Word, clean_word

WORD_S = (0.25, 0.45)
GAP_S = (0.03, 0.10)
LETTERS_FOR_LONGEST = 10
DURATION_JITTER_S = 0.02
#: Plausible mishearings of the words of the paper's commands.
CONFUSIONS: dict[str, tuple[str, ...]] = {
    "plate": ("plane", "played", "plait"), "plates": ("planes",), "cup": ("cop", "cap"), "cups": ("cops", "caps"),
    "fruit": ("flute", "root"), "fruits": ("flutes",), "pawn": ("pond", "pan"), "pawns": ("ponds",),
    "apple": ("chapel",), "mango": ("manga",), "bowl": ("ball",), "table": ("cable", "fable"),
    "put": ("foot", "but"), "pick": ("peek", "kick"), "pour": ("poor", "pore"), "grab": ("crab",),
    "this": ("these", "his"), "that": ("hat", "bat"), "there": ("their", "hair"), "here": ("hear", "ear"),
    "left": ("lift",), "right": ("write", "bright"), "lift": ("left",), "turn": ("tern",), "swap": ("swab",),
    "eat": ("it",), "hungry": ("angry",), "cream": ("clean",), "show": ("so",),
}
_VOWELS = "aeiou"


@dataclass(frozen=True)
class Mishearing:
    """Which word was misheard: its index, what was said and what the recogniser wrote."""

    index: int
    said: str
    heard: str


def split_command(command: str) -> list[str]:
    """The command's words as spoken (whitespace-separated, punctuation kept); ValueError if none."""
    raw = command.split()
    if not any(clean_word(w) for w in raw):
        raise ValueError(f"command {command!r} has no words")
    return raw


def word_duration(text: str, rng: np.random.Generator) -> float:
    """Duration (s) of one spoken word by its letters (see the module docstring)."""
    n = sum(c.isalpha() for c in text)
    d = WORD_S[0] + (WORD_S[1] - WORD_S[0]) * min(1.0, max(0, n - 1) / (LETTERS_FOR_LONGEST - 1))
    return float(np.clip(d + rng.uniform(-DURATION_JITTER_S, DURATION_JITTER_S), *WORD_S))


def _wrong(word: str, rng: np.random.Generator) -> str | None:
    """A plausible wrong hearing of ``word`` (lower-case), or None when it has none."""
    w = word.lower()
    if w in CONFUSIONS:
        options = CONFUSIONS[w]
        return options[int(rng.integers(len(options)))]
    if len(w) >= 3:
        for i, c in enumerate(w):
            if c in _VOWELS:
                return w[:i] + _VOWELS[(_VOWELS.index(c) + 1) % len(_VOWELS)] + w[i + 1:]
    return None


def mishear(raw_words: list[str], rng: np.random.Generator) -> Mishearing | None:
    """Pick the word to mishear: one with a :data:`CONFUSIONS` entry if any, else one of three or more
    letters; None when no word can be misheard."""
    clean = [clean_word(w).lower() for w in raw_words]
    pool = [i for i, w in enumerate(clean) if w in CONFUSIONS] or [i for i, w in enumerate(clean) if len(w) >= 3]
    if not pool:
        return None
    i = pool[int(rng.integers(len(pool)))]
    heard = _wrong(clean[i], rng)
    return None if heard is None else Mishearing(i, clean_word(raw_words[i]), heard)


def speak(command: str, start_s: float, rng: np.random.Generator, misheard_rate: float = 0.0
          ) -> tuple[list[Word], Mishearing | None]:
    """Words with timestamps (s) of ``command`` spoken from ``start_s``, and the misheard word if any.

    ``misheard_rate`` in [0, 1] is the chance that one word of the command is misheard (ValueError
    outside). A misheard word keeps the timing of the word said; its ``text`` and ``raw`` are the
    wrong word (with the said word's surrounding punctuation kept in ``raw``).
    """
    if not 0.0 <= misheard_rate <= 1.0:
        raise ValueError(f"misheard_rate {misheard_rate} must be in [0, 1]")
    raw_words = split_command(command)
    words: list[Word] = []
    t = float(start_s)
    for raw in raw_words:
        d = word_duration(clean_word(raw) or raw, rng)
        words.append(Word(text=clean_word(raw), start_s=t, end_s=t + d, confidence=None, raw=raw))
        t += d + rng.uniform(*GAP_S)
    miss = mishear(raw_words, rng) if rng.uniform() < misheard_rate else None
    if miss is not None:
        w = words[miss.index]
        raw = w.raw.replace(miss.said, miss.heard, 1) if miss.said in w.raw else miss.heard
        words[miss.index] = Word(text=clean_word(raw), start_s=w.start_s, end_s=w.end_s, confidence=None, raw=raw)
    return words, miss
