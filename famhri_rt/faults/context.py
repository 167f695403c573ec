"""What an injection can reach in one case, and what it leaves on record.

:class:`FaultContext` bundles the simulated world, the executor, the wrapped
interfaces (sensor faults over the robot, a perception that can drop out, the
stop log under both) and the case's random generator, seeded from the case
alone (``seed``, the fault's name, its variant), so a case injects the same
fault wherever it runs. Actions for later ticks (a push cleared after 0.2 s)
go through :meth:`FaultContext.later`, which runs them from the stop log at
the physics step of that tick, also during a safe stop, when the executor's
tick hooks no longer run.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .command_log import CommandLog
from .stop_log import StopLog


def case_rng(seed: int, fault: str, variant: int) -> np.random.Generator:
    """The case's generator: a function of the seed, the fault's name and the variant only."""
    return np.random.default_rng([seed, zlib.crc32(fault.encode()), variant])


@dataclass
class FaultContext:
    """The handles of one case and the record of its injection (tick, thing put in, details)."""

    world: Any
    executor: Any
    sensors: Any
    perception: Any
    log: StopLog | CommandLog
    plan: str
    variant: int
    rng: np.random.Generator
    injected_tick: int | None = None
    injected_thing: str | None = None
    held_at_injection: str | None = None
    detail: dict[str, Any] = field(default_factory=dict)
    _later: list[tuple[int, Callable[[], None]]] = field(default_factory=list)

    def later(self, ticks: int, action: Callable[[], None]) -> None:
        """Run ``action`` ``ticks`` control periods from now (at that tick's physics step)."""
        self._later.append((self.log.ticks + ticks, action))
        self.log.on_step = self._run_due

    def _run_due(self, k: int) -> None:
        due = [a for t, a in self._later if t <= k]
        self._later = [(t, a) for t, a in self._later if t > k]
        for action in due:
            action()
