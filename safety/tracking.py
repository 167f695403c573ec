"""Tracking error: the measured joints against the command, every tick.

The loop commands ``q_c`` (rad) at tick ``k``, the backend steps, and the
measured ``q_m`` comes back. The joint tracking error is

    e_k = max_j |q_m,j - q_c,j|        (rad)

A drive that cannot follow (a weak joint, a heavy push), a sensor that lies
(a bias) or a frozen reading all make ``e_k`` grow; sensor noise and the
servo's normal lag do not make it persist. The monitor raises FLT522 once
``e_k > bound`` on ``persistence`` consecutive ticks (the bound and its
measurement are in docs/codes.md and docs/sim.md); a non-finite reading is
FLT522 at once. The fault carries the joint (1-based), the error and the
bound of the tick that tripped it, and the largest error of the run so far.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from famhri_rt.safety.faults import FLT522_TRACKING_ERROR, Fault

#: Default bound (rad) on ``max_j |q_m - q_c|`` and the ticks it must be exceeded in a row.
TRACKING_BOUND: float = 0.012
TRACKING_PERSISTENCE: int = 5


@dataclass
class TrackingMonitor:
    """FLT522 when ``max_j |q_m - q_c| > bound`` (rad) for ``persistence`` ticks in a row."""

    bound: float = TRACKING_BOUND
    persistence: int = TRACKING_PERSISTENCE
    over: int = 0
    worst: float = 0.0
    _e: np.ndarray = field(default_factory=lambda: np.zeros(7), repr=False)

    def check(self, tick: int, q_commanded: np.ndarray, q_measured: np.ndarray) -> Fault | None:
        """The fault of this tick, or ``None``; updates the persistence count and the worst error."""
        e = self._e
        np.subtract(q_measured, q_commanded, out=e)
        np.abs(e, out=e)
        err = float(e.max())
        if not math.isfinite(err):
            return Fault(FLT522_TRACKING_ERROR, tick, {"finite": 0.0, "bound_rad": self.bound},
                         "the measured joint state is not finite")
        if err > self.worst:
            self.worst = err
        if err <= self.bound:
            self.over = 0
            return None
        self.over += 1
        if self.over < self.persistence:
            return None
        j = int(e.argmax())
        return Fault(FLT522_TRACKING_ERROR, tick, {"joint": j + 1.0, "error_rad": err, "bound_rad": self.bound,
                                                   "ticks_over": float(self.over), "worst_rad": self.worst})
