"""Per-tick checks of what the arm is commanded, against the Panda table.

The joint monitor keeps the last commanded velocities and derives, by finite
differences at the control period ``dt`` (s),

    ddq_k = (dq_k - dq_{k-1}) / dt,      dddq_k = (ddq_k - ddq_{k-1}) / dt,

then checks ``q_min <= q <= q_max``, ``|dq| <= dq_max``, ``|ddq| <= ddq_max`` and
``|dddq| <= dddq_max`` joint by joint (a relative tolerance ``tol`` absorbs
rounding). Jerk is checked from the third command on, acceleration from the
second (the first difference needs a previous command; the monitor is seeded
with the state at rest). The Cartesian checks bound the TCP speed ``|v|``
(m/s) and keep the TCP inside the workspace box; the distance check flags a
proxy distance below ``d_min`` (m). Each violation is a :class:`Fault` carrying
the joint index, the value and the limit; the first violated check per call is
returned (the loop stops on any of them).

Per tick the joint monitor first decides whether the command passes every bound, in one compiled call
(:mod:`~famhri_rt.safety.monitor_kernel`): all four rows ``|x| <= b`` of ``q - q_c``, ``dq``, ``ddq``,
``dddq`` (``q_c`` the centre of the position range, its half-width tightened by ``1e-9`` rad so that this
test never passes a command the joint-by-joint checks would flag; a NaN fails it) and, for an arm with a
position-dependent speed bound (the FR3's :class:`~famhri_rt.safety.limits.VelocityEnvelope`),
``dq_lower(q) <= dq <= dq_upper(q)`` too (FLT502, ``"envelope": 1``). Only when it fails do the
joint-by-joint checks run to name the first violation. The history (the previous ``dq`` and ``ddq``) lives
in the kernel's input buffer, so a passing call copies two rows and allocates nothing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from famhri_rt.safety.faults import (FLT501_JOINT_POSITION, FLT502_JOINT_VELOCITY, FLT503_JOINT_ACCELERATION,
                                     FLT504_JOINT_JERK, FLT505_CARTESIAN_SPEED, FLT506_WORKSPACE,
                                     FLT507_MIN_DISTANCE, FLT512_NON_FINITE, Fault)
from famhri_rt.safety.limits import PANDA, JointLimits, VelocityEnvelope
from famhri_rt.safety.monitor_kernel import MonitorKernel


def _first_over(value: np.ndarray, limit: np.ndarray) -> int:
    over = np.flatnonzero(np.abs(value) > limit)
    return int(over[0]) if over.size else -1


@dataclass
class JointMonitor:
    """Finite-difference limit checks of the commanded ``(q, dq)`` stream."""

    dt: float = 0.001
    limits: JointLimits = PANDA
    tol: float = 1e-6
    envelope: VelocityEnvelope | None = None

    def __post_init__(self) -> None:
        lim, s = self.limits, 1.0 + self.tol
        lo, hi = lim.q_min - self.tol, lim.q_max + self.tol
        bound = np.stack([0.5 * (hi - lo) - 1e-9, lim.dq_max * s, lim.ddq_max * s, lim.dddq_max * s])
        env = self.envelope
        rows = None if env is None else (lim.q_min, lim.q_max, lim.dq_max, 2.0 * env.decel, env.offset, s)
        self._kernel = k = MonitorKernel(self.dt, 0.5 * (lo + hi), bound, rows)
        n = k.n
        self._q, self._dq, self._dq_p, self._ddq_p = k.x[:n], k.x[n:2 * n], k.x[2 * n:3 * n], k.x[3 * n:4 * n]
        self._known = 4 * n  # index of the flag "ddq_p is known"
        self._has_dq = False

    @property
    def _dq_prev(self) -> np.ndarray | None:
        return self._dq_p if self._has_dq else None

    @property
    def _ddq_prev(self) -> np.ndarray | None:
        return self._ddq_p if self._has_dq and self._kernel.x[self._known] == 1.0 else None

    def _remember(self, dq: np.ndarray, ddq: np.ndarray | None) -> None:
        self._dq_p[:] = dq
        self._has_dq = True
        if ddq is not None:
            self._ddq_p[:] = ddq
        self._kernel.x[self._known] = 0.0 if ddq is None else 1.0

    def history(self) -> tuple[np.ndarray, np.ndarray, float, bool]:
        """A copy of what the next check depends on (the previous ``dq``, ``ddq``), for :meth:`restore`."""
        return self._dq_p.copy(), self._ddq_p.copy(), float(self._kernel.x[self._known]), self._has_dq

    def restore(self, history: tuple[np.ndarray, np.ndarray, float, bool]) -> None:
        """Continue from a :meth:`history` taken earlier, as if the checks since had not happened."""
        dq, ddq, known, has_dq = history
        self._dq_p[:], self._ddq_p[:] = dq, ddq
        self._kernel.x[self._known], self._has_dq = known, has_dq

    def seed(self, dq: np.ndarray, ddq: np.ndarray | None = None) -> None:
        """Start from a known commanded velocity (and acceleration), e.g. at rest."""
        self._remember(np.asarray(dq, dtype=float), None if ddq is None else np.asarray(ddq, dtype=float))

    def check(self, tick: int, q: np.ndarray, dq: np.ndarray) -> Fault | None:
        """The first violation of this command, or ``None``; updates the history."""
        if self._has_dq:
            k = self._kernel
            self._q[:] = q
            self._dq[:] = dq
            if k():  # this command is the next one's history
                self._dq_p[:] = self._dq
                self._ddq_p[:] = k.out[:k.n]
                k.x[self._known] = 1.0
                return None
        return self._check_each(tick, q, dq)

    def _inside_envelope(self, q: np.ndarray, dq: np.ndarray) -> bool:
        """Whether ``dq`` respects the position-dependent bound at ``q`` (True without an envelope)."""
        env = self.envelope
        if env is None:
            return True
        s = 1.0 + self.tol
        return bool(np.all(dq <= env.upper(self.limits, q) * s) and np.all(dq >= env.lower(self.limits, q) * s))

    def _check_each(self, tick: int, q: np.ndarray, dq: np.ndarray) -> Fault | None:
        lim, s = self.limits, 1.0 + self.tol
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(dq))):
            return Fault(FLT512_NON_FINITE, tick, {})
        low = np.flatnonzero(q < lim.q_min - self.tol)
        high = np.flatnonzero(q > lim.q_max + self.tol)
        if low.size or high.size:
            j = int(low[0]) if low.size else int(high[0])
            bound = lim.q_min[j] if low.size else lim.q_max[j]
            return Fault(FLT501_JOINT_POSITION, tick, {"joint": j + 1.0, "value": float(q[j]), "limit": float(bound)})
        j = _first_over(dq, lim.dq_max * s)
        if j >= 0:
            return Fault(FLT502_JOINT_VELOCITY, tick, {"joint": j + 1.0, "value": float(dq[j]),
                                                       "limit": float(lim.dq_max[j])})
        if self.envelope is not None and not self._inside_envelope(q, dq):
            up, lo = self.envelope.upper(lim, q) * s, self.envelope.lower(lim, q) * s
            j = int(np.flatnonzero((dq > up) | (dq < lo))[0])
            bound = up[j] if dq[j] > up[j] else lo[j]
            return Fault(FLT502_JOINT_VELOCITY, tick, {"joint": j + 1.0, "value": float(dq[j]),
                                                       "limit": float(bound), "envelope": 1.0})
        prev, prev_a = self._dq_prev, self._ddq_prev
        ddq = None if prev is None else (dq - prev) / self.dt
        dddq = None if ddq is None or prev_a is None else (ddq - prev_a) / self.dt
        self._remember(dq, ddq)
        if ddq is not None and (j := _first_over(ddq, lim.ddq_max * s)) >= 0:
            return Fault(FLT503_JOINT_ACCELERATION, tick, {"joint": j + 1.0, "value": float(ddq[j]),
                                                           "limit": float(lim.ddq_max[j])})
        if dddq is not None and (j := _first_over(dddq, lim.dddq_max * s)) >= 0:
            return Fault(FLT504_JOINT_JERK, tick, {"joint": j + 1.0, "value": float(dddq[j]),
                                                   "limit": float(lim.dddq_max[j])})
        return None


def check_cartesian_speed(tick: int, v: np.ndarray, v_max: float) -> Fault | None:
    """FLT505 when the TCP speed ``|v|`` (m/s) exceeds ``v_max``."""
    speed = math.hypot(*v.tolist())
    if speed > v_max * (1.0 + 1e-6):
        return Fault(FLT505_CARTESIAN_SPEED, tick, {"value": speed, "limit": v_max})
    return None


def check_workspace(tick: int, p: np.ndarray, lo: Sequence[float], hi: Sequence[float]) -> Fault | None:
    """FLT506 when the TCP position ``p`` (m) leaves the box ``[lo, hi]`` (3 floats each)."""
    x, y, z = p.tolist()
    if lo[0] <= x <= hi[0] and lo[1] <= y <= hi[1] and lo[2] <= z <= hi[2]:
        return None
    lo_a, hi_a = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    out = np.flatnonzero((p < lo_a) | (p > hi_a))
    if out.size == 0:  # not a number: the joint monitor reports it (FLT512)
        return None
    a = int(out[0])
    return Fault(FLT506_WORKSPACE, tick, {"axis": float(a), "value": float(p[a]),
                                          "min": float(lo_a[a]), "max": float(hi_a[a])})


def check_min_distance(tick: int, distance: float, d_min: float) -> Fault | None:
    """FLT507 when the smallest proxy distance (m) is below ``d_min``."""
    if distance < d_min:
        return Fault(FLT507_MIN_DISTANCE, tick, {"value": distance, "limit": d_min})
    return None
