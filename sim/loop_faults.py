"""Fault injection into the control loop itself: solver, command, timing, perception.

The physical faults are in :mod:`.faults`; these break the software around
the arm, each at a chosen tick, through the executor's injection points
(:class:`famhri_rt.executor.injection.LoopInjection`), so that the normal
detection path reports them:

* :func:`fail_qp`: the diff-IK result of tick ``k`` counts as failed -> FLT511;
* :func:`non_finite_command`: tick ``k``'s command carries a NaN -> FLT512;
* :func:`script_overrun`: a compute-time script for the deadline rule, judged
  in simulated time: ``single`` (one tick of 1.5 periods) -> FLT508,
  ``consecutive`` (``max_consecutive_misses`` ticks of 1.5 periods) -> FLT509,
  ``hard`` (one tick of twice the hard bound) -> FLT510;
* :class:`PerceptionDropout`: a perception channel that stops delivering new
  scenes (it hands back the last one) from a chosen tick for a chosen time
  -> FLT525 once that is longer than ``scene_max_age`` while the arm moves.
"""

from __future__ import annotations

from typing import Literal

from famhri_rt.dsl.scene import Scene
from famhri_rt.executor.channels import Perception
from famhri_rt.executor.executor import Executor

OverrunKind = Literal["single", "consecutive", "hard"]


def fail_qp(executor: Executor, tick: int) -> None:
    """The QP of ``tick`` fails (FLT511 at that tick)."""
    executor.inject.qp_fail_ticks.add(int(tick))


def non_finite_command(executor: Executor, tick: int) -> None:
    """The command of ``tick`` is not finite (FLT512 at that tick)."""
    executor.inject.non_finite_ticks.add(int(tick))


def overrun_script(kind: OverrunKind, tick: int, dt: float = 0.001, max_consecutive: int = 20,
                   hard_bound: float = 0.005) -> dict[int, float]:
    """Compute times (s) per tick from ``tick`` on that reach the deadline rule's ``kind`` outcome."""
    if kind == "single":
        return {tick: 1.5 * dt}
    if kind == "consecutive":
        return {tick + i: 1.5 * dt for i in range(max_consecutive)}
    if kind == "hard":
        return {tick: 2.0 * hard_bound}
    raise ValueError(f"overrun kind must be single, consecutive or hard, got {kind!r}")


def script_overrun(executor: Executor, kind: OverrunKind, tick: int) -> dict[int, float]:
    """Install :func:`overrun_script` for the executor's deadline settings; returns the script."""
    c = executor.cfg
    script = overrun_script(kind, tick, c.dt, c.max_consecutive_misses, c.hard_bound)
    executor.inject.compute_times.update(script)
    return script


class PerceptionDropout:
    """Wraps a perception channel; between :meth:`drop` and :meth:`resume` no new scene arrives.

    During a dropout :meth:`latest` returns the very scene object it returned
    last (what a camera pipeline that stopped delivering hands out), which the
    executor counts as nothing new. ``drop(duration_ticks=n)`` resumes by
    itself after ``n`` calls to :meth:`tick` (hook it into ``on_tick``).
    """

    def __init__(self, inner: Perception) -> None:
        self.inner = inner
        self._last: Scene | None = None
        self.dropped = False
        self._left: int | None = None

    def latest(self) -> Scene:
        """A new scene from the inner channel, or the last one while dropped out."""
        if self.dropped and self._last is not None:
            return self._last
        self._last = self.inner.latest()
        return self._last

    def drop(self, duration_ticks: int | None = None) -> None:
        """Stop delivering (for ``duration_ticks`` ticks, or until :meth:`resume`)."""
        self.dropped, self._left = True, duration_ticks

    def resume(self) -> None:
        """Deliver new scenes again."""
        self.dropped, self._left = False, None

    def tick(self, k: int) -> None:
        """Count down a timed dropout (an ``on_tick`` hook)."""
        if self._left is not None:
            self._left -= 1
            if self._left <= 0:
                self.resume()
