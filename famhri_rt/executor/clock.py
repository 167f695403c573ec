"""Pacing of the loop: simulated time (as fast as possible) or the wall clock.

:class:`WallClock` sleeps until each period's deadline ``t0 + k dt`` and
measures the wake-up lateness; a tick whose compute time exceeds ``dt`` is a
missed deadline (the deadline monitor counts them). :class:`SimClock` never
waits: simulated time advances by the backend's step.
"""

from __future__ import annotations

import time


class SimClock:
    """No waiting; lateness is always 0."""

    paced = False

    def start(self) -> None:
        """Begin the run."""

    def wait(self, k: int) -> float:
        """Return at once (lateness 0 s)."""
        return 0.0


class WallClock:
    """Sleep until ``t0 + k dt``; returns how late the wake-up was (s)."""

    paced = True

    def __init__(self, dt: float) -> None:
        self.dt = dt
        self.t0 = time.perf_counter()

    def start(self) -> None:
        """Reset the time origin."""
        self.t0 = time.perf_counter()

    def wait(self, k: int) -> float:
        """Wait for the start of period ``k + 1``."""
        deadline = self.t0 + (k + 1) * self.dt
        remaining = deadline - time.perf_counter()
        if remaining > 2e-4:
            time.sleep(remaining - 1e-4)
        while time.perf_counter() < deadline:
            pass
        return max(0.0, time.perf_counter() - deadline)
