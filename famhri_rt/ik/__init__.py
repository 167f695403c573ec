"""Differential IK: the per-tick OSQP problem, its bounds and collision dampers."""

from famhri_rt.ik.config import DiffIKConfig
from famhri_rt.ik.dampers import CollisionRow, DamperParams, DamperRows, damper_bound
from famhri_rt.ik.diff_ik import DiffIK, DiffIKResult
from famhri_rt.ik.qp_status import DiffIKStatus
from famhri_rt.ik.errors import DiffIKConfigError

__all__ = ["CollisionRow", "DamperParams", "DamperRows", "DiffIK", "DiffIKConfig", "DiffIKConfigError", "DiffIKResult",
           "DiffIKStatus", "damper_bound"]
