"""The safe stop: a jerk-limited brake to rest, then hold.

On a fault the loop hands the last *commanded* state ``(q, dq, ddq)`` to
:class:`SafeStop`, which drives the joint brake (Ruckig, velocity control to
``dq = 0`` within the Panda's acceleration and jerk bounds times the brake's
factors) until ``max |dq| < rest_tolerance`` (1e-3 rad/s) and ``ddq = 0``, then
holds ``q`` with zero velocity forever. The stop never raises: if Ruckig
rejects the seed (non-finite), it holds the last finite position.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.motion.brake import BRAKE_LIMITS, JointBrake
from famhri_rt.motion.joint_filter import JointCommandState
from famhri_rt.motion.joint_limits import ScaledJointLimits
from famhri_rt.safety.faults import Fault


@dataclass(frozen=True)
class StopReport:
    """When the stop began and ended (ticks) and why."""

    fault: Fault
    start_tick: int
    rest_tick: int | None


class SafeStop:
    """Brake, then hold; one :meth:`step` per control period."""

    def __init__(self, fault: Fault, start: JointCommandState, tick: int, dt: float = 0.001,
                 limits: ScaledJointLimits = BRAKE_LIMITS, rest_tolerance: float = 1e-3) -> None:
        self.fault, self.start_tick, self.tol = fault, tick, rest_tolerance
        finite = bool(np.all(np.isfinite(start.q)) and np.all(np.isfinite(start.dq)) and np.all(np.isfinite(start.ddq)))
        self._hold_q = np.array(start.q, dtype=float) if finite else np.nan_to_num(np.array(start.q, dtype=float))
        self._brake = JointBrake(start, dt, limits) if finite else None
        self.state = start if finite else JointCommandState(self._hold_q, np.zeros_like(self._hold_q),
                                                           np.zeros_like(self._hold_q))
        self.rest_tick: int | None = None if finite else tick
        self._tick = tick

    @property
    def at_rest(self) -> bool:
        """True once ``max |dq| < rest_tolerance`` and the brake's profile is over."""
        return self.rest_tick is not None

    def step(self) -> JointCommandState:
        """The next commanded state of the stop."""
        self._tick += 1
        if self.at_rest or self._brake is None:
            q = self.state.q
            self.state = JointCommandState(q, np.zeros_like(q), np.zeros_like(q))
            return self.state
        st = self._brake.step()
        if self._brake.failed:
            self.rest_tick = self._tick
            self.state = JointCommandState(self.state.q, np.zeros_like(self.state.q), np.zeros_like(self.state.q))
            return self.state
        self.state = st
        if self._brake.at_rest and float(np.max(np.abs(st.dq))) < self.tol:
            self.rest_tick = self._tick
        return self.state

    def report(self) -> StopReport:
        """The stop's timing for the fault report."""
        return StopReport(self.fault, self.start_tick, self.rest_tick)
