"""Options of the synthetic user, the word spans of its looks, and the recording's file names.

Units: rates Hz, times s (device time), lengths m, angles deg. Everything here
validates: bad values raise ``ValueError`` with a message naming the option.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from .gaze_noise import NOISE_MODELS, NoiseModel
from .gaze_patterns import PATTERNS

SWEEPS: tuple[str, ...] = ("mixed", "saccadic", "smooth")
#: File names of a recording folder: the MPS names where MPS has one (the names
#: ``famhri_rt.interaction.recording.load_recording`` looks for first), the paper's ``words.csv``.
FILES: dict[str, str] = {
    "gaze": "eye_gaze.csv",
    "trajectory": "closed_loop_trajectory.csv",
    "calibration": "online_calibration.jsonl",
    "words": "words.csv",
    "user": "user.json",
}


@dataclass(frozen=True)
class UserOptions:
    """How the synthetic user behaves.

    * ``rate_hz``: eye-tracking rate (10 Hz as in the paper, 30 Hz as in ADT; any rate in (0, 1000]).
    * ``pattern``: ``None`` draws G1-G4 with 25 % each per look; a name sets it for every look; a tuple
      gives one per look.
    * ``sweep``: the kind of G2-G4 sweeps: ``mixed`` (each look draws saccadic or smooth), or all one kind.
    * ``neighbour_looks``: looks (indices) staged as C4: the gaze goes to the meant object's neighbour.
    * ``away_looks``: looks staged as C2: the gaze stays on the bare table, clear of every object.
    * ``misheard_rate``: chance that one word of the command is misheard.
    * ``speech_start_s``: when the first word starts (the interaction begins 0.3 s earlier).
    * ``noise``: the tracker error model (``paper``, ``jitter``, ``ring``).
    * ``max_shift_m`` / ``max_turn_deg``: bounds of the slow head motion (0 for a still head).
    """

    rate_hz: float = 10.0
    pattern: str | tuple[str, ...] | None = None
    sweep: str = "mixed"
    neighbour_looks: tuple[int, ...] = ()
    away_looks: tuple[int, ...] = ()
    misheard_rate: float = 0.0
    speech_start_s: float = 0.3
    noise: str = "paper"
    max_shift_m: float = 0.02
    max_turn_deg: float = 2.0

    def check(self) -> None:
        """Raise ``ValueError`` for an option outside its documented values."""
        if not (math.isfinite(self.rate_hz) and 0.0 < self.rate_hz <= 1000.0):
            raise ValueError(f"rate_hz {self.rate_hz} must be in (0, 1000]")
        names = (self.pattern,) if isinstance(self.pattern, str) else (self.pattern or ())
        for p in names:
            if p not in PATTERNS:
                raise ValueError(f"unknown gaze pattern {p!r}; expected one of {', '.join(PATTERNS)}")
        if self.sweep not in SWEEPS:
            raise ValueError(f"unknown sweep {self.sweep!r}; expected one of {', '.join(SWEEPS)}")
        if not 0.0 <= self.misheard_rate <= 1.0:
            raise ValueError(f"misheard_rate {self.misheard_rate} must be in [0, 1]")
        if not (math.isfinite(self.speech_start_s) and self.speech_start_s >= 0.3):
            raise ValueError(f"speech_start_s {self.speech_start_s} must be >= 0.3 (the interaction starts "
                             "0.3 s before the first word, at a time >= 0)")
        if self.noise not in NOISE_MODELS:
            raise ValueError(f"unknown noise model {self.noise!r}; expected one of {', '.join(NOISE_MODELS)}")
        if self.max_shift_m < 0 or self.max_turn_deg < 0:
            raise ValueError("max_shift_m and max_turn_deg must be >= 0")


def noise_model(name: str) -> NoiseModel:
    """The tracker error model called ``name``."""
    if name not in NOISE_MODELS:
        raise ValueError(f"unknown noise model {name!r}; expected one of {', '.join(NOISE_MODELS)}")
    return NOISE_MODELS[name]


def check_spans(spans: Sequence[int | tuple[int, int]], n_looks: int, n_words: int) -> list[tuple[int, int]]:
    """Spans as inclusive ``(first, last)`` word indices, one per look, in order and not overlapping."""
    if len(spans) != n_looks:
        raise ValueError(f"{len(spans)} word spans for {n_looks} looks: give one span per look")
    out: list[tuple[int, int]] = []
    for k, span in enumerate(spans):
        try:
            a, b = (int(span), int(span)) if isinstance(span, int) else (int(span[0]), int(span[1]))  # type: ignore[index]
        except (TypeError, ValueError, IndexError):
            raise ValueError(f"spans[{k}]: expected a word index or (first, last), got {span!r}") from None
        if not 0 <= a <= b < n_words:
            raise ValueError(f"spans[{k}] = {span!r} is outside the {n_words} words (indices 0..{n_words - 1})")
        if out and a <= out[-1][1]:
            raise ValueError(f"spans[{k}] = {span!r} overlaps or precedes spans[{k - 1}] = {out[-1]}: "
                             "looks come in the order of their words")
        out.append((a, b))
    return out
