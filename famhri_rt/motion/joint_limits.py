"""Joint-space limits scaled by safety factors, shared by the filter and the brake."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.motion.errors import MotionError
from famhri_rt.safety.limits import PANDA, JointLimits


@dataclass(frozen=True)
class ScaledJointLimits:
    """``factor * limit`` for velocity, acceleration and jerk (factors in (0, 1])."""

    velocity: float = 0.9
    acceleration: float = 0.8
    jerk: float = 0.2
    table: JointLimits = PANDA

    def __post_init__(self) -> None:
        for name in ("velocity", "acceleration", "jerk"):
            f = getattr(self, name)
            if not 0.0 < f <= 1.0:
                raise MotionError(f"safety factor {name} must be in (0, 1], got {f}")

    @property
    def dq_max(self) -> np.ndarray:
        """rad/s."""
        return self.velocity * self.table.dq_max

    @property
    def ddq_max(self) -> np.ndarray:
        """rad/s^2."""
        return self.acceleration * self.table.ddq_max

    @property
    def dddq_max(self) -> np.ndarray:
        """rad/s^3."""
        return self.jerk * self.table.dddq_max
