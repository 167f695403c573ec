"""The joint monitor's per-tick pass test as one compiled casadi function.

:class:`~famhri_rt.safety.monitors.JointMonitor` checks each commanded ``(q, dq)`` (rad, rad/s) against the
arm's table, with ``dq_p``, ``ddq_p`` the previous command's velocity and acceleration and ``dt`` (s) the
period:

    ddq = (dq - dq_p) / dt,          dddq = (ddq - ddq_p) / dt   (0 while ``ddq_p`` is unknown),
    |q - q_c| <= h,   |dq| <= dq_max s,   |ddq| <= ddq_max s,   |dddq| <= dddq_max s,

with ``q_c``, ``h`` the centre and half-width of the position range widened by ``tol`` and narrowed by
``1e-9`` rad, and ``s = 1 + tol``; an arm with a position-dependent speed bound
(:class:`~famhri_rt.safety.limits.VelocityEnvelope`) also needs

    dq_lower(q) s <= dq <= dq_upper(q) s,
    dq_upper(q) = min(dq_max, max(0, sqrt(max(0, 2 decel (q_max - q))) - offset)),
    dq_lower(q) = max(-dq_max, min(0, offset - sqrt(max(0, 2 decel (q - q_min))))).

This function evaluates all of it on one packed input ``[q, dq, dq_p, ddq_p, known]`` (``4 n + 1``;
``known`` is 1 when ``ddq_p`` is) into ``[ddq, pass]`` (``n + 1``), read and written in place: the same
arithmetic, in the same order, as the numpy path, so it passes exactly what that path passes. A NaN fails
it (a comparison with NaN is false). Only a passing command is decided here; any other goes to the
monitor's joint-by-joint checks, which name the violation. Compiled once per table in a process
(:func:`~famhri_rt.ik.compiled.compiled`).
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np

from famhri_rt.ik.compiled import bind, compiled


@lru_cache(maxsize=8)
def monitor_function(dt: float, centre: tuple[float, ...], bound: tuple[tuple[float, ...], ...],
                     envelope: tuple[tuple[float, ...], ...] | None) -> ca.Function:
    """The compiled pass test (module doc). ``bound`` holds the four rows ``(h, dq_max s, ddq_max s, dddq_max
    s)``; ``envelope`` is ``(q_min, q_max, dq_max, 2 decel, offset, s)`` per joint, or None."""
    n = len(centre)
    x = ca.SX.sym("x", 4 * n + 1)
    q, dq, dq_p, ddq_p, known = x[:n], x[n:2 * n], x[2 * n:3 * n], x[3 * n:4 * n], x[4 * n]
    passes = 1
    ddq_all = []
    for i in range(n):
        ddq = (dq[i] - dq_p[i]) / dt
        dddq = ca.if_else(known == 1, (ddq - ddq_p[i]) / dt, 0.0)
        ok = ca.logic_and(ca.logic_and(ca.fabs(q[i] - centre[i]) <= bound[0][i], ca.fabs(dq[i]) <= bound[1][i]),
                          ca.logic_and(ca.fabs(ddq) <= bound[2][i], ca.fabs(dddq) <= bound[3][i]))
        if envelope is not None:
            q_min, q_max, dq_max, two_decel, offset, s = (row[i] for row in envelope)
            up = ca.fmin(dq_max, ca.fmax(0.0, ca.sqrt(ca.fmax(0.0, two_decel * (q_max - q[i]))) - offset))
            lo = ca.fmax(-dq_max, ca.fmin(0.0, offset - ca.sqrt(ca.fmax(0.0, two_decel * (q[i] - q_min)))))
            ok = ca.logic_and(ok, ca.logic_and(dq[i] <= up * s, dq[i] >= lo * s))
        passes = ca.logic_and(passes, ok)
        ddq_all.append(ddq)
    return compiled(ca.Function("joint_monitor_pass", [x], [ca.vertcat(*ddq_all, passes)], ["x"], ["out"]))


class MonitorKernel:
    """One evaluation buffer: write :attr:`x` (``[q, dq, dq_p, ddq_p, known]``), call, read :attr:`out`."""

    def __init__(self, dt: float, centre: np.ndarray, bound: np.ndarray,
                 envelope: tuple[np.ndarray, ...] | None) -> None:
        self.n = n = len(centre)
        env = None if envelope is None else tuple(tuple(map(float, np.broadcast_to(r, (n,)))) for r in envelope)
        self.fn = monitor_function(float(dt), tuple(map(float, centre)),
                                   tuple(tuple(map(float, row)) for row in bound), env)
        self.x, self.out = np.zeros(4 * n + 1), np.zeros(n + 1)
        self._buf, self._eval = bind(self.fn, [self.x], [self.out])

    def __call__(self) -> bool:
        """Evaluate; True when the command passes every bound (then ``out[:n]`` is its ``ddq``)."""
        self._eval()
        return self.out[-1] == 1.0
