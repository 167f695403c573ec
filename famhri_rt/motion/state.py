"""The Cartesian reference state of the TCP, in the robot base frame."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def _zeros() -> np.ndarray:
    return np.zeros(3)


@dataclass(frozen=True)
class CartesianState:
    """Pose and its derivatives: ``p`` (m), ``R`` (3x3), ``v`` (m/s), ``w`` (rad/s),
    ``a`` (m/s^2), ``alpha`` (rad/s^2); all vectors in base-frame axes."""

    p: np.ndarray
    R: np.ndarray
    v: np.ndarray = field(default_factory=_zeros)
    w: np.ndarray = field(default_factory=_zeros)
    a: np.ndarray = field(default_factory=_zeros)
    alpha: np.ndarray = field(default_factory=_zeros)

    @staticmethod
    def at_rest(p: np.ndarray, R: np.ndarray) -> CartesianState:
        """A state with zero velocity and acceleration."""
        return CartesianState(np.asarray(p, dtype=float).copy(), np.asarray(R, dtype=float).copy())

    @property
    def twist(self) -> np.ndarray:
        """``[v; w]`` (6,), the feed-forward of the diff-IK."""
        return np.concatenate([self.v, self.w])
