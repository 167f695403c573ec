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
  that closes to under 5 mm has missed, FLT516);
- ``wait``: its duration has passed.

A move whose TCP lags its reference by more than ``blocked_lag`` while a
proxy sits at the dampers' safety distance is blocked (FLT520): something
stands in the way and the arm stops instead of pushing on.

Every tick the monitors (controller), the deadline rule and, every
``contact_period`` ticks, the unplanned-contact rule run; the first fault
starts the safe stop (a Ruckig brake to rest within the limits, then hold),
and the run ends with a report. Nothing raises out of the loop.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from famhri_rt.dsl.bind import bind_pixels
from famhri_rt.dsl.primitives import Plan
from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.state import ObjectPose, PlanState, initial_state
from famhri_rt.collision.swept import SweptChecker
from famhri_rt.kinematics.ik import PandaIK
from famhri_rt.kinematics.panda import PandaKinematics
from famhri_rt.kinematics.so3 import log3
from famhri_rt.robot import GripperCommand, JointCommand, RobotBackend
from famhri_rt.safety.deadline import DeadlineMonitor
from famhri_rt.safety.faults import (FLT514_UNPLANNED_CONTACT, FLT515_SEGMENT_TIMEOUT, FLT516_GRASP_MISSED,
                                     FLT517_STEP_NOT_EXECUTABLE, FLT518_SWEPT_COLLISION, FLT519_SEGMENT_UNREACHABLE,
                                     FLT520_PATH_BLOCKED, Fault)
from famhri_rt.safety.monitors import JointMonitor
from famhri_rt.safety.safe_stop import SafeStop, StopReport
from famhri_rt.skills.advance import advance
from famhri_rt.skills.compile import LIQUID, SkillError, compile_step
from famhri_rt.skills.free_spot import NoFreeSpot
from famhri_rt.skills.segment import Segment

from .channels import ContactSensor, Perception, TcpProbe
from .clock import SimClock, WallClock
from .config import ExecutorConfig
from .controller import Controller
from .recorder import Recorder
from .segment_check import SegmentChecker

