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

Per tick the joint monitor first tests all four bounds at once: ``|x| <= b``
on one ``(4, 7)`` array of ``q - q_c``, ``dq``, ``ddq``, ``dddq`` (``q_c`` the
centre of the position range, its half-width tightened by ``1e-9`` rad so that
this test never passes a command the joint-by-joint checks would flag; a NaN
fails it). Only when it fails do the joint-by-joint checks run to name the
first violation, exactly as before. The rows ``dq`` and ``ddq`` of a passing
call are the history of the next one: two row buffers take turns, so nothing
is copied.

An arm with a position-dependent speed bound (the FR3's
:class:`~famhri_rt.safety.limits.VelocityEnvelope`) also has
``dq_lower(q) <= dq <= dq_upper(q)`` checked (FLT502, ``"envelope": 1``),
only where it is tighter than ``dq_max``: within ``(dq_max + offset)^2 /
(2 decel)`` of a position limit.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from famhri_rt.safety.faults import (FLT501_JOINT_POSITION, FLT502_JOINT_VELOCITY, FLT503_JOINT_ACCELERATION,
                                     FLT504_JOINT_JERK, FLT505_CARTESIAN_SPEED, FLT506_WORKSPACE,
                                     FLT507_MIN_DISTANCE, FLT512_NON_FINITE, Fault)
from famhri_rt.safety.limits import PANDA, JointLimits, VelocityEnvelope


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
    _dq_prev: np.ndarray | None = field(default=None, repr=False)
    _ddq_prev: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        lim, s = self.limits, 1.0 + self.tol
        lo, hi = lim.q_min - self.tol, lim.q_max + self.tol
        self._centre = 0.5 * (lo + hi)
        self._bound = np.stack([0.5 * (hi - lo) - 1e-9, lim.dq_max * s, lim.ddq_max * s, lim.dddq_max * s])
        self._x, self._x_next = np.zeros_like(self._bound), np.zeros_like(self._bound)  # take turns
        self._abs = np.zeros_like(self._bound)
        self._within = np.zeros(self._bound.shape, dtype=bool)
        self._size = self._bound.size
        if self.envelope is not None:  # inside [free_lo, free_hi] the envelope is dq_max itself
            gap = self.envelope.free_gap(lim.dq_max)
            self._free_lo, self._free_hi = lim.q_min + gap, lim.q_max - gap

    def seed(self, dq: np.ndarray, ddq: np.ndarray | None = None) -> None:
        """Start from a known commanded velocity (and acceleration), e.g. at rest."""
        self._dq_prev = np.array(dq, dtype=float)
        self._ddq_prev = None if ddq is None else np.array(ddq, dtype=float)

    def check(self, tick: int, q: np.ndarray, dq: np.ndarray) -> Fault | None:
        """The first violation of this command, or ``None``; updates the history."""
        prev = self._dq_prev
        if prev is not None:
            x, dt = self._x, self.dt
            np.subtract(q, self._centre, out=x[0])
            x[1] = dq
            np.subtract(dq, prev, out=x[2])
            x[2] /= dt
            if self._ddq_prev is None:
                x[3] = 0.0
            else:
                np.subtract(x[2], self._ddq_prev, out=x[3])
                x[3] /= dt
            np.less_equal(np.abs(x, out=self._abs), self._bound, out=self._within)
            if np.count_nonzero(self._within) == self._size and self._inside_envelope(q, dq):
                # this call's rows are the next call's history; the other buffer is written next
                self._dq_prev, self._ddq_prev = x[1], x[2]
                self._x, self._x_next = self._x_next, x
                return None
        return self._check_each(tick, q, dq)

    def _inside_envelope(self, q: np.ndarray, dq: np.ndarray) -> bool:
        """Whether ``dq`` respects the position-dependent bound at ``q`` (True without an envelope)."""
        env = self.envelope
        if env is None or (np.all(q >= self._free_lo) and np.all(q <= self._free_hi)):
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
        ddq = None if self._dq_prev is None else (dq - self._dq_prev) / self.dt
        dddq = None if ddq is None or self._ddq_prev is None else (ddq - self._ddq_prev) / self.dt
        self._dq_prev, self._ddq_prev = np.array(dq, dtype=float), ddq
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
