"""A horizontal circle reference at constant speed (tests and benchmarks).

The TCP starts at ``p0`` at rest and runs counter-clockwise (seen from above)
on the circle of radius ``r`` (m) whose centre is ``p0 - r e_x``, orientation
fixed. The arc length ``s(t)`` comes from Ruckig in velocity control, ramping
jerk-limited from rest to ``speed`` (m/s), then constant:

    p = c + r (cos(s/r), sin(s/r), 0),   v = s' t_hat,   a = s'' t_hat - (s'^2 / r) n_hat

with ``t_hat = (-sin, cos, 0)`` and ``n_hat = (cos, sin, 0)``.
"""

from __future__ import annotations

import math

import numpy as np
import ruckig

from famhri_rt.motion.state import CartesianState


class CircleReference:
    """Constant-speed circle with a jerk-limited ramp-up; one :meth:`step` per ``dt`` (s)."""

    def __init__(self, p0: np.ndarray, R: np.ndarray, radius: float = 0.05, speed: float = 0.25,
                 a_max: float = 1.0, j_max: float = 10.0, dt: float = 0.001) -> None:
        self.radius, self.R = radius, np.asarray(R, dtype=float).copy()
        self.centre = np.asarray(p0, dtype=float) - np.array([radius, 0.0, 0.0])
        self._otg = ruckig.Ruckig(1, dt)
        self._ip = ruckig.InputParameter(1)
        self._ip.control_interface = ruckig.ControlInterface.Velocity
        self._ip.current_position, self._ip.current_velocity, self._ip.current_acceleration = [0.0], [0.0], [0.0]
        self._ip.target_velocity, self._ip.target_acceleration = [speed], [0.0]
        self._ip.max_velocity, self._ip.max_acceleration, self._ip.max_jerk = [speed], [a_max], [j_max]
        self._op = ruckig.OutputParameter(1)
        self.state = self._at(0.0, 0.0, 0.0)

    def _at(self, s: float, sv: float, sa: float) -> CartesianState:
        phi = s / self.radius
        c, sn = math.cos(phi), math.sin(phi)
        t_hat, n_hat = np.array([-sn, c, 0.0]), np.array([c, sn, 0.0])
        p = self.centre + self.radius * n_hat
        return CartesianState(p, self.R, sv * t_hat, np.zeros(3), sa * t_hat - (sv * sv / self.radius) * n_hat)

    def step(self) -> CartesianState:
        """Advance by ``dt`` and return the reference state."""
        self._otg.update(self._ip, self._op)
        o = self._op
        self.state = self._at(o.new_position[0], o.new_velocity[0], o.new_acceleration[0])
        o.pass_to_input(self._ip)
        return self.state
