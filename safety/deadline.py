"""The deadline rule of the control loop.

- Simulated time (``paced=False``): ticks run as fast as possible, so compute
  time says nothing about real-time behaviour; only *injected* overruns (a
  test's or the fault campaign's) count:
  an injected overrun flag is FLT508 at once; a *scripted* compute time
  (s) is judged by the paced rule below, except that a run of misses that
  ends (the next tick is on time) before reaching ``max_consecutive`` is
  FLT508 at the tick that ended it: in simulated time every overrun was put
  there on purpose, so even a single one must show.
- Paced to the wall clock: every tick whose compute time exceeds the period
  ``dt`` is a miss and is counted; ``max_consecutive`` misses in a row
  (default 20, as libfranka tolerates) is FLT509, and one tick longer than
  ``hard_bound`` (s) is FLT510 at once.

So in simulated time a script reaches each outcome deterministically: one
tick of ``1.5 dt`` gives FLT508, ``max_consecutive`` ticks of ``1.5 dt`` give
FLT509, one tick above ``hard_bound`` gives FLT510.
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

    def check(self, tick: int, compute_time: float, injected_overrun: bool = False,
              scripted: float | None = None) -> Fault | None:
        """A fault for this tick, or ``None``; ``scripted`` (s) replaces the measured compute time."""
        if not self.paced and scripted is None:
            if injected_overrun:
                return Fault(FLT508_DEADLINE_INJECTED, tick, {"compute_time_s": compute_time, "period_s": self.dt})
            if self.consecutive:  # a scripted run of misses ended on time
                n, self.consecutive = self.consecutive, 0
                return Fault(FLT508_DEADLINE_INJECTED, tick, {"misses": float(n), "first_tick": float(tick - n),
                                                             "period_s": self.dt})
            return None
        c = compute_time if scripted is None else scripted
        if c > self.dt or injected_overrun:
            self.missed += 1
            self.consecutive += 1
            self.history.append(tick)
        elif not self.paced and self.consecutive:
            return self.check(tick, c)  # the scripted run ended: FLT508 as above
        else:
            self.consecutive = 0
        if c > self.hard_bound:
            return Fault(FLT510_DEADLINE_HARD, tick, {"compute_time_s": c, "hard_bound_s": self.hard_bound})
        if self.consecutive >= self.max_consecutive:
            return Fault(FLT509_DEADLINE_CONSECUTIVE, tick, {"consecutive": float(self.consecutive),
                                                            "max_consecutive": float(self.max_consecutive)})
        return None
