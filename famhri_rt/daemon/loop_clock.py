"""The control loop's clock: wall-clock pacing on one time line for idle and run ticks.

Tick ``n`` is due at ``t0 + n dt`` (s). :meth:`LoopClock.wait` sleeps until the next deadline (a coarse
``sleep`` to 150 us before it, then a spin) and returns the wake-up lateness (s, >= 0). A wake-up more than a
period late moves the grid by the periods it missed instead of running them back to back: one stall counts
once. It never raises.
"""

from __future__ import annotations

import time


class LoopClock:
    """Wall-clock pacing with its own tick counter: :meth:`wait` sleeps until ``t0 + (n + 1) dt``.

    The executor's ``wait(k)`` interface; ``k`` is ignored, so idle and run
    ticks share one time line. A wake-up past its deadline is late by the
    difference (s); the next deadline stays on the grid (no drift). A wake-up
    more than a whole period late moves the grid by the periods it missed
    (they are gone, as a dropped packet to the arm is), instead of running
    them back to back: one stall counts as one missed deadline.
    """

    paced = True

    def __init__(self, dt: float) -> None:
        self.dt = dt
        self.start()

    def start(self) -> None:
        """Restart the time line now (after a scene rebuild)."""
        self.t0, self.n = time.perf_counter(), 0

    def wait(self, k: int = 0) -> float:
        """Wait for the next period; returns the wake-up lateness (s)."""
        self.n += 1
        deadline = self.t0 + self.n * self.dt
        remaining = deadline - time.perf_counter()
        if remaining > 2e-4:
            time.sleep(remaining - 1.5e-4)
        while time.perf_counter() < deadline:
            pass
        late = max(0.0, time.perf_counter() - deadline)
        if late > self.dt:
            self.t0 += (late // self.dt) * self.dt
        return late
