"""Motion generation: Ruckig Cartesian references, joint-space jerk filter and brake."""

from famhri_rt.motion.brake import JointBrake
from famhri_rt.motion.cartesian_reference import CartesianReference
from famhri_rt.motion.circle_reference import CircleReference
from famhri_rt.motion.errors import MotionError
from famhri_rt.motion.joint_filter import JointCommandState, JointFilter
from famhri_rt.motion.joint_limits import ScaledJointLimits
from famhri_rt.motion.limits import MotionLimits
from famhri_rt.motion.state import CartesianState

__all__ = ["CartesianReference", "CartesianState", "CircleReference", "JointBrake", "JointCommandState",
           "JointFilter", "MotionError", "MotionLimits", "ScaledJointLimits"]
