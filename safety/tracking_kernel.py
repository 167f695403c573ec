"""The tracking monitor's per-tick filter update as one compiled casadi function.

:class:`~famhri_rt.safety.tracking.TrackingMonitor` low-passes the joint error ``e = q_m - q_c`` (rad) with
``alpha = dt / tau``:

    f' = f + alpha ((q_m - q_c) - f),        err = max_j |f'_j|,

the same operations, in the same order, as its numpy form. This function evaluates it on one packed input
``[q_c, q_m, f]`` (``3 n``) into ``[f', err, sum_j f'_j]`` (``n + 2``), read and written in place. The sum
carries a NaN or an infinity of any joint (``err`` may not: C's ``fmax`` drops a NaN), so the monitor tests
the sum for finiteness. Compiled once per ``(n, alpha)`` in a process
(:func:`~famhri_rt.ik.compiled.compiled`).
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np

from famhri_rt.ik.compiled import bind, compiled


@lru_cache(maxsize=8)
def tracking_function(n: int, alpha: float) -> ca.Function:
    """The compiled filter update (module doc) for ``n`` joints and the gain ``alpha`` (dimensionless)."""
    x = ca.SX.sym("x", 3 * n)
    q_c, q_m, f = x[:n], x[n:2 * n], x[2 * n:]
    f_new = [f[i] + alpha * ((q_m[i] - q_c[i]) - f[i]) for i in range(n)]
    err = ca.fabs(f_new[0])
    for v in f_new[1:]:
        err = ca.fmax(err, ca.fabs(v))
    total = f_new[0]
    for v in f_new[1:]:
        total = total + v
    return compiled(ca.Function("tracking_update", [x], [ca.vertcat(*f_new, err, total)], ["x"], ["out"]))


class TrackingKernel:
    """One evaluation buffer: write :attr:`q_c`, :attr:`q_m` (views of the input), call; ``f`` is kept."""

    def __init__(self, n: int, alpha: float) -> None:
        self.n = n
        self.x, self.out = np.zeros(3 * n), np.zeros(n + 2)
        self.q_c, self.q_m, self.f = self.x[:n], self.x[n:2 * n], self.x[2 * n:]
        self._buf, self._eval = bind(tracking_function(n, float(alpha)), [self.x], [self.out])

    def __call__(self) -> tuple[float, float]:
        """Update ``f``; returns ``(err, sum)`` (rad)."""
        self._eval()
        out, n = self.out, self.n
        self.f[:] = out[:n]
        return float(out[n]), float(out[n + 1])
