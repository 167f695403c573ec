"""Arm limits from Franka's documentation: the Panda ("Limits for Panda") and the FR3 (its datasheet).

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


# -- Franka Research 3 -------------------------------------------------------------------------------

#: FR3 joint limits from Franka's datasheet ("Robot and interface specifications", FR3: "Limits for FR3",
#: the joint-space table). The kinematic chain is the Panda's (the same DH parameters); every joint has
#: its own bounds. The position ranges are the datasheet's, which lie inside those of the FR3 URDF that
#: franka-sim serves and enforces (``franka_sim/limits/tables.py``: e.g. joint 1 +-2.7501, joint 6
#: [0.54092, 4.5205]); velocity 2.62 / 5.26 / 4.18 rad/s, acceleration 10 rad/s^2 and jerk 5000 rad/s^3 on
#: every joint equal franka-sim's. Joint 6's lower end, 0.5445 rad, is 0.562 rad above the Panda's.
FR3 = JointLimits(
    q_min=np.array([-2.7437, -1.7837, -2.9007, -3.0421, -2.8065, 0.5445, -3.0159]),
    q_max=np.array([2.7437, 1.7837, 2.9007, -0.1518, 2.8065, 4.5169, 3.0159]),
    dq_max=np.array([2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26]),
    ddq_max=np.full(7, 10.0),
    dddq_max=np.full(7, 5000.0),
    tau_max=np.array([87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]),
)

#: FR3 Cartesian limits (datasheet; libfranka 0.21 ``rate_limiting.h``: 3.0 m/s, 9.0 m/s^2, 4500 m/s^3,
#: 2.5 rad/s, 17 rad/s^2, 8500 rad/s^3).
FR3_CARTESIAN = CartesianLimits(v_max=3.0, a_max=9.0, j_max=4500.0, w_max=2.5, alpha_max=17.0, jerk_rot_max=8500.0)


@dataclass(frozen=True)
class VelocityEnvelope:
    """A joint's speed bound that shrinks near its position limits (the FR3's; libfranka's rate limiting).

    Toward the upper limit ``q_max`` and away from the lower limit ``q_min`` (rad):

        dq_upper(q) = min(dq_max, max(0, -offset + sqrt(2 decel (q_max - q))))
        dq_lower(q) = max(-dq_max, min(0, offset - sqrt(2 decel (q - q_min))))

    with ``offset`` (rad/s) and ``decel`` (rad/s^2) per joint. A joint moving at the bound toward its limit
    can stop at ``decel`` before it; the bound reaches 0 at ``offset^2 / (2 decel)`` rad from the limit
    (3.6 mrad on joints 5 and 7 to 11.3 mrad on joint 4). franka-sim takes the same form with its URDF's
    ranges; with the datasheet's tighter ranges here the bound is never wider than the enforced one.
    """

    offset: np.ndarray
    decel: np.ndarray

    def upper(self, lim: JointLimits, q: np.ndarray) -> np.ndarray:
        """Largest allowed ``dq`` (rad/s, >= 0) at ``q`` (rad)."""
        ramp = np.sqrt(np.maximum(0.0, 2.0 * self.decel * (lim.q_max - q)))
        return np.minimum(lim.dq_max, np.maximum(0.0, ramp - self.offset))

    def lower(self, lim: JointLimits, q: np.ndarray) -> np.ndarray:
        """Smallest allowed ``dq`` (rad/s, <= 0) at ``q`` (rad)."""
        ramp = np.sqrt(np.maximum(0.0, 2.0 * self.decel * (q - lim.q_min)))
        return np.maximum(-lim.dq_max, np.minimum(0.0, self.offset - ramp))


#: The FR3's position-based velocity limits (``velocity_offset``, ``deceleration_limit`` of its URDF's
#: ``position_based_velocity_limits``, the numbers libfranka's rate limiting uses).
FR3_ENVELOPE = VelocityEnvelope(offset=np.array([0.30, 0.20, 0.20, 0.30, 0.35, 0.35, 0.35]),
                                decel=np.array([6.0, 2.585, 3.5, 4.0, 17.0, 5.5, 17.0]))


@dataclass(frozen=True)
class ArmModel:
    """One arm: its name, joint table, Cartesian limits and (FR3) position-dependent speed bound.

    Both arms share the Panda's kinematic chain (``panda.urdf``); only the limits differ.
    """

    name: str
    joints: JointLimits
    cartesian: CartesianLimits
    envelope: VelocityEnvelope | None = None

    def dq_bounds(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(lower, upper)`` joint speed bounds (rad/s) at ``q``: the envelope, else +-dq_max."""
        if self.envelope is None:
            return -self.joints.dq_max, self.joints.dq_max
        return self.envelope.lower(self.joints, q), self.envelope.upper(self.joints, q)


PANDA_ARM = ArmModel("panda", PANDA, PANDA_CARTESIAN)
FR3_ARM = ArmModel("fr3", FR3, FR3_CARTESIAN, FR3_ENVELOPE)
#: ``--arm NAME``.
ARMS: dict[str, ArmModel] = {"panda": PANDA_ARM, "fr3": FR3_ARM}


def arm_model(name: str) -> ArmModel:
    """The arm called ``name`` (``panda`` or ``fr3``); ``ValueError`` naming the choices otherwise."""
    try:
        return ARMS[name]
    except KeyError:
        raise ValueError(f"unknown arm {name!r}: choose one of {', '.join(ARMS)}") from None
