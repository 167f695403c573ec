"""Run a verified plan on a robot backend, segment by segment, tick by tick.

Pixel targets are first bound to the ids or table points they name in the
scene at the start (:func:`famhri_rt.dsl.bind.bind_pixels`): later views, with
an object held up in front of the camera, could read them differently. For
each step the newest perceived scene refreshes the symbolic state, the
skills compile the step into segments (:mod:`famhri_rt.skills`), and each
segment runs in the fixed-rate loop until it is done:

- ``move``: the reference is finished and the commanded TCP is within the
  position and rotation tolerances (timeout: planned length / speed + slack);
- ``gripper``: the fingers have not moved for ``gripper_settle`` s (a grasp
  that closes to under 5 mm has missed, and one that stays wider than the object did not close on it:
  FLT516);
- ``wait``: its duration has passed.

A move whose TCP lags its reference by more than ``blocked_lag`` while a
proxy sits at the dampers' safety distance is blocked (FLT520): something
stands in the way and the arm stops instead of pushing on.

Every tick the monitors (controller), the deadline rule and, every
``contact_period`` ticks, the unplanned-contact rule run; the first fault
starts the safe stop (a Ruckig brake to rest within the limits, then hold),
and the run ends with a report. Nothing raises out of the loop.

The controller plans from the commanded state; the *measured* state is read
after every physics step and handed to the measured-state monitors: the
tracking error (FLT522, :mod:`famhri_rt.safety.tracking`), the stale sensor
(FLT523, :mod:`famhri_rt.safety.stale_sensor`) and, while an object is held,
the finger width of the lost-object rule (FLT524,
:mod:`famhri_rt.safety.lost_object`; its perceived half runs at every scene
poll). Every ``scene_period`` ticks the newest scene is polled; a poll that
brings no new scene while a move runs ages it towards FLT525
(:mod:`famhri_rt.safety.stale_scene`). Before each move segment after a
step's first, the step's target objects are compared with the newest scene
and the step is re-compiled if one moved (:mod:`.retarget`).

:meth:`Executor.request_stop` (FLT521) is the one stop path from outside the
loop: callable from any thread while :meth:`Executor.run` executes, honoured
within 2 ticks, through the same safe stop (:mod:`.stop_request`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from famhri_rt.dsl.bind import bind_pixels
from famhri_rt.dsl.primitives import CloseGripper, Pick, Plan
from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.state import ObjectPose, PlanState, initial_state
from famhri_rt.collision.swept import SweptChecker
from famhri_rt.ik.pose_ik import FastPoseIK
from famhri_rt.kinematics.ik import IKSettings
from famhri_rt.kinematics.panda import PandaKinematics
from famhri_rt.motion.brake import brake_limits
from famhri_rt.kinematics.so3 import log3
from famhri_rt.motion.joint_filter import JointCommandState
from famhri_rt.robot import Brakes, GripperCommand, JointCommand, MotionLifecycle, RobotAborted, RobotBackend, RobotPaced
from famhri_rt.safety.deadline import DeadlineMonitor
from famhri_rt.safety.faults import (FLT514_UNPLANNED_CONTACT, FLT515_SEGMENT_TIMEOUT, FLT516_GRASP_MISSED,
                                     FLT517_STEP_NOT_EXECUTABLE, FLT518_SWEPT_COLLISION, FLT519_SEGMENT_UNREACHABLE,
                                     FLT520_PATH_BLOCKED, FLT521_EXTERNAL_STOP, FLT522_TRACKING_ERROR,
                                     FLT523_STALE_SENSOR, FLT526_ROBOT_REFLEX, Fault)
from famhri_rt.safety.lost_object import LostObjectMonitor
from famhri_rt.safety.safe_stop import SafeStop, StopReport
from famhri_rt.safety.stale_scene import SceneFreshness
from famhri_rt.safety.stale_sensor import StaleSensorMonitor
from famhri_rt.safety.tracking import TrackingMonitor
from famhri_rt.skills.advance import advance
from famhri_rt.skills.compile import LIQUID, SkillError
from famhri_rt.skills.free_spot import NoFreeSpot
from famhri_rt.skills.segment import Segment

from .channels import ContactSensor, Perception, TcpProbe
from .clock import SimClock, WallClock
from .config import ExecutorConfig
from .controller import Controller
from .injection import LoopInjection
from .offload import Offload, run_job
from .recorder import Recorder
from .retarget import moved, step_targets
from .segment_check import SegmentChecker
from .stop_request import StopRequest

ROBOT_PREFIX = "panda_"
#: Faults of the drive chain, after whose stop the joint brakes hold the arm (see :meth:`Executor._safe_stop`).
BRAKE_AT_REST: frozenset[str] = frozenset({FLT522_TRACKING_ERROR, FLT523_STALE_SENSOR})


@dataclass
class ExecutionResult:
    """How a run ended: completed or stopped, the faults, and the figures."""

    completed: bool
    steps_done: int
    faults: list[Fault] = field(default_factory=list)
    stop: StopReport | None = None
    stop_violations: list[Fault] = field(default_factory=list)
    missed_deadlines: int = 0
    duration_s: float = 0.0
    wall_s: float = 0.0
    recorder: Recorder = field(default_factory=Recorder)

    @property
    def metrics(self) -> dict[str, float]:
        """Figures of the run (see :meth:`Recorder.metrics`) plus duration and misses."""
        m = self.recorder.metrics()
        m.update(duration_s=self.duration_s, missed_deadlines=float(self.missed_deadlines),
                 realtime_factor=self.duration_s / self.wall_s if self.wall_s > 0 else 0.0)
        return m


class _Stopped(Exception):
    """Internal: a fault ended the segment (caught in :meth:`Executor.run`)."""

    def __init__(self, fault: Fault) -> None:
        self.fault = fault


class Executor:
    """Drives ``robot`` through plans; perception, contacts and the TCP probe are optional channels."""

    def __init__(self, robot: RobotBackend, perception: Perception, contacts: ContactSensor | None = None,
                 probe: TcpProbe | None = None, config: ExecutorConfig | None = None,
                 kinematics: PandaKinematics | None = None) -> None:
        self.robot, self.perception, self.contact_sensor, self.probe = robot, perception, contacts, probe
        self.cfg = config or ExecutorConfig()
        self.kin = kinematics or PandaKinematics()
        self.checker = SegmentChecker(FastPoseIK(IKSettings(limits=self.cfg.arm.joints)), SweptChecker(self.kin))  # Newton, then IPOPT
        self.inject = LoopInjection()  # fault injection at chosen ticks (tests, the fault campaign)
        self.on_tick: list[Callable[[int], None]] = []  # called after each tick (fault injection, viewers)
        self.unplanned_contact: tuple[str, str] | None = None  # what touched, for the fault report
        self.blocked_by: str | None = None  # what the exact-mesh sweep hit
        self.retargeted: list[tuple[int, str]] = []  # (step, object id) re-compiled because the object moved
        self.on_brake_tick: list[Callable[[int], None]] = []  # called after each tick of a safe stop
        self.offload: Offload | None = None  # where compiling and pre-segment checks run (None: inline)
        self.pace: Any = None  # a running clock shared with the caller's loop (used as is, never restarted)
        self.k = 0
        self.last_compute = self.last_lateness = 0.0  # the latest tick's compute time and wake-up lateness (s)
        self._stop = StopRequest()
        self._ctrl: Controller | None = None
        self.aborted: RobotAborted | None = None  # the robot's abort that ended the last run (FLT526)

    @property
    def overrun_ticks(self) -> set[int]:
        """Ticks that overrun their deadline on purpose (FLT508); same as ``inject.overrun_ticks``."""
        return self.inject.overrun_ticks

    @overrun_ticks.setter
    def overrun_ticks(self, ticks: set[int]) -> None:
        self.inject.overrun_ticks = set(ticks)

    def request_stop(self, reason: str) -> bool:
        """Stop the running plan: FLT521 with ``reason``, through the safe stop, within 2 ticks.

        Safe to call from any thread (and from an ``on_tick`` hook). Returns
        True when a run is executing: it will stop, or it is already in its
        safe stop; False when no run is executing (nothing to stop).
        """
        return self._stop.request(reason, self.k)

    def warm_up(self) -> None:
        """Build the controller (its QP and distance field: several ticks of work) and compute one command (the
        solvers' first call allocates), now, not at the first run's first tick; nothing is sent to the robot.
        The measured-state monitors' compiled kernels are loaded too (once per process: tens of ms, which a
        run's start, with the robot's motion already open, cannot afford)."""
        if self._ctrl is None:
            self._ctrl = Controller(self.kin, self.robot.read_state().q, self.perception.latest(), self.cfg)
            self._ctrl.tick(0)
        cfg = self.cfg
        TrackingMonitor(cfg.tracking_bound, cfg.tracking_tau, cfg.dt)

    # -- the loop --------------------------------------------------------------------------

    def run(self, plan: Plan) -> ExecutionResult:
        """Execute ``plan`` (already verified); returns the outcome, never raises on faults.

        A robot with a motion lifecycle (:class:`~famhri_rt.robot.MotionLifecycle`, the Franka) has its motion
        opened before the first command and closed after the last, safe stop included; a robot that refuses
        to open it ends the run at once with FLT526, nothing commanded.
        """
        self._stop.arm()
        self.aborted: RobotAborted | None = None
        lifecycle = isinstance(self.robot, MotionLifecycle)
        try:
            plan = self._setup(plan)  # before the motion opens: from then on the robot wants a command every cycle
            if lifecycle:
                try:
                    self.robot.begin_motion()  # type: ignore[attr-defined]
                except RobotAborted as exc:
                    self.aborted = exc
                    return ExecutionResult(False, 0, [_aborted_fault(exc, self.k)])
            result = self._run(plan)
            if lifecycle and self.aborted is None:
                try:
                    self.robot.end_motion()  # type: ignore[attr-defined]
                except RobotAborted as exc:
                    self.aborted = exc
                    result.completed = False
                    result.faults.append(_aborted_fault(exc, self.k))
            return result
        finally:
            self._stop.disarm()

    def _setup(self, plan: Plan) -> Plan:
        """A run's controller, monitors and records, from the robot's state now; returns ``plan`` with its
        pixels bound to the scene of the start."""
        cfg = self.cfg
        scene = self.perception.latest()
        plan = bind_pixels(plan, scene)  # pixels name what the camera saw at the start, not a later view
        if isinstance(self.robot, Brakes) and self.robot.brakes_engaged:
            self.robot.release_brakes()  # a new run: the last stop's brakes are let go
        st = self.robot.read_state()
        self.measured = st
        q0 = st.q if st.q_commanded is None else st.q_commanded  # a real arm's command stream goes on from q_d
        if self._ctrl is None:
            self._ctrl = Controller(self.kin, q0, scene, cfg)
        else:  # later runs keep the QP and the distance field (built once: several ticks' worth of work)
            self._ctrl.restart(q0, scene)
        self.ctrl = self._ctrl
        self.ctrl.inject = self.inject
        self.ctrl.gripper_width = st.gripper_width
        self.deadline = DeadlineMonitor(cfg.dt, cfg.paced, cfg.max_consecutive_misses, cfg.hard_bound)
        self.tracking = TrackingMonitor(cfg.tracking_bound, cfg.tracking_tau, cfg.dt)
        self.stale = StaleSensorMonitor(cfg.stale_ticks, cfg.stale_motion_speed)
        self.freshness = SceneFreshness(cfg.dt, cfg.scene_max_age)
        self.lost: LostObjectMonitor | None = None
        self.robot_paced = isinstance(self.robot, RobotPaced)  # the robot's state stream is the clock: never wait
        if self.robot_paced:
            self.clock = SimClock()
        else:
            self.clock = self.pace if self.pace is not None else (WallClock(cfg.dt) if cfg.paced else SimClock())
        self.rec = Recorder()
        self.k, self._t_start, self._wall0 = 0, st.t, time.perf_counter()
        self.segment: Segment | None = None
        self.held: str | None = scene.gripper.holding if scene.gripper is not None else None
        self._scene = scene
        self.retargeted = []
        self._picked_at: tuple[int, dict[str, tuple[float, float, float]]] | None = None
        return plan

    def _run(self, plan: Plan) -> ExecutionResult:
        cfg = self.cfg
        st = self.measured = self.robot.read_state()  # the motion's first state, where the robot opened one
        self._t_start = st.t
        q0 = st.q if st.q_commanded is None else st.q_commanded
        moved = float(np.max(np.abs(q0 - self.ctrl.state.q)))
        if moved > RESTART_RAD:  # the robot's command moved since the setup: begin again from it
            self.ctrl.restart(q0, self._scene)
        elif moved > 0.0:  # rounding (franka-sim's q_d between and in motions: 4e-7 rad): the filter continues q_d
            self.ctrl.catch_up(0, JointCommandState(q0, np.zeros_like(q0), np.zeros_like(q0)))
        result = ExecutionResult(False, 0, recorder=self.rec)
        sym = initial_state(self._scene)
        if self.pace is None:
            self.clock.start()
        try:
            for i in range(len(plan.steps)):
                scene = self._poll_scene(depends=True)
                sym = _refresh(sym, scene)
                sym = self._repick_if_moved(plan, i, sym, scene)
                segments, scene = self._run_step(plan, i, sym, scene)
                sym = advance(plan, i, sym, scene, segments, cfg.skills.geometry)
                result.steps_done = i + 1
            self.segment = None
            self._hold(cfg.settle_time)
            result.completed = True
        except _Stopped as stop:
            self._stop.stopping()  # a later request changes nothing: the arm is already stopping
            result.faults.append(stop.fault)
            result.stop, result.stop_violations = self._safe_stop(stop.fault)
        result.missed_deadlines = self.deadline.missed
        result.duration_s = self.robot.read_state().t - self._t_start
        result.wall_s = time.perf_counter() - self._wall0
        return result

    def _run_step(self, plan: Plan, i: int, sym: PlanState, scene: Scene) -> tuple[list[Segment], Scene]:
        """Compile step ``i`` and run its segments; re-compile when a target moved (at most 3 times).

        Returns the segments that ran last and the scene they were compiled against.
        """
        segments = self._compile(plan, i, sym, scene)
        targets = step_targets(plan.steps[i], scene, sym.holding)
        self._picked_at = (i, targets) if isinstance(plan.steps[i], Pick) and targets else None
        pending, retargets = list(segments), 0
        while pending:
            seg = pending.pop(0)
            if targets and seg.kind == "move" and len(pending) < len(segments) - 1:
                gone = moved(targets, self._scene)
                if gone:
                    if retargets == 3:
                        raise _Stopped(Fault(FLT517_STEP_NOT_EXECUTABLE, self.k, {"step": float(i)},
                                             f"target {gone[0]} keeps moving"))
                    retargets += 1
                    self.retargeted.append((i, gone[0]))
                    scene = self._scene
                    sym = _refresh(sym, scene)
                    segments = self._compile(plan, i, sym, scene, f"target {gone[0]} moved")
                    targets = step_targets(plan.steps[i], scene, sym.holding)
                    if self._picked_at is not None:
                        self._picked_at = (i, targets)
                    pending = list(segments)
                    continue
            self._run_segment(seg)
        return segments, scene

    def _repick_if_moved(self, plan: Plan, i: int, sym: PlanState, scene: Scene) -> PlanState:
        """Before the grasp of a pick: if the picked object moved since the pick ran, run the pick again."""
        picked = self._picked_at
        if not isinstance(plan.steps[i], CloseGripper) or picked is None or sym.picked is None or sym.holding is not None:
            return sym
        j, targets = picked
        gone = moved(targets, scene)
        if not gone:
            return sym
        self.retargeted.append((j, gone[0]))
        segments, scene = self._run_step(plan, j, sym, scene)
        return advance(plan, j, sym, scene, segments, self.cfg.skills.geometry)

    def _compile(self, plan: Plan, i: int, sym: PlanState, scene: Scene, why: str = "") -> list[Segment]:
        self.ctrl.set_scene(scene)
        ref = self.ctrl.reference.state
        try:
            return self._off("compile", plan, i, sym, scene, ref.p, ref.R, self.cfg.skills)
        except (SkillError, NoFreeSpot, KeyError) as exc:
            detail = f"{why}: {exc}" if why else str(exc)
            raise _Stopped(Fault(FLT517_STEP_NOT_EXECUTABLE, self.k, {"step": float(i)}, detail)) from exc

    def _off(self, job: str, *args: object) -> Any:
        """Run ``job`` ("compile": :func:`compile_step`; "check": the pre-segment check) inline, or, with an
        :attr:`offload`, in another process while the loop holds the arm still, one tick at a time (a stop
        request, a fault or a stale scene during the wait stops as in any tick)."""
        if self.offload is None:
            return run_job(job, args, self.checker)
        ticket = self.offload.submit(job, args)
        while True:
            done, value = self.offload.poll(ticket)
            if done:
                break
            self._tick()
        if isinstance(value, BaseException):
            raise value
        return value

    def _poll_scene(self, depends: bool, tick: int | None = None) -> Scene:
        """Poll perception; a new scene object replaces the old one (FLT525 if it is too old while needed).
        ``tick`` is the loop's tick for the freshness rule (default the current one)."""
        k = self.k if tick is None else tick
        scene = self.perception.latest()
        if scene is not self._scene:
            self._scene = scene
            self.freshness.delivered(k)
            self.ctrl.set_scene(scene)
        fault = self.freshness.check(k, depends)
        if fault is not None:
            raise _Stopped(fault)
        return scene

    def _scene_work(self, k: int) -> None:
        """Tick ``k``'s scene poll (every ``scene_period`` ticks) and the perceived lost-object rule; on a robot
        that paces the loop it runs in the robot's slack time (:meth:`_step_robot`)."""
        seg = self.segment
        scene = self._poll_scene(depends=seg is not None and seg.kind == "move", tick=k + 1)
        if self.lost is not None:
            self._check_perceived(k, scene)

    def _tick(self) -> None:
        """One period: controller, command, physics/pacing, measured state, hooks, checks.

        The tick's compute time (deadline rule, recorder) is the controller's
        and the measured-state monitors', never the physics step or the pacing;
        with ``cfg.cpu_time`` it is the loop thread's CPU time. On a robot that
        paces the loop the controller's command was prepared in the previous
        cycle's slack time (:meth:`_step_robot`), so the compute time is the
        strict part: the measured state's checks and the write.
        """
        k, cfg, inj = self.k, self.cfg, self.inject
        now = time.thread_time if cfg.cpu_time else time.perf_counter
        t0 = now()
        out = self.ctrl.tick(k)
        self.last, self.commanded = out, out.command
        if out.fault is None:
            c = out.command
            self.robot.write_command(JointCommand(c.q, c.dq))
        elif self.robot_paced:
            # No command for this cycle: stepping would send the last one again, a waypoint that stands still
            # for a period (libfranka's velocity-discontinuity reflex). The safe stop starts now, in this
            # cycle, from the robot's own commanded state, and its first command is this cycle's.
            m = self.measured
            if m is not None and m.dq_commanded is not None:
                self.ctrl.catch_up(0, JointCommandState(m.q_commanded, m.dq_commanded, m.ddq_commanded))
            raise _Stopped(out.fault)
        compute = now() - t0
        injected = k in inj.overrun_ticks
        if injected and cfg.paced:
            t_wall = time.perf_counter()
            time.sleep(2 * cfg.dt)
            compute += time.perf_counter() - t_wall
        late = self.clock.wait(k)
        stall = inj.stall_ticks.get(k)
        if stall:
            stall_after_write = getattr(self.robot, "stall_after_write", None)
            if stall_after_write is not None:
                stall_after_write(stall)
            else:
                time.sleep(stall)
        poll = k % cfg.scene_period == 0
        deferred = self._step_robot(k, poll)
        if self.robot_paced:  # states the robot sent that the loop never read
            late = max(0.0, self.robot.period_s - cfg.dt)  # type: ignore[attr-defined]
        self.last_lateness = late
        self.rec.lateness.append(late)
        t1 = now()
        meas = self.measured = self.robot.read_state()
        missed = int(round(late / cfg.dt)) if self.robot_paced else 0
        if missed and out.fault is None and meas.dq_commanded is not None:  # the robot extrapolated our command
            self.ctrl.catch_up(missed, JointCommandState(meas.q_commanded, meas.dq_commanded, meas.ddq_commanded))
        measured_fault = None
        if out.fault is None:  # the measured state against what was commanded (counted in the tick's compute time)
            # the robot's own reference where it reports one: after a lost cycle it is not our last command
            q_ref = meas.q_commanded if meas.q_commanded is not None else out.command.q
            measured_fault = (self.tracking.check(k, q_ref, meas.q)
                              or self.stale.check(k, meas.q, out.command.dq, meas.t)
                              or (self.lost.check_width(k, meas.gripper_width) if self.lost is not None else None))
        compute += now() - t1
        self.last_compute = compute
        seg = self.segment
        tcp = self.probe.tcp_position() if self.probe is not None else None
        st_t = k * cfg.dt
        self.rec.tick(k, st_t, compute, out.command.q, out.command.dq, out.reference.p, tcp,
                      bool(seg is not None and seg.transit), out.min_distance)
        self.k += 1
        for hook in self.on_tick:
            hook(k)
        fault = out.fault or self.deadline.check(k, compute, injected, inj.compute_times.get(k))
        if fault is None and (req := self._stop.pending()) is not None:
            fault = Fault(FLT521_EXTERNAL_STOP, k, {"requested_tick": float(req[1])}, req[0])
        fault = fault or measured_fault
        if fault is None and k % cfg.contact_period == 0:
            fault = self._contact_fault(k)
        if fault is not None:
            raise _Stopped(fault)
        if deferred is not None:
            raise deferred
        if poll and not self.robot_paced:
            self._scene_work(k)

    def _step_robot(self, k: int, poll: bool = False) -> _Stopped | None:
        """:meth:`RobotBackend.step`; a robot that aborts the motion (a reflex) ends the run with FLT526.

        On a robot that paces the loop, the work that need not delay the command runs between sending it
        and awaiting the next state (:class:`~famhri_rt.robot.RobotPaced`), in the time the loop would
        otherwise wait: tick ``k``'s scene work (``poll``), then the next tick's command
        (:meth:`Controller.prepare`; not when this tick ends a move). The strict part of a tick is left with
        the measured state's checks and the write. A stop the scene work asks for is returned, to be raised
        where the poll's stop always was: after the tick's own checks."""
        deferred: list[_Stopped] = []

        def slack() -> None:
            if poll:
                try:
                    self._scene_work(k)
                except _Stopped as stop:
                    deferred.append(stop)
                    return
            seg = self.segment
            if seg is None or not (seg.kind == "move" and self._arrived(seg)):
                self.ctrl.prepare(k + 1)

        try:
            if self.robot_paced:
                self.robot.step(between=slack)  # type: ignore[call-arg]
            else:
                self.robot.step()
        except RobotAborted as exc:
            self.aborted = exc
            raise _Stopped(_aborted_fault(exc, k)) from exc
        return deferred[0] if deferred else None

    def _check_perceived(self, k: int, scene: Scene) -> None:
        lost = self.lost
        assert lost is not None
        o = scene.object(lost.object_id)
        tcp = self.kin.tcp_pose(self.measured.q).translation
        fault = lost.check_perceived(k, None if o is None else tuple(float(v) for v in o.position),  # type: ignore[arg-type]
                                     (float(tcp[0]), float(tcp[1]), float(tcp[2])))
        if fault is not None:
            raise _Stopped(fault)

    def _contact_fault(self, k: int) -> Fault | None:
        if self.contact_sensor is None:
            return None
        seg = self.segment
        held = seg.holding if seg is not None else self.held
        allowed = (seg.contact_ok if seg is not None else frozenset()) | {LIQUID}
        for c in self.contact_sensor.contacts():
            if c.force < self.cfg.contact_force:
                continue
            robot_a, robot_b = c.a.startswith(ROBOT_PREFIX), c.b.startswith(ROBOT_PREFIX)
            if robot_a and robot_b:
                if _not_adjacent(c.a, c.b):
                    self.unplanned_contact = (c.a, c.b)
                    return Fault(FLT514_UNPLANNED_CONTACT, k, {"force": c.force})
                continue
            if robot_a or robot_b:
                other = c.b if robot_a else c.a
            elif held is not None and held in (c.a, c.b):
                other = c.b if c.a == held else c.a
            else:
                continue
            if other not in allowed and other != held:
                self.unplanned_contact = (c.a, c.b)
                return Fault(FLT514_UNPLANNED_CONTACT, k, {"force": c.force})
        return None

    # -- segments --------------------------------------------------------------------------

    def _run_segment(self, seg: Segment) -> None:
        cfg = self.cfg
        self.segment = seg
        self.ctrl.exclude = seg.approach | ({seg.holding} if seg.holding else frozenset())
        self._check_stop_request()
        if seg.kind == "move":
            ref = self.ctrl.reference.state
            pre = self._off("check", seg, self.ctrl.state.q, self.ctrl.scene, self.ctrl.gripper_width, ref.p, ref.R)
            if pre.q_goal is None:
                raise _Stopped(Fault(FLT519_SEGMENT_UNREACHABLE, self.k, {"step": float(seg.step)}))
            if pre.blocked_by is not None:
                self.blocked_by = pre.blocked_by
                raise _Stopped(Fault(FLT518_SWEPT_COLLISION, self.k, {"step": float(seg.step), "clearance_m": pre.clearance}))
            self._check_stop_request()
            self.ctrl.q_nom = pre.q_goal
            limits = replace(cfg.motion, v_max=min(seg.speed or cfg.motion.v_max, cfg.motion.v_max),
                             w_max=min(seg.turn_speed or cfg.motion.w_max, cfg.motion.w_max))
            ref = self.ctrl.reference.state
            length = float(np.linalg.norm(seg.position - ref.p))
            angle = float(np.linalg.norm(log3(seg.rotation @ ref.R.T)))
            budget = length / limits.v_max + angle / limits.w_max + cfg.segment_slack
            self.ctrl.set_target(seg.position, seg.rotation, limits)
            end = self.k + int(budget / cfg.dt)
            while not self._arrived(seg):
                if self.k > end:
                    raise _Stopped(Fault(FLT515_SEGMENT_TIMEOUT, self.k, {"budget_s": budget}))
                self._tick()
                self._check_blocked()
        elif seg.kind == "gripper":
            if seg.holding is None:
                self.lost = None  # releasing: nothing to lose any more
            self.robot.command_gripper(GripperCommand(seg.width, seg.force if seg.force else 70.0))  # type: ignore[arg-type]
            self._settle_gripper(seg)
        else:
            self._hold(seg.duration)

    def _check_stop_request(self) -> None:
        """Between ticks (before a segment's checks and after them): honour a pending external stop."""
        req = self._stop.pending()
        if req is not None:
            raise _Stopped(Fault(FLT521_EXTERNAL_STOP, self.k, {"requested_tick": float(req[1])}, req[0]))

    def _check_blocked(self) -> None:
        """FLT520 when a proxy sits at the dampers' safety distance while the TCP lags its reference."""
        out, cfg = self.last, self.cfg
        if out.min_distance >= cfg.diffik.dampers.d_safe + cfg.blocked_distance:
            return
        lag = math.dist(out.reference.p, out.tcp)
        if lag > cfg.blocked_lag:
            raise _Stopped(Fault(FLT520_PATH_BLOCKED, self.k, {"distance_m": out.min_distance, "lag_m": lag}))

    def _arrived(self, seg: Segment) -> bool:
        if self.ctrl.prepared or not self.ctrl.reference.finished:  # a tick is prepared only before arrival
            return False
        pose = self.kin.tcp_pose(self.ctrl.state.q)
        e_p = float(np.linalg.norm(pose.translation - seg.position))
        e_r = float(np.linalg.norm(log3(seg.rotation @ pose.rotation.T)))
        return e_p < self.cfg.position_tolerance and e_r < self.cfg.rotation_tolerance

    def _settle_gripper(self, seg: Segment) -> None:
        cfg = self.cfg
        still_ticks = int(cfg.gripper_settle / cfg.dt)
        end = self.k + int(cfg.gripper_timeout / cfg.dt)
        last, still = self.measured.gripper_width, 0
        while still < still_ticks:
            if self.k > end:
                raise _Stopped(Fault(FLT515_SEGMENT_TIMEOUT, self.k, {"gripper_width": last}))
            self._tick()
            w = self.measured.gripper_width
            self.ctrl.gripper_width = w
            still = still + 1 if abs(w - last) < cfg.gripper_still * cfg.dt else 0
            last = w
        if seg.name == "grasp":
            self._check_grasp(seg.holding, last)
        self.held = seg.holding
        if seg.name == "grasp" and seg.holding is not None:
            self._watch_held(seg.holding, last)

    def _check_grasp(self, oid: str | None, width: float) -> None:
        """FLT516 when the settled finger distance ``width`` (m) shows no grasp: closed to under 5 mm (on
        nothing), or still wider than ``oid``'s widest horizontal extent plus ``grasp_width_margin`` (the
        fingers did not close onto it: a jammed or failed drive)."""
        if width < 0.005:
            raise _Stopped(Fault(FLT516_GRASP_MISSED, self.k, {"gripper_width": width}, "the fingers closed on nothing"))
        o = self._scene.object(oid) if oid is not None else None
        if o is None:
            return
        span = o.horizontal_extent
        if width > span + self.cfg.grasp_width_margin:
            raise _Stopped(Fault(FLT516_GRASP_MISSED, self.k, {"gripper_width": width, "object_width": span},
                                 f"the fingers did not close onto {oid}"))

    def _watch_held(self, oid: str, width: float) -> None:
        """Start the lost-object rule for ``oid`` grasped at finger width ``width`` (m)."""
        o = self._scene.object(oid)
        if o is None:
            return
        p = tuple(float(v) for v in o.position)
        tcp = self.kin.tcp_pose(self.measured.q).translation
        self.lost = LostObjectMonitor(oid, width, math.dist(p, tcp.tolist()), p,  # type: ignore[arg-type]
                                      self.cfg.lost_width_margin, self.cfg.lost_offset_margin)

    def _hold(self, duration: float) -> None:
        for _ in range(int(round(duration / self.cfg.dt))):
            self._tick()

    # -- stop ------------------------------------------------------------------------------

    def _safe_stop(self, fault: Fault, hold: float = 0.2) -> tuple[StopReport, list[Fault]]:
        """Brake to rest within the limits, hold ``hold`` s; returns the report and any limit broken on the way.

        After a fault of the drive chain (``BRAKE_AT_REST``: the joints cannot follow, or their readings went
        stale), the joint brakes are engaged once the command is at rest, when the robot has them
        (:class:`~famhri_rt.robot.Brakes`): the servo is then not trusted to hold the arm.
        """
        cfg = self.cfg
        if self.aborted is not None:
            return self._passive_stop(fault), []
        stop = SafeStop(fault, self.ctrl.state, self.k, cfg.dt, brake_limits(cfg.arm.joints))
        monitor = cfg.monitor()
        monitor.seed(self.ctrl.state.dq, self.ctrl.state.ddq)
        violations: list[Fault] = []
        now = time.thread_time if cfg.cpu_time else time.perf_counter
        rest_for, limit = 0, self.k + int(10.0 / cfg.dt)
        while rest_for < int(hold / cfg.dt) and self.k < limit:
            t0 = now()
            s = self.commanded = stop.step()
            v = monitor.check(self.k, s.q, s.dq)
            if v is not None:
                violations.append(v)
            self.robot.write_command(JointCommand(s.q, s.dq))
            self.last_compute = now() - t0
            self.last_lateness = self.clock.wait(self.k)
            try:
                self.robot.step()
            except RobotAborted as exc:  # a reflex during the stop: the robot brakes by itself from here
                self.aborted = exc
                violations.append(_aborted_fault(exc, self.k))
                return self._passive_stop(fault, stop.start_tick), violations
            for hook in self.on_brake_tick:
                hook(self.k)
            self.k += 1
            rest_for = rest_for + 1 if stop.at_rest else 0
            if rest_for == 1 and fault.code in BRAKE_AT_REST and isinstance(self.robot, Brakes):
                self.robot.engage_brakes()
        return stop.report(), violations


    def _passive_stop(self, fault: Fault, start_tick: int | None = None, hold: float = 0.2) -> StopReport:
        """After the robot aborted the motion it takes no command and brakes by itself: read its state until
        the measured joint speeds stay below ``rest_speed`` for ``hold`` s (at most 10 s); the rest tick is
        when they first did. Every tick is logged (the brake-tick hooks run) so that the record is complete."""
        cfg, start = self.cfg, self.k if start_tick is None else start_tick
        rest_tick, still, limit = None, 0, self.k + int(10.0 / cfg.dt)
        while still < int(hold / cfg.dt) and self.k < limit:
            try:
                self.robot.step()
                meas = self.measured = self.robot.read_state()
            except RobotAborted:  # the connection is gone: nothing more can be read
                break
            self.commanded = JointCommandState(meas.q, meas.dq, np.zeros_like(meas.q))
            for hook in self.on_brake_tick:
                hook(self.k)
            self.k += 1
            if float(np.max(np.abs(meas.dq))) < cfg.rest_speed:
                still += 1
                rest_tick = self.k if rest_tick is None else rest_tick
            else:
                still, rest_tick = 0, None
        return StopReport(fault, start, rest_tick)


