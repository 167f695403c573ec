"""Joint-space Ruckig brake: from any commanded state to rest within the limits.

Ruckig in velocity control with target velocity 0 and target acceleration 0,
seeded from the last commanded ``(q, dq, ddq)``: the stop is time-optimal
under ``|ddq| <= f_a ddq_max`` and ``|dddq| <= f_j dddq_max`` (the Panda table
times the brake's factors, higher than the filter's: a stop should be short).
If the seed exceeds the acceleration bound, Ruckig first ramps it back inside.
After the profile ends the brake holds ``q`` with ``dq = ddq = 0``.
"""

from __future__ import annotations

import numpy as np
import ruckig

from famhri_rt.motion.joint_filter import JointCommandState
from famhri_rt.motion.joint_limits import ScaledJointLimits

BRAKE_LIMITS = ScaledJointLimits(velocity=1.0, acceleration=0.9, jerk=0.5)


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
