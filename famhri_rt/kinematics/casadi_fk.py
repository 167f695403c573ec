"""Forward kinematics of the Panda in casadi symbols.

The PyPI ``pin`` wheel has no ``pinocchio.casadi``, so the chain is rebuilt
from the joint placements of the Pinocchio model (themselves parsed from
``panda.urdf``): every arm joint is a revolute joint about its local z axis
(``JointModelRZ``), so

    T_0,tcp(q) = prod_{i=1..7} ( M_i * Rz(q_i) ) * M_tcp

with ``M_i`` the constant placement of joint ``i`` in its parent joint's frame
and ``M_tcp`` the placement of ``panda_hand_tcp`` in joint 7's frame. Positions
in m, angles in rad. The constants are plain floats, so the expression graph
is exact to rounding (tested against Pinocchio below 1e-9 m).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import pinocchio as pin

from famhri_rt.kinematics.errors import KinematicsError
from famhri_rt.kinematics.panda import TCP_FRAME


@dataclass(frozen=True)
class ChainConstants:
    """Homogeneous 4x4 placements of the serial chain (numpy, m)."""

    joint_placements: tuple[np.ndarray, ...]
    tcp_placement: np.ndarray


def chain_constants(model: pin.Model, frame: str = TCP_FRAME) -> ChainConstants:
    """Read the joint placements and the frame offset from a 7-DoF Pinocchio model."""
    placements = []
    for i in range(1, model.njoints):
        if model.joints[i].shortname() != "JointModelRZ":
            raise KinematicsError(f"joint {model.names[i]} is {model.joints[i].shortname()}, expected JointModelRZ")
        if model.parents[i] != i - 1:
            raise KinematicsError("the model is not a serial chain")
        placements.append(model.jointPlacements[i].homogeneous.copy())
    f = model.frames[model.getFrameId(frame)]
    if f.parentJoint != model.njoints - 1:
        raise KinematicsError(f"frame {frame} is not attached to the last joint")
    return ChainConstants(tuple(placements), f.placement.homogeneous.copy())


def _rz(q: ca.SX) -> ca.SX:
    c, s = ca.cos(q), ca.sin(q)
    T = ca.SX.eye(4)
    T[0, 0], T[0, 1], T[1, 0], T[1, 1] = c, -s, s, c
    return T


def fk_expression(q: ca.SX, consts: ChainConstants) -> ca.SX:
    """4x4 symbolic TCP pose ``T_0,tcp(q)`` for a 7x1 ``SX`` vector ``q``."""
    T = ca.SX.eye(4)
    for i, M in enumerate(consts.joint_placements):
        T = ca.mtimes(ca.mtimes(T, ca.SX(ca.DM(M))), _rz(q[i]))
    return ca.mtimes(T, ca.SX(ca.DM(consts.tcp_placement)))


def fk_function(model: pin.Model, frame: str = TCP_FRAME) -> ca.Function:
    """``casadi.Function('fk', [q], [p, R])``: position (3x1, m) and rotation (3x3)."""
    consts = chain_constants(model, frame)
    q = ca.SX.sym("q", len(consts.joint_placements))
    T = fk_expression(q, consts)
    return ca.Function("fk", [q], [T[:3, 3], T[:3, :3]], ["q"], ["p", "R"])