#: rad: a difference between the set-up command and the motion's first ``q_d`` above which the run's controller
#: is built again (below it only the jerk filter continues from ``q_d``: the reference absorbs the rest).
RESTART_RAD = 1e-4


def _aborted_fault(exc: RobotAborted, tick: int) -> Fault:
    """FLT526 for an abort of the robot, its library's exception and reason in the detail."""
    return Fault(FLT526_ROBOT_REFLEX, tick, {}, f"{exc.kind}: {exc.reason}")


def _refresh(sym: PlanState, scene: Scene) -> PlanState:
    """The symbolic state with object centres from the newest scene (supports and the held object kept)."""
    objects = dict(sym.objects)
    for o in scene.objects:
        old = objects.get(o.id)
        support = old.support if old is not None else "table"
        objects[o.id] = ObjectPose(o.position, support)
    return replace(sym, objects=objects)


def _not_adjacent(a: str, b: str) -> bool:
    """Robot parts that touch by design (hand and fingers, consecutive links) are not a fault."""
    hand = {"panda_hand", "panda_leftfinger", "panda_rightfinger", "panda_link7", "panda_link8"}
    if a in hand and b in hand:
        return False
    na, nb = a.removeprefix("panda_link"), b.removeprefix("panda_link")
    return not (na.isdigit() and nb.isdigit() and abs(int(na) - int(nb)) <= 1)
