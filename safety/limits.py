"""Panda limits from Franka's documentation ("Limits for Panda").

Joint arrays are ordered joint 1..7. Units: rad, rad/s, rad/s^2, rad/s^3, Nm;
Cartesian limits in m/s, m/s^2, m/s^3 (translation) and rad/s, rad/s^2, rad/s^3
(rotation).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class JointLimits:
    """Per-joint bounds of the arm (arrays of 7)."""

    q_min: np.ndarray
    q_max: np.ndarray
    dq_max: np.ndarray
    ddq_max: np.ndarray
    dddq_max: np.ndarray
    tau_max: np.ndarray


PANDA = JointLimits(
    q_min=np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]),
    q_max=np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]),
    dq_max=np.array([2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]),
    ddq_max=np.array([15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]),
    dddq_max=np.array([7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0]),
    tau_max=np.array([87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]),
)


@dataclass(frozen=True)
class CartesianLimits:
    """End-effector bounds: translation (m/s, m/s^2, m/s^3), rotation (rad/s, ...)."""

    v_max: float = 1.7
    a_max: float = 13.0
    j_max: float = 6500.0
    w_max: float = 2.5
    alpha_max: float = 25.0
    jerk_rot_max: float = 12500.0


PANDA_CARTESIAN = CartesianLimits()

#: Gripper: opening range (m) and continuous grasp force (N) of the real hand.
GRIPPER_WIDTH_MAX = 0.08
GRIPPER_FORCE_CONTINUOUS = 70.0
GRIPPER_FORCE_MAX = 100.0

#: Distance (m) from ``panda_hand`` to the TCP along its z axis.
TCP_OFFSET = 0.1034
