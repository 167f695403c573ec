"""Status of one diff-IK solve, mapped from OSQP's status values."""

from __future__ import annotations

from enum import Enum

import osqp


class DiffIKStatus(str, Enum):
    """Outcome of one QP solve; only the first two let a command through."""

    SOLVED = "solved"
    SOLVED_INACCURATE = "solved_inaccurate"
    INFEASIBLE = "infeasible"
    FAILED = "failed"


def status_from_osqp(val: int) -> DiffIKStatus:
    """Map ``osqp.SolverStatus`` values: infeasibility certificates, else failures."""
    S = osqp.SolverStatus
    if val == S.OSQP_SOLVED:
        return DiffIKStatus.SOLVED
    if val == S.OSQP_SOLVED_INACCURATE:
        return DiffIKStatus.SOLVED_INACCURATE
    if val in (S.OSQP_PRIMAL_INFEASIBLE, S.OSQP_PRIMAL_INFEASIBLE_INACCURATE,
               S.OSQP_DUAL_INFEASIBLE, S.OSQP_DUAL_INFEASIBLE_INACCURATE):
        return DiffIKStatus.INFEASIBLE
    return DiffIKStatus.FAILED
