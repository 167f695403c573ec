"""Joint-space jerk filter between the diff-IK QP and the arm.

The QP returns a joint velocity ``dq_qp`` (rad/s) each tick; its acceleration
rows bound ``|dq_qp - dq_prev| / dt`` but not the jerk, and solver noise shows
in finite differences at 1 kHz. What the arm receives must satisfy

    |dq| <= f_v dq_max,   |ddq| <= f_a ddq_max,   |dddq| <= f_j dddq_max

(Panda table times safety factors) in finite differences at ``dt``.

Each tick the filter first checks whether taking the QP's velocity as it is
respects those bounds from the last commanded state ``(q, dq, ddq)``: the
implied acceleration ``a = (dq_qp - dq) / dt`` and jerk ``(a - ddq) / dt`` are
within bounds, and the velocity can still be stopped short of its bound with
the jerk available, ``|dq_qp + a |a| / (2 j)| <= dq_max``. Then it passes the
command through unchanged (the common case: a smooth reference gives QP output
far below these bounds), integrating ``q += (dq + dq_qp) dt / 2``. Otherwise it
runs one period of Ruckig in velocity control from ``(q, dq, ddq)`` toward
``dq_qp`` and the QP's acceleration (clipped), which is jerk-limited by
construction and handles states near the velocity bound. A time-optimal
Ruckig step used as a tracker on *every* tick would lag a moving target and
chatter at the acceleration bound inside the QP's feedback loop (seen on the
circle test), hence the pass-through.

The pass-through test is one comparison ``|x| <= b`` on a ``(3, n)`` array of
the acceleration, the jerk and the stopping velocity against limits computed
once (a NaN or an infinite ``dq_qp`` fails it, so it also stands for the
finiteness check). It is tried first with the third row replaced by ``|dq_qp| <= v_safe
= dq_max - a_max^2 / (2 j)`` (less 1e-9 rad/s for rounding): with
``|a| <= a_max`` the stopping velocity is at most ``|dq_qp| + a_max^2 / (2 j)``,
so passing that test implies passing the exact one, and the stopping velocity
is only computed when the arm moves within ``a_max^2 / (2 j)`` (0.02-0.06
rad/s) of its velocity bound. By default the exact test and the pass-through
step run compiled (:mod:`~famhri_rt.motion.filter_kernel`: one call on the
packed state instead of a dozen numpy calls); ``use_kernel=False`` keeps the
numpy test, and both give the same commands.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import ruckig

from famhri_rt.motion.filter_kernel import FilterKernel
from famhri_rt.motion.joint_limits import ScaledJointLimits


@dataclass(frozen=True)
class JointCommandState:
    """Commanded joint state: ``q`` (rad), ``dq`` (rad/s), ``ddq`` (rad/s^2)."""

    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray


class JointFilter:
    """7-DoF jerk limiter; one :meth:`step` per control period ``dt`` (s)."""

    def __init__(self, q0: np.ndarray, dt: float = 0.001, limits: ScaledJointLimits | None = None,
                 use_kernel: bool = True) -> None:
        self.dt, self.limits = dt, limits or ScaledJointLimits()
        n = len(q0)
        self._otg = ruckig.Ruckig(n, dt)
        self._ip = ruckig.InputParameter(n)
        self._op = ruckig.OutputParameter(n)
        self._ip.control_interface = ruckig.ControlInterface.Velocity
        self._ip.max_velocity = self.limits.dq_max.tolist()
        self._ip.max_acceleration = self.limits.ddq_max.tolist()
        self._ip.max_jerk = self.limits.dddq_max.tolist()
        self.result = ruckig.Result.Finished
        self.active = False
        self._vmax, self._amax, self._jmax = self.limits.dq_max, self.limits.ddq_max, self.limits.dddq_max
        self._jdt, self._two_j, self._half_dt = self._jmax * dt, 2.0 * self._jmax, 0.5 * dt
        self._n = n
        self._x = np.zeros((3, n))  # rows: a, a - ddq, dq + a |a| / (2 j) (or dq_qp for the first test)
        self._abs = np.zeros((3, n))
        self._within = np.zeros((3, n), dtype=bool)
        self._bound = np.stack([self._amax, self._jdt, self._vmax])
        self._bound_safe = np.stack([self._amax, self._jdt, self._vmax - self._amax**2 / self._two_j - 1e-9])
        self._kernel = FilterKernel(dt, self._vmax, self._amax, self._jmax) if use_kernel else None
        self.reset(q0)

    def reset(self, q: np.ndarray, dq: np.ndarray | None = None, ddq: np.ndarray | None = None) -> None:
        """Re-seed from a commanded state (zeros by default)."""
        n = len(q)
        dq = np.zeros(n) if dq is None else np.asarray(dq, dtype=float)
        ddq = np.zeros(n) if ddq is None else np.asarray(ddq, dtype=float)
        self.state = JointCommandState(np.array(q, dtype=float), dq.copy(), ddq.copy())

    @property
    def failed(self) -> bool:
        """True when the last Ruckig call returned an error (the state was held)."""
        return int(self.result) < 0

    def step(self, dq_target: np.ndarray) -> JointCommandState:
        """The next commanded state, as close to ``dq_target`` (rad/s) as the bounds allow."""
        kern = self._kernel
        if kern is not None:  # the same test and pass-through step, compiled (filter_kernel)
            s, n = self.state, self._n
            np.concatenate((s.q, s.dq, s.ddq, dq_target), out=kern.x)
            if kern():
                self.active, self.result = False, ruckig.Result.Working
                new = kern.out[:3 * n].copy()  # the state's three arrays: views of one fresh copy
                self.state = JointCommandState(new[:n], new[n:2 * n], new[2 * n:])
                return self.state
            return self._ruckig_step(s, dq_target)
        s, vmax, x, y = self.state, self._vmax, self._x, self._abs
        a = np.subtract(dq_target, s.dq, out=x[0])
        a /= self.dt
        np.subtract(a, s.ddq, out=x[1])
        x[2] = dq_target
        within = self._within
        np.less_equal(np.abs(x, out=y), self._bound_safe, out=within)
        passes = np.count_nonzero(within) == within.size
        if not passes:  # the exact test: the stopping velocity dq_qp + a |a| / (2 j) in row 2
            np.multiply(a, y[0], out=x[2])
            x[2] /= self._two_j
            x[2] += dq_target
            np.abs(x[2], out=y[2])
            np.less_equal(y, self._bound, out=within)
            passes = np.count_nonzero(within) == within.size
        if passes:
            self.active, self.result = False, ruckig.Result.Working
            self.state = JointCommandState(s.q + (s.dq + dq_target) * self._half_dt, np.array(dq_target, dtype=float),
                                           a.copy())
            return self.state
        return self._ruckig_step(s, dq_target)

    def _ruckig_step(self, s: JointCommandState, dq_target: np.ndarray) -> JointCommandState:
        """One period of Ruckig in velocity control toward ``dq_target`` (clipped to the bound)."""
        vmax = self._vmax
        self.active = True
        if math.isfinite(sum(dq_target.tolist())):
            target = np.minimum(np.maximum(dq_target, -vmax), vmax)  # clip to +-vmax
        else:
            target = np.clip(np.nan_to_num(dq_target), -vmax, vmax)
        ip = self._ip
        ip.current_position, ip.current_velocity, ip.current_acceleration = s.q.tolist(), s.dq.tolist(), s.ddq.tolist()
        ip.target_velocity = target.tolist()
        # reach the QP's velocity and stop accelerating there: a non-zero target acceleration (the step's
        # finite difference, clipped) makes the filter overshoot every tick and, inside the QP's feedback
        # loop, diverge
        ip.target_acceleration = [0.0] * len(target)
        self.result = self._otg.update(ip, self._op)
        if int(self.result) < 0:
            return self.state
        o = self._op
        self.state = JointCommandState(np.array(o.new_position), np.array(o.new_velocity), np.array(o.new_acceleration))
        return self.state
