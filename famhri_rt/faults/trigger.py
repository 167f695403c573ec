"""The tick hook that waits for a case's moment and injects its fault once.

Installed in ``Executor.on_tick``: after every control tick ``k`` it reads
the executor's current segment, maps it to a moment (:func:`.moments.moment_of`)
and counts the ticks spent in the case's moment; at the chosen count (and once
the fault type's readiness test passes) it injects, records the tick, the
object held then, and starts the stop log's contact watch. An injection that
cannot be made (a hook the executor lacks) is kept as ``error`` and the run
goes on unbroken. Never raises.
"""

from __future__ import annotations

from .catalog import OFFSET_TICKS, FaultType
from .context import FaultContext
from .moments import moment_of


class MomentTrigger:
    """Inject ``fault`` after ``offset`` ticks inside ``moment``."""

    def __init__(self, ctx: FaultContext, fault: FaultType, moment: str) -> None:
        self.ctx, self.fault, self.moment = ctx, fault, moment
        base = OFFSET_TICKS[moment]
        self.offset = int(ctx.rng.integers(1, 2 * base + 1)) if fault.random_tick else base
        self.count = 0
        self.error: str | None = None

    def __call__(self, k: int) -> None:
        ctx = self.ctx
        if ctx.injected_tick is not None or self.error is not None:
            return
        ex = ctx.executor
        if moment_of(ex.segment) != self.moment:
            return
        self.count += 1
        if self.count < self.offset or (self.fault.ready is not None and not self.fault.ready(ctx)):
            return
        seg = ex.segment
        ctx.held_at_injection = (seg.holding if seg is not None else None) or ex.held
        try:
            self.fault.inject(ctx)
        except Exception as exc:  # a missing hook: the case reports it, the run is not broken
            self.error = f"{type(exc).__name__}: {exc}"
            return
        ctx.injected_tick = k
        ctx.log.watch_from = k
