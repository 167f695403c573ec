"""Before a move segment runs: IK of its end pose and an exact-mesh sweep of its path.

The segment's Cartesian path (position on the straight line, orientation
slerped on the same parameter, as the reference moves) is sampled at
``samples`` points, more for a long or a large turn (one per ``max_step`` m
and one per ``max_turn`` rad, so a 40 cm carry is followed in 5 cm steps and
a pour tilt in 20 degree steps); each is solved with casadi/IPOPT under the joint limits,
seeded from the previous sample's solution (so the samples follow one
continuous branch, as the diff-IK does). The last solution becomes the
diff-IK's posture target for the segment, and every sampled configuration is
checked with the exact collision meshes (python-fcl) against the scene's
obstacles, less the held object, the objects of the final approach and, when
the segment comes close to the table on purpose (a descend, place, lift or
retreat), the table.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pinocchio import exp3

from famhri_rt.collision.obstacles import TABLE_ID, scene_obstacles
from famhri_rt.collision.swept import SweptChecker
from famhri_rt.dsl.scene import Scene
from famhri_rt.kinematics.ik import PandaIK
from famhri_rt.kinematics.so3 import log3
from famhri_rt.robot import READY_Q
from famhri_rt.skills.segment import Segment

#: Segments that approach the table on purpose.
_NEAR_TABLE = frozenset({"descend", "place", "lift", "retreat"})


@dataclass(frozen=True)
class SegmentCheck:
    """The IK goal of a segment (``None`` when unreachable) and the sweep's smallest distance (m)."""

    q_goal: np.ndarray | None
    clearance: float
    blocked_by: str | None = None


class SegmentChecker:
    """Holds the IK problem and the mesh checker; :meth:`check` per move segment."""

    def __init__(self, ik: PandaIK, swept: SweptChecker, samples: int = 3, max_step: float = 0.05,
                 max_turn: float = np.deg2rad(20.0)) -> None:
        self.ik, self.swept, self.samples, self.max_step, self.max_turn = ik, swept, samples, max_step, max_turn

    def check(self, seg: Segment, q_now: np.ndarray, scene: Scene, gripper_width: float, p_now: np.ndarray,
              R_now: np.ndarray) -> SegmentCheck:
        """IK goal and mesh clearance of ``seg`` from ``q_now`` (rad) at the TCP pose ``(p_now, R_now)``."""
        rotvec = log3(seg.rotation @ R_now.T)
        path, q = [], q_now
        n = max(self.samples, int(np.ceil(np.linalg.norm(seg.position - p_now) / self.max_step)),
                int(np.ceil(np.linalg.norm(rotvec) / self.max_turn)))
        for k in range(1, n + 1):
            f = k / n
            r = self.ik.solve(p_now + f * (seg.position - p_now), exp3(f * rotvec) @ R_now, [q, READY_Q])
            if not r.success:
                return SegmentCheck(None, float("nan"))
            q = r.q
            path.append(q)
        exclude = set(seg.approach) | ({seg.holding} if seg.holding else set())
        if seg.name in _NEAR_TABLE or "table" in seg.approach:
            exclude.add(TABLE_ID)
        res = self.swept.check(path, scene_obstacles(scene), 0.0, gripper_width, frozenset(exclude))
        return SegmentCheck(q, res.min_distance, None if res.clear else res.obstacle)
