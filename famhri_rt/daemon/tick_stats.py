"""Statistics of the control loop: wake-up lateness, compute time and missed deadlines.

For tick ``k`` paced to the wall clock with period ``dt`` (1 ms):

- *lateness* ``l_k`` = wake-up time - deadline ``t0 + k dt`` (>= 0);
- *compute* ``c_k`` = the controller's work in the tick, the physics step
  (the hardware's stand-in) excluded;
- a *missed deadline*: ``l_k + c_k > dt``.

Both are kept as histograms of 1 us bins up to :data:`MAX_US` (longer values
land in the last bin, their maximum kept exactly), over the daemon's life and
over the last second, for all ticks and apart for ticks during a pour
(flag :data:`~.shared.F_POUR`). Percentiles come from the histograms.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from .shared import F_POUR

#: Histogram range (us).
MAX_US = 50_000
#: Seconds between two computations of the life-long figures (:meth:`TickStats.summary`).
SUMMARY_EVERY = 0.1


class _Hist:
    """Lateness and compute histograms of one tick class."""

    def __init__(self, dt: float) -> None:
        self.dt = dt
        self.late = np.zeros(MAX_US + 1, dtype=np.int64)
        self.comp = np.zeros(MAX_US + 1, dtype=np.int64)
        self.count = self.missed = 0
        self.late_max = self.comp_max = 0.0

    def add(self, late_s: np.ndarray, comp_s: np.ndarray) -> None:
        if late_s.size == 0:
            return
        lu, cu = late_s * 1e6, comp_s * 1e6
        np.add.at(self.late, np.clip(lu.astype(np.int64), 0, MAX_US), 1)
        np.add.at(self.comp, np.clip(cu.astype(np.int64), 0, MAX_US), 1)
        self.count += int(late_s.size)
        self.missed += int(np.count_nonzero(late_s + comp_s > self.dt))
        self.late_max = max(self.late_max, float(lu.max()))
        self.comp_max = max(self.comp_max, float(cu.max()))

    @staticmethod
    def _pct(h: np.ndarray, qs: tuple[float, ...]) -> list[float]:
        """The percentiles ``qs`` (%) of histogram ``h`` (one cumulative sum for all)."""
        c = np.cumsum(h)
        n = int(c[-1])
        if n == 0:
            return [0.0] * len(qs)
        return [float(np.searchsorted(c, q / 100.0 * n, side="left")) for q in qs]

    def figures(self) -> dict[str, Any]:
        (l50, l99), (c50, c99) = self._pct(self.late, (50, 99)), self._pct(self.comp, (50, 99))
        return {"count": self.count, "lateness_p50_us": l50, "lateness_p99_us": l99,
                "lateness_max_us": round(self.late_max, 1), "missed_deadlines": self.missed,
                "tick_p50_us": c50, "tick_p99_us": c99, "tick_max_us": round(self.comp_max, 1)}


class TickStats:
    """Life-long and last-second figures, all ticks and pour ticks apart; :meth:`add` with tick-ring rows.

    :meth:`summary` is what ``GET /status`` shows, polled up to 100 times a second: its percentiles (four
    cumulative sums over histograms of :data:`MAX_US` bins) are recomputed only when ticks were added and
    at most every :data:`SUMMARY_EVERY` s, so the figures are at most that old."""

    def __init__(self, dt: float = 0.001) -> None:
        self.dt = dt
        self.all, self.pour = _Hist(dt), _Hist(dt)
        self._window_all, self._window_pour = _Hist(dt), _Hist(dt)
        self._summary: dict[str, Any] | None = None
        self._summary_count, self._summary_t = -1, -np.inf

    def add(self, rows: np.ndarray) -> None:
        """Count tick rows (columns of :data:`~.shared.COLUMNS`)."""
        late, comp = rows[:, 2], rows[:, 3]
        pour = (rows[:, 4].astype(np.int64) & F_POUR) != 0
        for h in (self.all, self._window_all):
            h.add(late, comp)
        for h in (self.pour, self._window_pour):
            h.add(late[pour], comp[pour])

    def summary(self) -> dict[str, Any]:
        """Figures over the daemon's life (``pour``: the ticks during a pour); see the class docstring."""
        now = time.monotonic()
        if self._summary is None or (self.all.count != self._summary_count and now - self._summary_t >= SUMMARY_EVERY):
            count = self.all.count
            self._summary = {**self.all.figures(), "pour": self.pour.figures()}
            self._summary_count, self._summary_t = count, now
        return self._summary

    def window(self) -> dict[str, Any]:
        """Figures since the last call (the once-a-second event), then a new window."""
        out = {**self._window_all.figures(), "pour": self._window_pour.figures()}
        self._window_all, self._window_pour = _Hist(self.dt), _Hist(self.dt)
        return out
