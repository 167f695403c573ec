"""Verifier checks, one family per module; each is a :class:`~.base.Check`.

The default passes are :data:`DEFAULT_CHECKS`; more (such as the executor's
kinematic reachability pass) plug in through ``verify(..., extra_checks=...)``.
"""

from .arguments import ArgumentCheck
from .base import Check, Finding, StepContext
from .geometry import GeometryCheck
from .gripper import GripperCheck

DEFAULT_CHECKS: tuple[Check, ...] = (GripperCheck(), ArgumentCheck(), GeometryCheck())

__all__ = ["ArgumentCheck", "Check", "DEFAULT_CHECKS", "Finding", "GeometryCheck", "GripperCheck", "StepContext"]
