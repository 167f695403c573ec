"""Before a move segment runs: IK of its end pose and an exact-mesh sweep of its path.

The end pose is solved with casadi/IPOPT under the joint limits, seeded from
the current commanded configuration; the solution becomes the diff-IK's
posture target for the segment (so the arm arrives in that configuration), and
the straight joint-space path to it, sampled every ``step`` rad of the largest
joint change (at least ``min_samples`` points), is checked with the exact
collision meshes (python-fcl) against the scene's obstacles, less the held
object, the objects of the final approach and, when the segment comes close
to the table on purpose (a descend, place or release), the table.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.collision.obstacles import TABLE_ID, scene_obstacles
from famhri_rt.collision.swept import SweptChecker
from famhri_rt.dsl.scene import Scene
from famhri_rt.kinematics.ik import PandaIK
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

    def __init__(self, ik: PandaIK, swept: SweptChecker, step: float = 0.15, min_samples: int = 3) -> None:
        self.ik, self.swept, self.step, self.min_samples = ik, swept, step, min_samples

    def check(self, seg: Segment, q_now: np.ndarray, scene: Scene, gripper_width: float) -> SegmentCheck:
        """IK goal and mesh clearance of ``seg`` from ``q_now`` (rad)."""
        r = self.ik.solve(seg.position, seg.rotation, [q_now, READY_Q])
        if not r.success:
            return SegmentCheck(None, float("nan"))
        n = max(self.min_samples, int(np.ceil(np.max(np.abs(r.q - q_now)) / self.step)))
        path = [q_now + (r.q - q_now) * (k / n) for k in range(1, n + 1)]
        exclude = set(seg.approach) | ({seg.holding} if seg.holding else set())
        if seg.name in _NEAR_TABLE or "table" in seg.approach:
            exclude.add(TABLE_ID)
        res = self.swept.check(path, scene_obstacles(scene), 0.0, gripper_width, frozenset(exclude))
        return SegmentCheck(r.q, res.min_distance, None if res.clear else res.obstacle)
