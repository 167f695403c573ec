"""The verifier's kinematic pass: every pose the skills will command is reachable.

A plug-in :class:`famhri_rt.dsl.checks.Check`. For each step it compiles the
step into segments (as the executor will), and solves the IK of the end pose
of every move segment under the joint limits (with the IK's margin), seeded
from the previous solution, the ready pose, then poses aimed at the target,
until a solution keeps the arm above the table. Findings:

- FAM401: a pose (grasp, place, carry, tilt, ...) cannot be reached within the joint limits;
- FAM402: at the IK solution a part of the arm or hand would be below the table top;
- FAM403: a ``rotate`` would take the wrist (joint 7) beyond its range;
- FAM404: the step cannot be turned into motion (e.g. no free spot for a swap).

Two walks, one verdict. ``exact=True`` is the reference, the algorithm as it
was: every pose solved cold by IPOPT (:class:`~famhri_rt.kinematics.ik.PandaIK`)
from each seed in turn. The default walk runs the same seed sequence through
:class:`~famhri_rt.ik.pose_ik.FastPoseIK` (a Gauss-Newton solve of the same
cost, taken only when certain, else IPOPT for that seed). As long as it
accepts every step, the plan is accepted. At the first step it would refuse
(or at the first pose where a seed fails, which only IPOPT can say), the plan
is walked again from its first step by the exact walk, whose findings
are the verdict (for that step and every earlier one); the rest of the plan
stays on the exact walk. So every refusal, its code, step, pointer and message
is the old algorithm's on the same plan. Where both accept, the solutions
agree to IPOPT's precision (3e-7 rad), so both walks go on from the same
configuration; they can part only where IPOPT's iterates wander to another
minimum or to a bound although a solution lies near the seed (3 poses of 1564
on the appendix plans over 20 seeds): there the fast walk accepts a genuine
solution within the limits and above the table.

``solutions`` lists the :class:`~famhri_rt.skills.kinematic_solution.KinematicSolution`
of the last plan checked, for reuse (``solution_for(segment)``).
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from famhri_rt.collision.posed import CapsulePoser
from famhri_rt.collision.proxies import panda_proxies
from famhri_rt.dsl.checks.base import Finding, StepContext
from famhri_rt.dsl.codes import CodeInfo, Severity, register
from famhri_rt.dsl.primitives import Plan, Rotate
from famhri_rt.dsl.resolve import resolve_step
from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.state import PlanState
from famhri_rt.ik.pose_ik import NEWTON_STATUS, FastPoseIK
from famhri_rt.kinematics.ik import IKResult, IKSettings, PandaIK
from famhri_rt.kinematics.panda import PandaKinematics
from famhri_rt.robot import READY_Q
from famhri_rt.safety.limits import PANDA_ARM, ArmModel

from .compile import SkillError, compile_step
from .config import SkillConfig
from .free_spot import NoFreeSpot
from .kinematic_solution import KinematicSolution, solution_for
from .segment import Segment

FAM401 = register(CodeInfo("FAM401", Severity.ERROR, "a pose of the step is out of reach within the joint limits")).code
FAM402 = register(CodeInfo("FAM402", Severity.ERROR, "at a pose of the step the arm would reach below the table top")).code
FAM403 = register(CodeInfo("FAM403", Severity.ERROR, "the rotation takes joint 7 beyond its range")).code
FAM404 = register(CodeInfo("FAM404", Severity.ERROR, "the step cannot be turned into motion")).code

#: Links that stand on the table and are not checked against it.
_ON_TABLE = ("panda_link0", "panda_link1")


class ReachabilityCheck:
    """FAM401-FAM404; needs the scene. One instance checks one plan at a time."""

    name = "kinematics"
    scene_free = False

    def __init__(self, skills: SkillConfig = SkillConfig(), start_q: np.ndarray = READY_Q, exact: bool = False,
                 arm: ArmModel = PANDA_ARM) -> None:
        self.skills, self.start_q, self.exact, self.arm = skills, np.asarray(start_q, dtype=float), exact, arm
        self.ik = PandaIK(IKSettings(limits=arm.joints))
        self.fast = None if exact else FastPoseIK(exact=self.ik)
        self.kin = PandaKinematics()
        self.poser = CapsulePoser(self.kin, panda_proxies())
        self._above = np.array([n not in _ON_TABLE for n in self.poser.names])
        self._link7 = self.kin.frame_id("panda_link7")
        self.solutions: list[KinematicSolution] = []  # of the last plan checked
        self._contexts: list[StepContext] = []  # the steps of the plan so far, for an exact re-walk
        self._walk: PandaIK | FastPoseIK = self.fast if self.fast is not None else self.ik

    def _reset(self) -> None:
        pose = self.kin.tcp_pose(self.start_q)
        self.q, self.pos, self.rot = self.start_q.copy(), pose.translation.copy(), pose.rotation.copy()
        self.solutions = []

    def check_step(self, ctx: StepContext) -> Iterable[Finding]:
        if ctx.index == 0:
            self._reset()
            self._contexts = []
            self._walk = self.fast if self.fast is not None else self.ik
        self._contexts.append(ctx)
        findings = list(self._step(ctx, self._walk))
        if not findings or self._walk is self.ik:
            return findings
        # The fast walk would refuse: the exact walk decides, from the first step of the plan.
        self._walk = self.ik
        self._reset()
        return [f for c in self._contexts for f in self._step(c, self.ik)]

    def _step(self, ctx: StepContext, ik: PandaIK | FastPoseIK) -> Iterable[Finding]:
        """One step of the walk with the solver ``ik``: its findings; on acceptance the state moves on."""
        scene = ctx.scene
        assert scene is not None
        if resolve_step(ctx.step, scene)[1]:
            return  # its targets do not resolve: already reported (FAM1xx)
        try:
            segments = compile_step(ctx.plan, ctx.index, ctx.before, scene, self.pos, self.rot, self.skills)
        except (SkillError, NoFreeSpot, KeyError) as exc:
            yield Finding(FAM404, f"{ctx.step.action} cannot be turned into motion: {exc}", ctx.index)  # type: ignore[attr-defined]
            return
        for seg in segments:
            if seg.kind != "move":
                continue
            seeds = [self.q, self.start_q]
            if isinstance(ctx.step, Rotate):
                q7 = self._wrist_after(np.deg2rad(ctx.step.degrees))
                lo, hi = self.arm.joints.q_min[6] + self.ik.settings.margin, self.arm.joints.q_max[6] - self.ik.settings.margin
                if not lo <= q7 <= hi:
                    yield Finding(FAM403, f"rotate by {ctx.step.degrees:g} degrees turns joint 7 from {self.q[6]:.2f} to {q7:.2f} rad, beyond its range [{self.arm.joints.q_min[6]:.4f}, {self.arm.joints.q_max[6]:.4f}]", ctx.index, "degrees")
                    return
                seeds = [np.concatenate([self.q[:6], [q7]]), *seeds]
            r, low = self._solve_clear(seg.position, seg.rotation, seeds, scene.table_height, ik)
            p = seg.position
            where = f"({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) m"
            if not r.success:
                if seg.name == "rotate":
                    yield Finding(FAM403, f"rotate to this wrist angle needs joint 7 beyond [-2.8973, 2.8973] rad (best IK misses by {np.degrees(r.rotation_error):.1f} deg)", ctx.index, "degrees")
                else:
                    yield Finding(FAM401, f"the {seg.name} pose at {where} is out of reach within the joint limits (best IK misses by {r.position_error * 1000:.1f} mm)", ctx.index)
                return
            if low < scene.table_height:
                yield Finding(FAM402, f"at the {seg.name} pose at {where} the arm reaches {scene.table_height - low:.3f} m below the table top in every IK solution found", ctx.index)
                return
            self.q, self.pos, self.rot = r.q, seg.position, seg.rotation
            solver = "newton" if r.status == NEWTON_STATUS else "ipopt"
            self.solutions.append(KinematicSolution(ctx.index, seg.name, seg.position, seg.rotation, r.q, solver))

    def solution_for(self, seg: Segment) -> np.ndarray | None:
        """The joint solution (rad) this pass accepted for the move segment ``seg`` of the last plan, or ``None``."""
        return solution_for(self.solutions, seg)

    def _solve_clear(self, p: np.ndarray, R: np.ndarray, seeds: list[np.ndarray], table: float,
                     ik: PandaIK | FastPoseIK) -> tuple[IKResult, float]:
        """IK from each seed in turn (then seeds aimed at the target's azimuth, with the wrist turned by
        +-90 degrees) until a solution keeps the arm above the table; returns it and its lowest point (m)."""
        aim = np.array(self.start_q, dtype=float)
        aim[0] = float(np.clip(np.arctan2(p[1], p[0]), self.arm.joints.q_min[0], self.arm.joints.q_max[0]))
        extra = [aim] + [np.concatenate([s[:6], [s[6] + d]]) for s in (seeds[0], aim) for d in (np.pi / 2, -np.pi / 2)]
        best: tuple[IKResult, float] | None = None
        for seed in [*seeds, *extra]:
            r = ik.solve(p, R, [seed])
            if not r.success:
                if ik is not self.ik:
                    return r, -np.inf  # IPOPT failed on a seed: the exact walk will go on from here
                best = best or (r, -np.inf)
                continue
            low = self._lowest(r.q)
            if low >= table:
                return r, low
            if best is None or not best[0].success or low > best[1]:
                best = (r, low)
        assert best is not None
        return best

    def _wrist_after(self, angle: float) -> float:
        """Joint 7 (rad) after turning the hand by ``angle`` (rad, CCW from above) about the vertical.

        The turn is made by the wrist: ``dq7 = angle / a_z`` with ``a_z`` the vertical component
        of joint 7's axis (the z axis of ``panda_link7``), -1 for a hand pointing straight down.
        """
        self.kin.update(self.q)
        a_z = float(self.kin.data.oMf[self._link7].rotation[2, 2])
        return float(self.q[6] + angle / a_z) if abs(a_z) > 0.5 else float(self.q[6])

    def _lowest(self, q: np.ndarray) -> float:
        """Lowest point (m) of the arm's capsule proxies above link 1 at ``q``."""
        self.kin.update(q)
        pc = self.poser.pose()
        low = np.minimum(pc.a[:, 2], pc.b[:, 2]) - pc.radius
        return float(low[self._above].min())

    def finish(self, final: PlanState, plan: Plan, scene: Scene | None) -> Iterable[Finding]:
        return ()
