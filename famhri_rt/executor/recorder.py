"""What a run leaves behind: tick timing, tracking error and decimated traces.

- tick compute time (s): everything the controller does in a tick, the physics
  step excluded; wake-up lateness (s) when paced to the wall clock;
- tracking error (m): ``|p_tcp,measured - p_ref|`` at every tick of a
  contact-free transit segment (the measured TCP comes from a probe, in
  simulation MuJoCo's TCP site);
- traces every ``every`` ticks: time, commanded ``q``/``dq``, reference and
  measured TCP positions, for the PNG plots.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass
class Recorder:
    """Appends one sample per tick; cheap enough for the loop."""

    every: int = 10
    compute: list[float] = field(default_factory=list)
    lateness: list[float] = field(default_factory=list)
    tracking: list[float] = field(default_factory=list)
    t: list[float] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    dq: list[np.ndarray] = field(default_factory=list)
    ref: list[np.ndarray] = field(default_factory=list)
    tcp: list[np.ndarray] = field(default_factory=list)
    min_distance: float = float("inf")

    def tick(self, k: int, t: float, compute: float, q: np.ndarray, dq: np.ndarray, ref: np.ndarray,
             tcp: np.ndarray | None, transit: bool, d_min: float) -> None:
        """Record tick ``k`` (time ``t`` s, compute time s, command, reference, measured TCP)."""
        self.compute.append(compute)
        if d_min < self.min_distance:
            self.min_distance = d_min
        if tcp is not None and transit:
            self.tracking.append(math.dist(tcp.tolist(), ref.tolist()))  # |p_tcp - p_ref| (m)
        if k % self.every == 0:
            self.t.append(t)
            self.q.append(q.copy())
            self.dq.append(dq.copy())
            self.ref.append(ref.copy())
            self.tcp.append(ref.copy() if tcp is None else tcp.copy())

    def metrics(self) -> dict[str, float]:
        """Summary figures: tick median/p99 (us), tracking RMS/max (mm), min distance (m)."""
        c = np.asarray(self.compute) * 1e6
        e = np.asarray(self.tracking) * 1e3
        return {
            "tick_median_us": float(np.median(c)) if c.size else 0.0,
            "tick_p99_us": float(np.percentile(c, 99)) if c.size else 0.0,
            "tracking_rms_mm": float(np.sqrt(np.mean(e**2))) if e.size else 0.0,
            "tracking_max_mm": float(e.max()) if e.size else 0.0,
            "min_distance_m": float(self.min_distance) if np.isfinite(self.min_distance) else None,  # type: ignore[dict-item]
            "ticks": float(c.size),
        }