ROBOT_PREFIX = "panda_"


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
        self.checker = SegmentChecker(PandaIK(), SweptChecker(self.kin))
        self.overrun_ticks: set[int] = set()  # fault injection: ticks that overrun their deadline
        self.on_tick: list[Callable[[int], None]] = []  # called after each tick (fault injection, viewers)
        self.unplanned_contact: tuple[str, str] | None = None  # what touched, for the fault report
        self.blocked_by: str | None = None  # what the exact-mesh sweep hit

    # -- the loop --------------------------------------------------------------------------

    def run(self, plan: Plan) -> ExecutionResult:
        """Execute ``plan`` (already verified); returns the outcome, never raises on faults."""
        cfg = self.cfg
        scene = self.perception.latest()
        plan = bind_pixels(plan, scene)  # pixels name what the camera saw at the start, not a later view
        st = self.robot.read_state()
        self.ctrl = Controller(self.kin, st.q, scene, cfg)
        self.ctrl.gripper_width = st.gripper_width
        self.deadline = DeadlineMonitor(cfg.dt, cfg.paced, cfg.max_consecutive_misses, cfg.hard_bound)
        self.clock = WallClock(cfg.dt) if cfg.paced else SimClock()
        self.rec = Recorder()
        self.k, self._t_start, self._wall0 = 0, st.t, time.perf_counter()
        self.segment: Segment | None = None
        self.held: str | None = scene.gripper.holding if scene.gripper is not None else None
        result = ExecutionResult(False, 0, recorder=self.rec)
        sym = initial_state(scene)
        self.clock.start()
        try:
            for i in range(len(plan.steps)):
                scene = self.perception.latest()
                self.ctrl.set_scene(scene)
                sym = _refresh(sym, scene)
                ref = self.ctrl.reference.state
                try:
                    segments = compile_step(plan, i, sym, scene, ref.p, ref.R, cfg.skills)
                except (SkillError, NoFreeSpot, KeyError) as exc:
                    raise _Stopped(Fault(FLT517_STEP_NOT_EXECUTABLE, self.k, {"step": float(i)})) from exc
                for seg in segments:
                    self._run_segment(seg)
                sym = advance(plan, i, sym, scene, segments, cfg.skills.geometry)
                result.steps_done = i + 1
            self.segment = None
            self._hold(cfg.settle_time)
            result.completed = True
        except _Stopped as stop:
            result.faults.append(stop.fault)
            result.stop, result.stop_violations = self._safe_stop(stop.fault)
        result.missed_deadlines = self.deadline.missed
        result.duration_s = self.robot.read_state().t - self._t_start
        result.wall_s = time.perf_counter() - self._wall0
        return result

    def _tick(self) -> None:
        """One period: controller, command, deadline, physics/pacing, contacts, perception."""
        k, cfg = self.k, self.cfg
        t0 = time.perf_counter()
        out = self.ctrl.tick(k)
        self.last = out
        if out.fault is None:
            c = out.command
            self.robot.write_command(JointCommand(c.q, c.dq))
        compute = time.perf_counter() - t0
        injected = k in self.overrun_ticks
        if injected:
            time.sleep(2 * cfg.dt)
            compute = time.perf_counter() - t0
        late = self.clock.wait(k)
        self.rec.lateness.append(late)
        self.robot.step()
        seg = self.segment
        tcp = self.probe.tcp_position() if self.probe is not None else None
        st_t = k * cfg.dt
        self.rec.tick(k, st_t, compute, out.command.q, out.command.dq, out.reference.p, tcp,
                      bool(seg is not None and seg.transit), out.min_distance)
        self.k += 1
        for hook in self.on_tick:
            hook(k)
        fault = out.fault or self.deadline.check(k, compute, injected)
        if fault is None and k % cfg.contact_period == 0:
            fault = self._contact_fault(k)
        if fault is not None:
            raise _Stopped(fault)
        if k % cfg.scene_period == 0:
            self.ctrl.set_scene(self.perception.latest())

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
        if seg.kind == "move":
            ref = self.ctrl.reference.state
            pre = self.checker.check(seg, self.ctrl.state.q, self.ctrl.scene, self.ctrl.gripper_width, ref.p, ref.R)
            if pre.q_goal is None:
                raise _Stopped(Fault(FLT519_SEGMENT_UNREACHABLE, self.k, {"step": float(seg.step)}))
            if pre.blocked_by is not None:
                self.blocked_by = pre.blocked_by
                raise _Stopped(Fault(FLT518_SWEPT_COLLISION, self.k, {"step": float(seg.step), "clearance_m": pre.clearance}))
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
            self.robot.command_gripper(GripperCommand(seg.width, seg.force if seg.force else 70.0))  # type: ignore[arg-type]
            self._settle_gripper(seg)
        else:
            self._hold(seg.duration)

    def _check_blocked(self) -> None:
        """FLT520 when a proxy sits at the dampers' safety distance while the TCP lags its reference."""
        out, cfg = self.last, self.cfg
        if out.min_distance >= cfg.diffik.dampers.d_safe + cfg.blocked_distance:
            return
        lag = math.dist(out.reference.p, out.tcp)
        if lag > cfg.blocked_lag:
            raise _Stopped(Fault(FLT520_PATH_BLOCKED, self.k, {"distance_m": out.min_distance, "lag_m": lag}))

    def _arrived(self, seg: Segment) -> bool:
        if not self.ctrl.reference.finished:
            return False
        pose = self.kin.tcp_pose(self.ctrl.state.q)
        e_p = float(np.linalg.norm(pose.translation - seg.position))
        e_r = float(np.linalg.norm(log3(seg.rotation @ pose.rotation.T)))
        return e_p < self.cfg.position_tolerance and e_r < self.cfg.rotation_tolerance

    def _settle_gripper(self, seg: Segment) -> None:
        cfg = self.cfg
        still_ticks = int(cfg.gripper_settle / cfg.dt)
        end = self.k + int(cfg.gripper_timeout / cfg.dt)
        last, still = self.robot.read_state().gripper_width, 0
        while still < still_ticks:
            if self.k > end:
                raise _Stopped(Fault(FLT515_SEGMENT_TIMEOUT, self.k, {"gripper_width": last}))
            self._tick()
            w = self.robot.read_state().gripper_width
            self.ctrl.gripper_width = w
            still = still + 1 if abs(w - last) < cfg.gripper_still * cfg.dt else 0
            last = w
        if seg.name == "grasp" and last < 0.005:
            raise _Stopped(Fault(FLT516_GRASP_MISSED, self.k, {"gripper_width": last}))
        self.held = seg.holding

    def _hold(self, duration: float) -> None:
        for _ in range(int(round(duration / self.cfg.dt))):
            self._tick()

    # -- stop ------------------------------------------------------------------------------

    def _safe_stop(self, fault: Fault, hold: float = 0.2) -> tuple[StopReport, list[Fault]]:
        """Brake to rest within the limits, hold ``hold`` s; returns the report and any limit broken on the way."""
        cfg = self.cfg
        stop = SafeStop(fault, self.ctrl.state, self.k, cfg.dt)
        monitor = JointMonitor(cfg.dt)
        monitor.seed(self.ctrl.state.dq, self.ctrl.state.ddq)
        violations: list[Fault] = []
        rest_for, limit = 0, self.k + int(10.0 / cfg.dt)
        while rest_for < int(hold / cfg.dt) and self.k < limit:
            s = stop.step()
            v = monitor.check(self.k, s.q, s.dq)
            if v is not None:
                violations.append(v)
            self.robot.write_command(JointCommand(s.q, s.dq))
            self.clock.wait(self.k)
            self.robot.step()
            self.k += 1
            rest_for = rest_for + 1 if stop.at_rest else 0
        return stop.report(), violations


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
