"""Tracking error: the measured joints against the command, every tick.

The loop commands ``q_c`` (rad) at tick ``k``, the backend steps, and the
measured ``q_m`` comes back. The per-joint error ``e_k = q_m - q_c`` is
low-passed with time constant ``tau`` (s) at the period ``dt`` (s),

    f_k = f_{k-1} + (dt / tau) (e_k - f_{k-1})

and FLT522 is raised when ``max_j |f_k,j| > bound`` (rad). The update runs as one compiled call
(:mod:`~famhri_rt.safety.tracking_kernel`). The filter is the
persistence: a single noisy reading moves ``f`` by only ``dt / tau`` of
itself (sensor noise of standard deviation ``s`` leaves ``f`` with about
``s sqrt(dt / (2 tau))``, a quarter of ``s`` at ``tau`` = 10 ms), while an
error that lasts (a weak drive, a heavy push, a biased sensor) reaches
``1 - (1 - dt/tau)^n`` of itself after ``n`` ticks: a 0.05 rad bias trips the
8.5 mrad bound on the second tick, a 12 mrad push error within 15 ticks. How
the bound was measured is in docs/codes.md and docs/sim.md. A non-finite
reading is FLT522 at once. The fault carries the joint (1-based), the
filtered and the raw error of that joint, and the bound.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from famhri_rt.safety.faults import FLT522_TRACKING_ERROR, Fault
from famhri_rt.safety.tracking_kernel import TrackingKernel

#: Default bound (rad) on the low-passed ``max_j |q_m - q_c|``, and the filter's time constant (s).
TRACKING_BOUND: float = 0.0085
TRACKING_TAU: float = 0.010


@dataclass
class TrackingMonitor:
    """FLT522 when the low-passed joint error ``max_j |f_j|`` exceeds ``bound`` (rad)."""

    bound: float = TRACKING_BOUND
    tau: float = TRACKING_TAU
    dt: float = 0.001
    worst: float = 0.0
    joints: int = 7

    def __post_init__(self) -> None:
        self._alpha = min(1.0, self.dt / self.tau) if self.tau > 0 else 1.0
        self._kernel = TrackingKernel(self.joints, self._alpha)

    @property
    def filtered(self) -> np.ndarray:
        """The low-passed signed error per joint (rad)."""
        return self._kernel.f

    def check(self, tick: int, q_commanded: np.ndarray, q_measured: np.ndarray) -> Fault | None:
        """The fault of this tick, or ``None``; updates the filter and the worst filtered error."""
        k = self._kernel
        k.q_c[:] = q_commanded
        k.q_m[:] = q_measured
        err, total = k()
        f = k.f
        if not math.isfinite(total):
            return Fault(FLT522_TRACKING_ERROR, tick, {"finite": 0.0, "bound_rad": self.bound},
                         "the measured joint state is not finite")
        if err > self.worst:
            self.worst = err
        if err <= self.bound:
            return None
        j = int(np.abs(f).argmax())
        raw = float(q_measured[j] - q_commanded[j])
        return Fault(FLT522_TRACKING_ERROR, tick, {"joint": j + 1.0, "filtered_rad": float(f[j]), "error_rad": raw,
                                                   "bound_rad": self.bound})
