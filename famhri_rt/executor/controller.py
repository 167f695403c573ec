"""One control tick: reference -> distances -> diff-IK -> jerk filter -> monitors.

The controller works on the *commanded* joint state ``(q, dq, ddq)`` (as
franky seeds Ruckig from the commanded state): the reference is sampled at
the current tick, proxy distances are computed at the commanded ``q`` and
become velocity-damper rows, the QP returns ``dq``, the jerk filter turns it
into the next commanded state, and the monitors check that state against the
Panda table, the Cartesian speed limit, the workspace and the minimum proxy
distance. A failed QP or Ruckig call is a fault, never an exception.

One Pinocchio pass per tick: the monitors' forward kinematics at the new
command is the configuration the next tick starts from, so the distances and
the diff-IK of that tick reuse it (:meth:`PandaKinematics.update` skips a
repeated ``q``). Witnesses and damper rows stay in preallocated arrays
(:class:`WitnessArrays`, :class:`DamperRows`), and only the rows the QP takes
(the ``max_collision_rows`` closest) are built. A new scene reuses the
obstacles that did not move (:func:`scene_obstacles` with the previous list),
so the distance field keeps its pairs and bounds; the workspace box and the
Cartesian speed bound are kept as plain floats for the monitors.

Compiled kernels (issue 21, libfranka's budget): the tick's arithmetic runs
as casadi functions compiled to C once per machine
(:mod:`~famhri_rt.ik.compiled`) and evaluated in place on the numpy arrays
the parts already share, one call each: the capsule poses and motions
(:mod:`~famhri_rt.collision.pose_kernel`), the damper rows
(:mod:`~famhri_rt.collision.row_kernel`, written into the QP's
:attr:`DiffIK.rows`), the QP's assembly, interior solve and box active set
(:mod:`~famhri_rt.ik.step_kernel`), the active set of binding damper rows
(:mod:`~famhri_rt.ik.row_qp_kernel`, only on the ticks that need it) and the
jerk filter's pass-through (:mod:`~famhri_rt.motion.filter_kernel`). Each
computes what its numpy path computes, checks its own requirements (a KKT
test for the active sets) and hands any other case to that path (OSQP,
Ruckig), so nothing that protects the arm is skipped: the bounds, the
dampers, the filter and the monitors run every tick. Only the coal pair
distances, the Ruckig calls and the monitors remain Python-level calls.

Fault injection (:class:`~.injection.LoopInjection`, tests and the campaign):
at a tick in ``qp_fail_ticks`` the solved QP's result is treated as failed
(FLT511 on the same path as a real failure); at a tick in
``non_finite_ticks`` the new command carries a NaN, which the joint monitor
reports (FLT512) before the command could be written.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.collision.distances import DistanceField
from famhri_rt.collision.obstacles import Obstacle, scene_obstacles
from famhri_rt.collision.proxies import panda_proxies
from famhri_rt.dsl.scene import Scene
from famhri_rt.ik.diff_ik import DiffIK
from famhri_rt.ik.qp_status import DiffIKStatus
from famhri_rt.kinematics.panda import PandaKinematics
from famhri_rt.motion.cartesian_reference import CartesianReference
from famhri_rt.motion.joint_filter import JointCommandState, JointFilter
from famhri_rt.motion.limits import MotionLimits
from famhri_rt.motion.state import CartesianState
from famhri_rt.safety.faults import FLT511_QP_FAILED, FLT513_TRAJECTORY_GENERATION, Fault
from famhri_rt.safety.monitors import check_cartesian_speed, check_min_distance, check_workspace

from .config import ExecutorConfig
from .injection import LoopInjection


@dataclass(frozen=True)
class TickOutput:
    """The command of one tick, the reference it tracked, and what the monitors saw."""

    command: JointCommandState
    reference: CartesianState
    tcp: np.ndarray
    min_distance: float
    fault: Fault | None


@dataclass(frozen=True)
class _Prepared:
    """A tick computed ahead (:meth:`Controller.prepare`): its index and output, and what it changed as it
    was before: the jerk filter's state, activity and result, the joint monitor's history, and whether the
    reference was moving (then it stepped)."""

    k: int
    output: TickOutput
    state: JointCommandState
    active: bool
    result: object
    history: tuple
    moved: bool


class Controller:
    """Holds the persistent solvers of the loop; :meth:`tick` once per period."""

    def __init__(self, kin: PandaKinematics, q0: np.ndarray, scene: Scene, cfg: ExecutorConfig) -> None:
        self.kin, self.cfg = kin, cfg
        self.ik = DiffIK(kin, cfg.diffik)
        self.field = DistanceField(kin, panda_proxies(), cfg.diffik.dampers.d_influence)
        self._rows = self.ik.rows  # the QP's own buffer: its kernel reads the rows in place
        if self.ik.kernel is not None:
            self.field.use_row_kernel(self._rows)  # the rows computed in place, read in place
        self._v_max = min(cfg.speed_factor * cfg.motion.v_max, cfg.arm.cartesian.v_max)  # m/s, FLT505's bound
        self._tcp_p = kin.data.oMf[kin.tcp_id].translation  # live view
        self.obstacles: list[Obstacle] = []
        self.restart(q0, scene)

    def restart(self, q0: np.ndarray, scene: Scene) -> None:
        """Begin a new run at rest at ``q0``: a new jerk filter, joint monitor and reference; the QP and the
        distance field (whose construction costs several ticks) are kept, as is the obstacle list of
        unchanged objects."""
        cfg, kin = self.cfg, self.kin
        self._prepared: _Prepared | None = None
        self.filter = JointFilter(q0, cfg.dt, cfg.joint_limits)
        self.monitor = cfg.monitor()
        self.monitor.seed(np.zeros(7))
        pose = kin.tcp_pose(q0)
        self.reference = CartesianReference(CartesianState.at_rest(pose.translation, pose.rotation), cfg.dt, cfg.motion)
        self._q_nom = np.array(q0, dtype=float)
        self._exclude: frozenset[str] = frozenset()
        self.gripper_width = 0.08  # m; set between ticks, so a prepared tick's fingers are one tick older
        self.inject = LoopInjection()
        self.set_scene(scene)

    def set_scene(self, scene: Scene) -> None:
        """Use the newest perceived scene for obstacles and the workspace (a prepared tick is taken back)."""
        self.discard()
        self.scene = scene
        self.obstacles = scene_obstacles(scene, previous=self.obstacles)  # unchanged obstacles kept
        self.field.prepare(self.obstacles, self.exclude)  # a changed list's pairs now, not in the next tick
        m = self.cfg.workspace_margin
        self._ws_lo = tuple(float(v) - m for v in scene.workspace.min)
        self._ws_hi = tuple(float(v) + m for v in scene.workspace.max)

    def set_target(self, p: np.ndarray, R: np.ndarray, limits: MotionLimits | None = None) -> None:
        """Start a straight segment to ``(p, R)`` from the current reference state."""
        self.discard()
        self.reference.set_target(np.asarray(p, float), np.asarray(R, float), limits)

    @property
    def state(self) -> JointCommandState:
        """The last commanded joint state: the last tick taken (not a prepared one)."""
        p = self._prepared
        return self.filter.state if p is None else p.state

    @property
    def q_nom(self) -> np.ndarray:
        """The null-space posture (rad): the segment's IK goal."""
        return self._q_nom

    @q_nom.setter
    def q_nom(self, q: np.ndarray) -> None:
        self.discard()
        self._q_nom = q

    @property
    def exclude(self) -> frozenset[str]:
        """Obstacle ids the distances skip (the held object, the target on its final approach)."""
        return self._exclude

    @exclude.setter
    def exclude(self, ids: frozenset[str]) -> None:
        self.discard()
        self._exclude = ids

    @property
    def prepared(self) -> bool:
        """Whether a tick is prepared (:meth:`prepare`) and not yet taken or discarded."""
        return self._prepared is not None

    def prepare(self, k: int) -> None:
        """Compute tick ``k`` now, ahead of time: on a robot that paces the loop, in the time between sending
        tick ``k - 1``'s command and receiving the robot's next state. The command depends only on the
        commanded state and the reference, never on the measured state, so it is the command :meth:`tick`
        would compute; :meth:`tick` then returns it at once. Until then everything it changed that the next
        tick depends on (the jerk filter's state, the joint monitor's history) is kept, so :meth:`discard`
        can take it back; the reference has then advanced by one period if it was moving
        (:meth:`catch_up` accounts for that; the executor prepares nothing when a move ends, so a discard
        before a new target finds the reference at rest)."""
        self.discard()
        f = self.filter
        state, active, result, history, moved = f.state, f.active, f.result, self.monitor.history(), not self.reference.finished
        self._prepared = _Prepared(k, self._compute(k), state, active, result, history, moved)

    def discard(self) -> bool:
        """Take back a prepared tick (no-op without one); True when its reference step is not taken back."""
        p, self._prepared = self._prepared, None
        if p is None:
            return False
        f = self.filter
        f.state, f.active, f.result = p.state, p.active, p.result
        self.monitor.restore(p.history)
        return p.moved

    def tick(self, k: int) -> TickOutput:
        """The command of tick ``k``: the prepared one (:meth:`prepare`) when it is for ``k``, else computed.
        A tick for which a fault was injected after it was prepared (the campaign's hooks schedule theirs
        for the next tick, which on the Franka is already prepared) is computed again, with the fault."""
        p, inj = self._prepared, self.inject
        if p is not None and p.k == k and k not in inj.qp_fail_ticks and k not in inj.non_finite_ticks:
            self._prepared = None
            return p.output
        self.discard()
        return self._compute(k)

    def _compute(self, k: int) -> TickOutput:
        """Compute the command of tick ``k``."""
        cfg, s, kin = self.cfg, self.filter.state, self.kin
        ref = self.reference.step()
        if self.reference.failed:
            return TickOutput(s, ref, kin.tcp_pose(s.q).translation, np.inf, Fault(FLT513_TRAJECTORY_GENERATION, k, {"stage": 0.0}))
        kin.update(s.q)
        witnesses = self.field.measure(self.obstacles, self.gripper_width, self._exclude)
        rows = self.field.damper_rows(witnesses, cfg.diffik.max_collision_rows, self._rows)
        d_min = witnesses.minimum()
        res = self.ik.step(s.q, s.dq, ref, self._q_nom, rows)
        inj = self.inject
        if not res.ok or k in inj.qp_fail_ticks:
            values = {"infeasible": float(res.status is DiffIKStatus.INFEASIBLE), "position_error": res.position_error}
            if res.ok:
                values["injected"] = 1.0
            return TickOutput(s, ref, kin.tcp_pose(s.q).translation, d_min, Fault(FLT511_QP_FAILED, k, values))
        cmd = self.filter.step(res.dq)
        if self.filter.failed:
            return TickOutput(s, ref, kin.tcp_pose(s.q).translation, d_min, Fault(FLT513_TRAJECTORY_GENERATION, k, {"stage": 1.0}))
        if k in inj.non_finite_ticks:
            bad = cmd.q.copy()
            bad[0] = np.nan
            cmd = JointCommandState(bad, cmd.dq, cmd.ddq)
        J = kin.tcp_jacobian(cmd.q)
        tcp = self._tcp_p.copy()
        fault = (
            self.monitor.check(k, cmd.q, cmd.dq)
            or check_cartesian_speed(k, J[:3].dot(cmd.dq), self._v_max)
            or check_workspace(k, tcp, self._ws_lo, self._ws_hi)
            or check_min_distance(k, d_min, cfg.min_distance)
        )
        return TickOutput(cmd, ref, tcp, d_min, fault)

    def catch_up(self, cycles: int, robot_command: JointCommandState) -> None:
        """Continue from the robot's reference after ``cycles`` robot cycles that got no command of ours.

        A robot that paces the loop (libfranka) extrapolates a lost motion-generator command with the
        acceleration held: ``q_d``, ``dq_d``, ``ddq_d`` in its next state are where its reference now is,
        ``cycles`` periods after our last command. Continuing from our own last command instead would
        repeat a waypoint the robot has passed (a velocity step of ``dq`` within one period: the
        ``joint_motion_generator_velocity_discontinuity`` reflex). So the jerk filter and the joint
        monitor restart from the robot's commanded state, and the Cartesian reference advances by
        ``cycles`` periods, so that time on both sides agrees again (one fewer when a discarded prepared tick
        already advanced it).
        """
        ahead = self.discard()
        for _ in range(cycles - 1 if ahead and cycles else cycles):
            self.reference.step()
        self.filter.reset(robot_command.q, robot_command.dq, robot_command.ddq)
        self.monitor.seed(robot_command.dq, robot_command.ddq)
