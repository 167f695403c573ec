"""A fuzz target: how to make an input and how to feed it to one reader of outside data.

An input is always bytes, as a file or a pipe delivers it, so any input can be
saved and replayed as is. A target's ``feed`` hands the bytes to the reader's
real entry point (a file path, a CLI's stdin, a text argument) and returns a
label for the answer (``"answer"`` or ``"error"``). What counts:

- an *answer*: the reader returned (diagnostics included) or the CLI exited
  0, 1 or 2 with a message;
- a *clear error*: the reader raised one of the target's documented ``errors``
  with a non-empty message (the message names what and where);
- a *traceback*: anything else raised, including :class:`InternalError`,
  which a feed raises when an answer shows a bug the reader swallowed (an
  "internal error" line of ``famhri fuse``, a crashed embedded agent).

Targets register themselves in :data:`REGISTRY` by name
(:mod:`famhri_rt.fuzz.targets` holds them, one module per family).
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from .workspace import Workspace

Generate = Callable[[random.Random], bytes]
Feed = Callable[[bytes, Workspace], str]


class InternalError(Exception):
    """An answer that reveals a bug the reader caught and reported as an internal error."""


@dataclass(frozen=True)
class Target:
    """One reader under fuzzing: its name, input generator, feed, documented error types, file suffix."""

    name: str
    summary: str
    generate: Generate
    feed: Feed
    errors: tuple[type[BaseException], ...] = ()
    suffix: str = ".bin"
    setup: Callable[[], Any] | None = field(default=None, compare=False)  # one-off work (a model load), not timed


REGISTRY: dict[str, Target] = {}


def register(target: Target) -> Target:
    """Add ``target`` to :data:`REGISTRY` (a name may be registered once)."""
    if target.name in REGISTRY:
        raise ValueError(f"fuzz target {target.name!r} is registered twice")
    REGISTRY[target.name] = target
    return target


def all_targets() -> dict[str, Target]:
    """Every registered target, by name (importing the target modules fills the registry)."""
    from . import targets  # noqa: F401  (registers on import)

    return dict(REGISTRY)


def mixture(*parts: tuple[float, Generate]) -> Generate:
    """A generator that picks one of ``parts`` by weight for each input."""
    weights = [w for w, _ in parts]
    fns = [f for _, f in parts]

    def generate(rng: random.Random) -> bytes:
        return rng.choices(fns, weights)[0](rng)

    return generate


def pick(seeds: Sequence[bytes]) -> Callable[[random.Random], bytes]:
    """A generator that returns one of ``seeds`` unchanged (the good inputs must pass too)."""
    return lambda rng: rng.choice(seeds)


def first_lines(generate: Generate, n: int) -> Generate:
    """``generate`` cut to its first ``n`` lines: a stream's bound is per line, so streams stay short."""
    return lambda rng: b"\n".join(generate(rng).split(b"\n")[:n])
