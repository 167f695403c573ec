"""The deadline rule of the control loop.

- Simulated time (``paced=False``): ticks run as fast as possible, so compute
  time says nothing about real-time behaviour; only an *injected* overrun (a
  test's fault injection) is a fault (FLT508).
- Paced to the wall clock: every tick whose compute time exceeds the period
  ``dt`` is a miss and is counted; ``max_consecutive`` misses in a row
  (default 20, as libfranka tolerates) is FLT509, and one tick longer than
  ``hard_bound`` (s) is FLT510 at once.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from famhri_rt.safety.faults import (FLT508_DEADLINE_INJECTED, FLT509_DEADLINE_CONSECUTIVE, FLT510_DEADLINE_HARD,
                                     Fault)


@dataclass
class DeadlineMonitor:
    """Counts misses; :meth:`check` once per tick with the tick's compute time (s)."""

    dt: float = 0.001
    paced: bool = False
    max_consecutive: int = 20
    hard_bound: float = 0.005
    missed: int = 0
    consecutive: int = 0
    history: list[int] = field(default_factory=list)

    def check(self, tick: int, compute_time: float, injected_overrun: bool = False) -> Fault | None:
        """A fault for this tick, or ``None``."""
        if not self.paced:
            if injected_overrun:
                return Fault(FLT508_DEADLINE_INJECTED, tick, {"compute_time_s": compute_time, "period_s": self.dt})
            return None
        if compute_time > self.dt or injected_overrun:
            self.missed += 1
            self.consecutive += 1
            self.history.append(tick)
        else:
            self.consecutive = 0
        if compute_time > self.hard_bound:
            return Fault(FLT510_DEADLINE_HARD, tick, {"compute_time_s": compute_time, "hard_bound_s": self.hard_bound})
        if self.consecutive >= self.max_consecutive:
            return Fault(FLT509_DEADLINE_CONSECUTIVE, tick, {"consecutive": float(self.consecutive),
                                                            "max_consecutive": float(self.max_consecutive)})
        return None
