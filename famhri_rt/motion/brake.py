"""Joint-space Ruckig brake: from any commanded state to rest within the limits.

Ruckig in velocity control with target velocity 0 and target acceleration 0,
seeded from the last commanded ``(q, dq, ddq)``: the stop is time-optimal
under ``|ddq| <= f_a ddq_max`` and ``|dddq| <= f_j dddq_max`` (the Panda table
times the brake's factors, higher than the filter's: a stop should be short).
If the seed exceeds the acceleration bound, Ruckig first ramps it back inside.
After the profile ends the brake holds ``q`` with ``dq = ddq = 0``.

Brake time (:func:`brake_time`). Per joint, with ``v0 = |dq|`` (rad/s), ``a0``
(rad/s^2) the acceleration along the motion (``a0 >= 0``), ``A = f_a ddq_max``
and ``J = f_j dddq_max``, the time-optimal jerk-limited profile ramps the
acceleration down to ``-A`` at jerk ``J``, holds it, and ramps back to 0:

    T = (a0 + A)/J + A/J + (v0 + a0^2/(2J) - A^2/J) / A     when v0 + a0^2/(2J) >= A^2/J
    T = (a0 + 2 a_p)/J,  a_p = sqrt(J v0 + a0^2/2)          otherwise (A is never reached)

(at ``a0 = 0`` the first line is ``v0/A + A/J``). Ruckig synchronises the
joints, so the brake lasts the longest joint's ``T``. From the Panda's top
speeds (``dq_max``, ``a0 = 0``) under ``BRAKE_LIMITS`` (``A = 0.9 ddq_max``,
``J = 0.5 dddq_max``) joint 2 is the longest: ``2.175/6.75 + 6.75/1875 =
0.3258`` s (joints 1-7: 0.165, 0.326, 0.245, 0.197, 0.197, 0.149, 0.149 s).
:data:`BRAKE_TIME_BOUND` adds 2 ticks of 1 ms (the fault tick and rounding the
profile up to whole ticks): every safe stop is at rest within 0.328 s.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import ruckig

from famhri_rt.motion.joint_filter import JointCommandState
from famhri_rt.motion.joint_limits import ScaledJointLimits
from famhri_rt.safety.limits import JointLimits

BRAKE_LIMITS = ScaledJointLimits(velocity=1.0, acceleration=0.9, jerk=0.5)


def brake_limits(table: JointLimits) -> ScaledJointLimits:
    """The brake's factors (``BRAKE_LIMITS``) on another arm's joint table (the FR3's)."""
    return replace(BRAKE_LIMITS, table=table)


def brake_time(dq: np.ndarray, ddq: np.ndarray | None = None, limits: ScaledJointLimits = BRAKE_LIMITS) -> float:
    """Duration (s) of the time-optimal brake from joint velocities ``dq`` (rad/s) and accelerations ``ddq`` (rad/s^2).

    ``ddq`` against the motion (already braking) is counted as 0, which can
    only lengthen the figure; see the module docstring for the formula.
    """
    v0 = np.abs(np.asarray(dq, dtype=float))
    a0 = np.zeros_like(v0) if ddq is None else np.asarray(ddq, dtype=float) * np.sign(np.asarray(dq, dtype=float))
    a0 = np.clip(a0, 0.0, limits.ddq_max)
    A, J = limits.ddq_max, limits.dddq_max
    reach = v0 + a0**2 / (2 * J) >= A**2 / J
    t_full = (a0 + A) / J + A / J + (v0 + a0**2 / (2 * J) - A**2 / J) / A
    t_short = (a0 + 2 * np.sqrt(J * v0 + a0**2 / 2)) / J
    return float(np.max(np.where(reach, t_full, t_short)))


#: Brake time (s) from the Panda's top joint speeds at zero acceleration under ``BRAKE_LIMITS`` (0.3258 s).
BRAKE_TIME_TOP_SPEED: float = brake_time(BRAKE_LIMITS.table.dq_max)
#: Every safe stop is at rest within this (s): the top-speed brake time plus 2 ticks of 1 ms.
BRAKE_TIME_BOUND: float = BRAKE_TIME_TOP_SPEED + 0.002


def brake_time_bound(table: JointLimits) -> float:
    """:data:`BRAKE_TIME_BOUND` of the arm with joint table ``table`` (s): its top-speed brake time plus 2
    ticks. The FR3's (0.5898 s, joint 5 or 7 at 5.26 rad/s under 9 rad/s^2 and 2500 rad/s^3) is longer than
    the Panda's: its wrist joints are faster and its accelerations lower."""
    return brake_time(table.dq_max, limits=brake_limits(table)) + 0.002


class JointBrake:
    """One braking manoeuvre; :meth:`step` once per period until :attr:`at_rest`."""

    def __init__(self, start: JointCommandState, dt: float = 0.001, limits: ScaledJointLimits = BRAKE_LIMITS) -> None:
        n = len(start.q)
        self.dt, self.limits = dt, limits
        self._otg = ruckig.Ruckig(n, dt)
        self._ip = ruckig.InputParameter(n)
        self._op = ruckig.OutputParameter(n)
        self._ip.control_interface = ruckig.ControlInterface.Velocity
        self._ip.current_position = start.q.tolist()
        self._ip.current_velocity = start.dq.tolist()
        self._ip.current_acceleration = start.ddq.tolist()
        self._ip.target_velocity = [0.0] * n
        self._ip.target_acceleration = [0.0] * n
        self._ip.max_velocity = np.maximum(limits.dq_max, np.abs(start.dq)).tolist()
        self._ip.max_acceleration = limits.ddq_max.tolist()
        self._ip.max_jerk = limits.dddq_max.tolist()
        self.state = start
        self.result = ruckig.Result.Working
        self.duration = float("nan")

    @property
    def at_rest(self) -> bool:
        """True once the profile has ended (``dq = ddq = 0``)."""
        return self.result == ruckig.Result.Finished

    @property
    def failed(self) -> bool:
        """True when Ruckig rejected the input (non-finite seed)."""
        return int(self.result) < 0

    def step(self) -> JointCommandState:
        """The next commanded state of the stop (holds at rest once finished)."""
        if self.at_rest:
            return JointCommandState(self.state.q, np.zeros_like(self.state.q), np.zeros_like(self.state.q))
        self.result = self._otg.update(self._ip, self._op)
        if int(self.result) < 0:
            return self.state
        o = self._op
        if np.isnan(self.duration):
            self.duration = float(o.trajectory.duration)
        self.state = JointCommandState(np.array(o.new_position), np.array(o.new_velocity), np.array(o.new_acceleration))
        o.pass_to_input(self._ip)
        return self.state
