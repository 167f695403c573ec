"""Panda kinematics: Pinocchio model, casadi forward kinematics, plan-time IK."""

from famhri_rt.kinematics.errors import KinematicsError
from famhri_rt.kinematics.panda import PandaKinematics, TCP_FRAME, load_panda_model
from famhri_rt.kinematics.so3 import log3, exp3, skew

__all__ = ["KinematicsError", "PandaKinematics", "TCP_FRAME", "load_panda_model", "log3", "exp3", "skew"]
