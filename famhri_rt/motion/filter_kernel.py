"""The jerk filter's pass-through test and step as one compiled casadi function.

:class:`~famhri_rt.motion.joint_filter.JointFilter` passes the QP's velocity
``dq_qp`` (rad/s) through unchanged when, from the last commanded state
``(q, dq, ddq)`` and with ``a = (dq_qp - dq) / dt``,

    |a| <= a_max,   |a - ddq| <= j_max dt,   |dq_qp + a |a| / (2 j_max)| <= dq_max

joint by joint (the last term: the velocity can still be stopped short of its
bound); the module doc of :mod:`~famhri_rt.motion.joint_filter` states why.
This function evaluates that test (the exact one: the numpy path's cheaper
pre-test ``|dq_qp| <= dq_max - a_max^2 / (2 j_max)`` implies it) and the
pass-through step

    q' = q + (dq + dq_qp) dt / 2,    dq' = dq_qp,    ddq' = a

on one packed input ``[q, dq, ddq, dq_qp]`` (``4 n``) into one packed output
``[q', dq', ddq', pass]`` (``3 n + 1``), both read and written in place. A NaN
or an infinite entry fails the test (every comparison with NaN is false), so
such a target goes to Ruckig as before. Compiled once per ``(n, dt, limits)``
in a process (:func:`~famhri_rt.ik.compiled.compiled`).
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np

from famhri_rt.ik.compiled import bind, compiled


@lru_cache(maxsize=8)
def filter_function(dt: float, dq_max: tuple[float, ...], ddq_max: tuple[float, ...],
                    dddq_max: tuple[float, ...]) -> ca.Function:
    """The compiled pass-through function (module doc) for these bounds (rad/s, rad/s^2, rad/s^3)."""
    n = len(dq_max)
    x = ca.SX.sym("x", 4 * n)
    q, dq, ddq, target = x[:n], x[n:2 * n], x[2 * n:3 * n], x[3 * n:]
    passes = 1
    a_all = []
    for i in range(n):
        a = (target[i] - dq[i]) / dt
        stop = target[i] + a * ca.fabs(a) / (2.0 * dddq_max[i])
        ok = ca.logic_and(ca.logic_and(ca.fabs(a) <= ddq_max[i], ca.fabs(a - ddq[i]) <= dddq_max[i] * dt),
                          ca.fabs(stop) <= dq_max[i])
        passes = ca.logic_and(passes, ok)
        a_all.append(a)
    out = ca.vertcat(q + (dq + target) * (0.5 * dt), target, *a_all, passes)
    return compiled(ca.Function("jerk_filter_pass", [x], [out], ["x"], ["out"]))


class FilterKernel:
    """One bound evaluation buffer: write :attr:`x` (``[q, dq, ddq, dq_qp]``), call, read :attr:`out`."""

    def __init__(self, dt: float, dq_max: np.ndarray, ddq_max: np.ndarray, dddq_max: np.ndarray) -> None:
        self.n = len(dq_max)
        self.fn = filter_function(float(dt), tuple(map(float, dq_max)), tuple(map(float, ddq_max)),
                                  tuple(map(float, dddq_max)))
        self.x, self.out = np.zeros(4 * self.n), np.zeros(3 * self.n + 1)
        self._buf, self._eval = bind(self.fn, [self.x], [self.out])

    def __call__(self) -> bool:
        """Evaluate; True when the target passes through (then ``out[:3 n]`` is the new state)."""
        self._eval()
        return self.out[-1] == 1.0
