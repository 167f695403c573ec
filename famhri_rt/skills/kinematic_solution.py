"""The joint solutions the verifier's kinematic pass found, for reuse after verification.

For every move segment of an accepted step the pass records the end pose it
solved (TCP position m and rotation, base frame) and the joint solution q
(rad) that passed the checks: within the joint limits less the IK margin,
the pose within the IK tolerances, the arm above the table. A consumer that
compiles the same plan from the same start (the executor does) meets the same
segments and can look a solution up instead of solving again.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from famhri_rt.skills.segment import Segment


@dataclass(frozen=True)
class KinematicSolution:
    """One solved segment end pose: ``step`` index, segment ``name``, pose, joints, and the solver that answered."""

    step: int
    name: str
    position: np.ndarray
    rotation: np.ndarray
    q: np.ndarray
    solver: str

    def matches(self, seg: Segment, tol: float = 1e-9) -> bool:
        """True when ``seg`` is a move of the same step and name ending at this pose (within ``tol`` m / per entry)."""
        return (seg.kind == "move" and seg.step == self.step and seg.name == self.name and seg.position is not None
                and seg.rotation is not None and bool(np.allclose(seg.position, self.position, rtol=0.0, atol=tol))
                and bool(np.allclose(seg.rotation, self.rotation, rtol=0.0, atol=tol)))


def solution_for(solutions: Sequence[KinematicSolution], seg: Segment, tol: float = 1e-9) -> np.ndarray | None:
    """Joint solution (rad, a copy) recorded for the move segment ``seg``, or ``None``."""
    for s in solutions:
        if s.matches(seg, tol):
            return s.q.copy()
    return None
