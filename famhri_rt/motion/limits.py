"""Cartesian motion limits of a plan, checked against the Panda's.

Defaults are collaborative: 0.25 m/s for the speed's magnitude, far below the
Panda's 1.7 m/s, 13 m/s^2 and 6500 m/s^3 (translation) and 2.5 rad/s,
25 rad/s^2, 12500 rad/s^3 (rotation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from famhri_rt.motion.errors import MotionError
from famhri_rt.safety.limits import PANDA_CARTESIAN, CartesianLimits


@dataclass(frozen=True)
class MotionLimits:
    """Bounds of the Cartesian reference (m/s, m/s^2, m/s^3; rad/s, rad/s^2, rad/s^3)."""

    v_max: float = 0.25
    a_max: float = 1.0
    j_max: float = 10.0
    w_max: float = 0.8
    alpha_max: float = 4.0
    jerk_rot_max: float = 40.0

    def validate(self, panda: CartesianLimits = PANDA_CARTESIAN) -> MotionLimits:
        """Raise :class:`MotionError` unless every bound is finite, > 0 and below the Panda's."""
        cap = {"v_max": panda.v_max, "a_max": panda.a_max, "j_max": panda.j_max, "w_max": panda.w_max,
               "alpha_max": panda.alpha_max, "jerk_rot_max": panda.jerk_rot_max}
        for f in fields(self):
            value = getattr(self, f.name)
            if not math.isfinite(value) or value <= 0.0:
                raise MotionError(f"{f.name} must be finite and > 0, got {value}")
            if value >= cap[f.name]:
                raise MotionError(f"{f.name} = {value} is not below the Panda's {cap[f.name]}")
        return self
