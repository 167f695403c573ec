"""Fuzzing every reader of outside data: generators, mutations, targets and the runner.

``benchmarks/fuzz.py`` and ``tests/fuzz/`` share everything here:

- :mod:`.json_text`, :mod:`.mutate`, :mod:`.mixes`: inputs (random and mutated
  JSON, CSV and JSON lines, deep nesting, huge numbers, NaN, long strings, bytes),
  deterministic by seed;
- :mod:`.corpus`: the good inputs that mutations start from;
- :mod:`.target`, :mod:`.targets`: what is fuzzed and how an answer is judged;
- :mod:`.workspace`: files and strict UTF-8 standard streams for a feed;
- :mod:`.runner`: inputs, time (ms) and traced memory (MB) per input; tracebacks,
  hangs (> 1 s) and blow-ups counted, failing inputs saved for replay.

Nothing here is imported by the runtime.
"""

from __future__ import annotations

from .runner import HANG_S, MEMORY_LIMIT_MB, Stats, Verdict, feed_one, input_of, run_target
from .target import REGISTRY, InternalError, Target, all_targets, register

__all__ = ["HANG_S", "MEMORY_LIMIT_MB", "REGISTRY", "InternalError", "Stats", "Target", "Verdict", "all_targets",
           "feed_one", "input_of", "register", "run_target"]
