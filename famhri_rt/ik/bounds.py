"""Box bounds on the joint velocity ``dq`` (rad/s) for one tick.

Three intervals are intersected, joint by joint:

- velocity: ``|dq| <= f_v dq_max``;
- acceleration relative to the last command: ``|dq - dq_prev| <= f_a ddq_max dt``;
- position with a margin: for the gap ``g = (q_max - margin) - q`` to the
  upper bound, ``dq <= min(k_limit g, sqrt(2 f_a ddq_max g))`` when ``g >= 0``
  (the second term is the largest speed from which the joint can still stop
  before the bound) and ``dq <= k_limit g < 0`` when the margin is already
  entered (a push back); the same mirrored for the lower bound;
- the arm's position-dependent speed bound, where it has one (the FR3's
  :class:`~famhri_rt.safety.limits.VelocityEnvelope`, libfranka's rate
  limiting): ``f_v dq_lower(q) <= dq <= f_v dq_upper(q)``, which falls to 0 a
  few mrad before each position limit.

If the intersection is empty (the joint moves too fast toward a bound to stop
in one tick of bounded deceleration), the acceleration interval wins: the
bound collapses to the point of that interval closest to the position bound,
and ``relaxed`` reports it. The QP stays feasible; the monitors judge.

Far from every position bound (gap ``g >= g_far``, beyond which no
position rule can be tighter than the velocity bound) only the velocity and
acceleration intervals matter, and the envelope where there is one;
:meth:`JointVelocityBounds.into` checks that case first, on ``q`` directly
(``g >= g_far`` is ``q_min + margin + g_far <= q <= q_max - margin - g_far``),
and writes the intervals into the caller's arrays, which is what the QP's
per-tick update uses. The envelope is not part of ``g_far``: it is tighter
than ``f_v dq_max`` up to ``(dq_max + offset)^2 / (2 decel)`` from a limit
(0.7-1.9 rad on the FR3, most of the workspace), but it is cheap to apply,
so the far case stays the common one.
"""

from __future__ import annotations

import numpy as np

from famhri_rt.ik.config import DiffIKConfig


class JointVelocityBounds:
    """The constants of the bounds, precomputed once from a :class:`DiffIKConfig`.

    Internally both sides are one ``(2, 7)`` array of upper bounds on
    ``sigma dq`` with ``sigma = +1`` (row 0: ``dq <= hi``) and ``sigma = -1``
    (row 1: ``-dq <= -lo``), so each rule is a single vectorised expression.
    """

    def __init__(self, cfg: DiffIKConfig) -> None:
        lim = cfg.limits
        v = cfg.velocity_factor * lim.dq_max
        self.v = np.stack([v, v])
        self.a2 = np.stack([2.0 * cfg.acceleration_factor * lim.ddq_max] * 2)
        self.step = np.stack([cfg.acceleration_factor * lim.ddq_max * cfg.dt] * 2)
        self.q_b = np.stack([lim.q_max - cfg.q_margin, -(lim.q_min + cfg.q_margin)])
        self.sign = np.array([[1.0], [-1.0]])
        self.k = cfg.k_limit
        # Beyond this gap no position rule can be tighter than the velocity bound.
        self.g_far = np.maximum(self.v**2 / self.a2, self.v / self.k)
        self.limits, self.envelope, self.f_v = lim, cfg.envelope, cfg.velocity_factor
        self._q_far_hi = self.q_b[0] - self.g_far[0]
        self._q_far_lo = -(self.q_b[1] - self.g_far[1])
        self._v, self._step = self.v[0].copy(), self.step[0].copy()
        self._neg_v = -self._v
        self._tmp = np.zeros_like(self._v)

    def into(self, q: np.ndarray, dq_prev: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> bool:
        """Write the bounds of :meth:`__call__` into ``lower`` and ``upper`` (7,); returns ``relaxed``."""
        if not (np.count_nonzero(q > self._q_far_hi) or np.count_nonzero(q < self._q_far_lo)):
            t = self._tmp
            np.add(dq_prev, self._step, out=t)
            np.minimum(t, self._v, out=upper)
            np.subtract(dq_prev, self._step, out=t)
            np.maximum(t, self._neg_v, out=lower)
            if self.envelope is None:
                return False
            np.minimum(upper, self.f_v * self.envelope.upper(self.limits, q), out=upper)
            np.maximum(lower, self.f_v * self.envelope.lower(self.limits, q), out=lower)
            if np.all(lower <= upper):
                return False
        lo, hi, relaxed = self(q, dq_prev)
        lower[:], upper[:] = lo, hi
        return relaxed

    def __call__(self, q: np.ndarray, dq_prev: np.ndarray) -> tuple[np.ndarray, np.ndarray, bool]:
        """``(lower, upper, relaxed)`` for ``dq`` (rad/s) at configuration ``q`` (rad)."""
        g = self.q_b - self.sign * q  # row 0: gap to the upper bound, row 1: to the lower
        acc = self.step + self.sign * dq_prev
        if (g >= self.g_far).all() and self.envelope is None:  # far from every position bound (the common case)
            b = np.minimum(self.v, acc)
            return -b[1], b[0], False
        pos = np.minimum(self.k * g, np.sqrt(self.a2 * np.maximum(g, 0.0)))
        if self.envelope is not None:
            env = np.stack([self.envelope.upper(self.limits, q), -self.envelope.lower(self.limits, q)])
            pos = np.minimum(pos, self.f_v * env)
        b = np.minimum(np.minimum(self.v, acc), pos)
        if (b[0] + b[1]).min() >= 0.0:
            return -b[1], b[0], False
        # Empty interval: keep the acceleration-feasible point closest to the position bound.
        hi_acc, lo_acc = np.minimum(acc[0], self.v[0]), -np.minimum(acc[1], self.v[1])
        bad = b[0] + b[1] < 0.0
        target = np.where(pos[0] < lo_acc, pos[0], -pos[1])
        point = np.clip(target, lo_acc, hi_acc)
        return np.where(bad, point, -b[1]), np.where(bad, point, b[0]), True


def joint_velocity_bounds(q: np.ndarray, dq_prev: np.ndarray, cfg: DiffIKConfig) -> tuple[np.ndarray, np.ndarray, bool]:
    """``(lower, upper, relaxed)`` for ``dq`` at configuration ``q`` (rad); see the module doc."""
    return JointVelocityBounds(cfg)(q, dq_prev)

