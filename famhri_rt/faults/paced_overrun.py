"""A scripted overrun on a loop the robot paces: the deadline rule's simulated-time report, kept for it.

The executor's :class:`~famhri_rt.safety.deadline.DeadlineMonitor` has two rules. In simulated time every
overrun was put there on purpose, so a scripted run of misses that ends on time before
``max_consecutive`` ticks is FLT508 at the tick that ended it. Paced (``ExecutorConfig.paced``, as on the
Franka), a miss is only counted: ``max_consecutive`` in a row is FLT509 and one tick's compute above
``hard_bound`` is FLT510, but a single miss is no fault (libfranka extrapolates a lost command; 20 in a row
abort). So on the Franka the campaign's ``single_overrun`` (one tick scripted to ``1.5 dt``) would pass
unreported while the other two deadline faults behave as in simulation.

:func:`report_scripted_runs` wraps the executor's monitor for the rest of the run in
:class:`ScriptedRunReport`: every tick is judged by the inner (paced) rule exactly as before, measured
compute included, and *in addition* a run of scripted misses (ticks whose scripted compute time exceeds
``dt``) that ends, at the first tick that has no scripted time, without the inner rule having reported
anything is FLT508 at that tick, with ``misses`` and ``first_tick`` as in simulated time. Only scripted
ticks can start such a run, so nothing measured is judged differently. The scripted times themselves
never sleep: the robot sees no late command (``docs/faults.md``, "On the Franka"). Never raises.
"""

from __future__ import annotations

from typing import Any

from famhri_rt.safety.faults import FLT508_DEADLINE_INJECTED, Fault


class ScriptedRunReport:
    """The deadline monitor ``inner`` plus FLT508 when a scripted run of misses ends (module docstring)."""

    def __init__(self, inner: Any) -> None:
        self.inner = inner
        self.run = 0  # scripted misses in a row so far
        self.first = -1  # tick of the run's first scripted miss

    def __getattr__(self, name: str) -> Any:  # missed, consecutive, history, dt, ...: the inner monitor's
        return getattr(self.inner, name)

    def check(self, tick: int, compute_time: float, injected_overrun: bool = False,
              scripted: float | None = None) -> Fault | None:
        """The inner rule's fault for this tick, else FLT508 if a scripted run of misses just ended."""
        fault = self.inner.check(tick, compute_time, injected_overrun, scripted)
        if scripted is not None:
            if scripted > self.inner.dt:
                self.first = tick if self.run == 0 else self.first
                self.run += 1
            return fault
        if fault is None and self.run:
            fault = Fault(FLT508_DEADLINE_INJECTED, tick, {"misses": float(self.run), "first_tick": float(self.first),
                                                          "period_s": self.inner.dt})
        self.run = 0
        return fault


def report_scripted_runs(executor: Any) -> bool:
    """Wrap ``executor.deadline`` in :class:`ScriptedRunReport` when the loop is paced (once per run);
    returns whether it did. Simulated time needs nothing: its own rule already reports such a run."""
    monitor = getattr(executor, "deadline", None)
    if monitor is None or isinstance(monitor, ScriptedRunReport) or not getattr(monitor, "paced", False):
        return False
    executor.deadline = ScriptedRunReport(monitor)
    return True
