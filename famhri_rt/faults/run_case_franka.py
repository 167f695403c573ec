"""Run cases on a Franka Research 3 through libfranka and keep their records (``famhri faults --robot franka:HOST``).

Composition (a composition root, like :mod:`.run_case` for the MuJoCo Panda):

- the case's scene is the MuJoCo scenario's scene for (plan, seed) exported as the scene model (as
  ``benchmarks/bench_franka.py`` does); the plan is split into parts, one grasped object each
  (:mod:`.franka_parts`), and a case runs the part in which its moment first comes. A later part starts
  from the scene the part before left: that part is run once without a fault (the *prelude*) and the
  scene feed's objects at its end are the next part's scene;
- each part is verified with ``ReachabilityCheck(cfg.skills, arm=FR3_ARM)`` on its scene;
- the executor runs through a :class:`~famhri_rt.robots.franka_session.FrankaSession` (job-process
  offload, ``SceneFileFeed``, ``ExecutorConfig(paced=True, cpu_time=True, arm=FR3_ARM)``), with the
  executor's :class:`~.command_log.CommandLog` and a :class:`~.trigger.MomentTrigger` in its hooks;
- on ``127.0.0.1`` the campaign runs franka-sim itself (:class:`FrankaSimServer`, off the loop's CPU,
  both enforcement flags) with the part's object width; one franka-sim and one session serve every case
  of consecutive parts of the same width, and franka-sim restarts (a new session) when the width changes.
  A taken port (another developer's franka-sim) is waited out, up to :data:`PORT_BUSY_WAIT_S`. On
  another host the robot is used as it is (no width, no lost-command count).

Every case starts alike: after a robot abort (FLT526) ``arm.recover()``, the fingers opened, and a
verified joint move (:mod:`famhri_rt.robots.joint_move`) back to ``READY_Q``; its injections are fresh.

Only faults that act on the executor itself are injected (:data:`FRANKA_FAULTS`: its ``LoopInjection``
and ``request_stop``): there is no world to push, no sensor to bias. Effects are not judged (no ground
truth); the record keeps what the robot gives (:mod:`.record`): codes, the stop in ticks and in the
robot's clock (the sum of ``readOnce``'s ``Duration``) against the FR3 brake bound
(``brake_time_bound(FR3)``, 0.590 s), the commanded stop kinematics against the FR3 limits, reflexes
(FLT526 count), missed states, libfranka's success rate, franka-sim's lost commands.

:func:`run_franka_cases` never raises for a case: an exception becomes the record's ``error`` and the
session is opened again for the next one. It runs in the calling thread (libfranka's loop thread) and
always closes its sessions (the thread's scheduling is restored) and stops the franka-sim it started.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .cases import Case
from .catalog import FAULT_TYPES
from .command_log import CommandLog
from .context import FaultContext, case_rng
from .franka_parts import PlanPart, moment_part, plan_parts
from .judge import judge
from .record import CaseRecord
from .stop_log import record_stop_kinematics, stop_kinematics
from .trigger import MomentTrigger

#: The fault types that need no world or sensor: they act on the executor's LoopInjection or request_stop.
FRANKA_FAULTS: tuple[str, ...] = ("single_overrun", "consecutive_misses", "hard_overrun", "qp_failure", "non_finite",
                                  "request_stop")
#: Hosts on which the campaign runs franka-sim itself.
LOCAL_HOSTS: tuple[str, ...] = ("127.0.0.1", "localhost")
#: Seconds to wait while franka-sim's port is taken (someone else's franka-sim).
PORT_BUSY_WAIT_S = 600.0
OPEN_WIDTH = 0.075  # m: the fingers count as open above this
REST_MEASURED = 5e-3  # rad/s: the arm counts as at rest at the end when every measured joint is slower


@dataclass(frozen=True)
class FrankaTarget:
    """Where the cases run: ``host`` (``franka:HOST``) and the arm model (the FR3's)."""

    host: str
    arm: Any

    @property
    def runs_franka_sim(self) -> bool:
        """Whether the campaign starts franka-sim itself (a local host)."""
        return self.host in LOCAL_HOSTS


@dataclass
class _PlanRun:
    """One (plan, seed): its MuJoCo scene, JSON steps, parts, and the scene each part starts from."""

    plan: str
    seed: int
    steps: list[dict[str, Any]]
    parts: list[PlanPart]
    scenes: dict[int, Any] = field(default_factory=dict)
    why_no_scene: dict[int, str] = field(default_factory=dict)

    def width(self, part: PlanPart) -> float | None:
        """franka-sim's object width for ``part``: the grasped object's ``horizontal_extent`` (m) or None."""
        scene = self.scenes.get(0)
        o = scene.object(part.grasped) if (scene is not None and part.grasped) else None
        return round(float(o.horizontal_extent), 4) if o is not None else None


def _prepare(plan: str, seed: int) -> _PlanRun:
    from famhri_rt.appendix import COMMANDS
    from famhri_rt.dsl.analysis import analyse
    from famhri_rt.dsl.bind import bind_pixels
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.world import build_world

    scenario, build = COMMANDS[plan]
    scene = SimChannels(build_world(scenario, seed)).latest()
    steps = build(scene)
    analysis = analyse(json.dumps(steps), scene)
    if not analysis.ok or analysis.plan is None:
        run = _PlanRun(plan, seed, steps, [PlanPart(0, 0, tuple(steps), (), None)])
        run.why_no_scene[0] = "the plan does not verify on the MuJoCo scene"
        return run
    run = _PlanRun(plan, seed, steps, plan_parts(steps, bind_pixels(analysis.plan, scene)))
    run.scenes[0] = scene
    return run


class _Robot:
    """The franka-sim (when local) and the session in use; reopened when the width changes or a case broke."""

    def __init__(self, target: FrankaTarget) -> None:
        from famhri_rt.executor.config import ExecutorConfig

        self.target = target
        self.cfg = ExecutorConfig(paced=True, cpu_time=True, arm=target.arm)
        self.sim: Any = None
        self.session: Any = None
        self.width: Any = ()
        self.recover = False

    def ensure(self, width: float | None, scene: Any) -> None:
        """A session on a robot with ``width`` (franka-sim restarted if it had another)."""
        if self.session is not None and (not self.target.runs_franka_sim or width == self.width):
            return
        self.close()
        from famhri_rt.robots.franka_session import open_session

        if self.target.runs_franka_sim:
            self.sim = _start_franka_sim(width)
        self.session = open_session(self.target.host, scene, self.target.arm, config=self.cfg)
        self.width, self.recover = width, False

    def close(self) -> None:
        """Close the session (its thread's scheduling restored) and stop our franka-sim."""
        session, self.session = self.session, None
        sim, self.sim = self.sim, None
        try:
            if session is not None:
                session.close()
        finally:
            if sim is not None:
                sim.stop()

    def lost(self) -> int | None:
        """franka-sim's lost-command total so far (None on a real robot or when it wrote none)."""
        if self.sim is None:
            return None
        try:
            return int(self.sim.lost_commands().lost_cycles)
        except Exception:  # no status file yet
            return None

    def start_alike(self) -> None:
        """Recover after an abort, open the fingers, and make the verified joint move to the ready pose."""
        from famhri_rt.robot import GRIPPER_MAX_WIDTH, READY_Q, GripperCommand
        from famhri_rt.robots.franka_session import collector_off
        from famhri_rt.robots.joint_move import plan_joint_move, run_joint_move

        arm = self.session.arm
        if self.recover:
            arm.recover()
            self.recover = False
        if arm.read_state().gripper_width < OPEN_WIDTH:
            arm.command_gripper(GripperCommand(GRIPPER_MAX_WIDTH, 0.0))
            deadline = time.monotonic() + 5.0
            while arm.read_state().gripper_width < OPEN_WIDTH and time.monotonic() < deadline:
                arm.step()
        st = arm.read_state()
        start = st.q_commanded if st.q_commanded is not None else st.q
        if float(np.max(np.abs(start - READY_Q))) > 1e-3:
            move = plan_joint_move(start, READY_Q, self.target.arm)
            with collector_off():
                run_joint_move(arm, move)

    def run(self, plan: Any, scene: Any, hooks: tuple[list[Callable[[int], None]], list[Callable[[int], None]]],
            ) -> tuple[Any, int | None]:
        """Run ``plan`` from the ready pose on ``scene`` with fresh injections and ``(on_tick, on_brake_tick)``
        hooks; returns the result and franka-sim's lost commands during it."""
        from famhri_rt.executor.injection import LoopInjection

        self.start_alike()
        s = self.session
        ex = s.executor
        s.feed.reset(scene)
        ex.inject = LoopInjection()
        lost0 = self.lost()
        s.arm.ticks.clear()
        ex.on_tick.extend(hooks[0])
        ex.on_brake_tick.extend(hooks[1])
        try:
            result = s.run(plan)
        finally:
            for h in hooks[0]:
                ex.on_tick.remove(h)
            for h in hooks[1]:
                ex.on_brake_tick.remove(h)
            ex.inject = LoopInjection()  # nothing keyed on a tick carries over to the next run
        self.recover = ex.aborted is not None
        lost1 = self.lost()
        return result, (lost1 - lost0 if lost0 is not None and lost1 is not None else None)


def _start_franka_sim(width: float | None) -> Any:
    """franka-sim with ``width`` off the loop's CPU; a taken port is waited out (never killed)."""
    from famhri_rt.robots.franka_sim_process import FrankaSimServer, cpus_off_loop

    sim = FrankaSimServer(gripper_object_width=width, cpus=cpus_off_loop())
    sim.start(wait_for_ports_s=PORT_BUSY_WAIT_S)
    return sim


def _analyse(run: _PlanRun, part: PlanPart, cfg: Any) -> Any:
    from famhri_rt.dsl.analysis import analyse
    from famhri_rt.skills.reachability import ReachabilityCheck

    return analyse(json.dumps(list(part.steps)), run.scenes[part.index],
                   extra_checks=[ReachabilityCheck(cfg.skills, arm=cfg.arm)])


def _new_record(case: Case, target: FrankaTarget, bound: float) -> CaseRecord:
    return CaseRecord(case.case_id, case.fault, case.moment, case.plan, case.seed, case.variant,
                      brake_bound_s=round(bound, 4), robot=f"franka:{target.host}")


def run_franka_cases(cases: list[Case], target: FrankaTarget,
                     on_result: Callable[[dict[str, Any]], None] | None = None) -> list[dict[str, Any]]:
    """The judged records of ``cases`` (as dicts, in case order), run one at a time on ``target``."""
    from famhri_rt.motion.brake import brake_time_bound

    bound = brake_time_bound(target.arm.joints)
    out: dict[int, dict[str, Any]] = {}

    def done(i: int, rec: CaseRecord) -> None:
        judge(rec)
        out[i] = rec.to_dict()
        if on_result is not None:
            on_result(out[i])

    runs: dict[tuple[str, int], _PlanRun] = {}
    stages: list[tuple[_PlanRun, PlanPart, list[int]]] = []
    for i, case in enumerate(cases):
        if case.fault not in FRANKA_FAULTS:
            rec = _new_record(case, target, bound)
            rec.error = f"{case.fault} is not injected on the Franka (only {', '.join(FRANKA_FAULTS)})"
            done(i, rec)
            continue
        key = (case.plan, case.seed)
        if key not in runs:
            runs[key] = _prepare(*key)
            stages.extend((runs[key], p, []) for p in runs[key].parts)
        if 0 not in runs[key].scenes:
            rec = _new_record(case, target, bound)
            rec.error = runs[key].why_no_scene.get(0, "no scene")
            done(i, rec)
            continue
        part = moment_part(runs[key].parts, case.moment)
        if part is None:  # the moment never comes: judged as not injected
            done(i, _new_record(case, target, bound))
            continue
        next(s for s in stages if s[0] is runs[key] and s[1].index == part.index)[2].append(i)
    last_needed = {id(r): max((p.index for rr, p, idx in stages if rr is r and idx), default=-1) for r in runs.values()}
    stages = [s for s in stages if s[1].index <= last_needed[id(s[0])]]
    robot = _Robot(target)
    try:
        for run, part, idx in stages:
            _stage(robot, run, part, [(i, cases[i]) for i in idx], last_needed[id(run)], target, bound, done)
    finally:
        robot.close()
    return [out[i] for i in range(len(cases))]


def _stage(robot: _Robot, run: _PlanRun, part: PlanPart, mine: list[tuple[int, Case]], last: int,
           target: FrankaTarget, bound: float, done: Callable[[int, CaseRecord], None]) -> None:
    """The cases of one part, then (when a later part is needed) its prelude for the next part's scene."""
    width = run.width(part)
    scene = run.scenes.get(part.index)
    analysis = None
    why = run.why_no_scene.get(part.index)
    if scene is not None:
        analysis = _analyse(run, part, robot.cfg)
        if not analysis.ok or analysis.plan is None:
            why = ("the plan part does not verify on the FR3: "
                   + "; ".join(f"{d.code} {d.message}" for d in analysis.diagnostics))
    for i, case in mine:
        rec = _new_record(case, target, bound)
        rec.franka.update(part=part.index, gripper_object_width=width)
        t0 = time.perf_counter()
        if why is not None or analysis is None:
            rec.error = why or f"no scene for part {part.index}"
        else:
            try:
                robot.ensure(width, scene)
                _run_case(robot, case, analysis.plan, scene, part, rec)
            except Exception as exc:  # one broken case must not end the campaign; the next one reconnects
                rec.error = f"{type(exc).__name__}: {exc}"
                robot.close()
        rec.wall_s = round(time.perf_counter() - t0, 2)
        done(i, rec)
    if part.index < last:
        nxt = part.index + 1
        if why is not None or analysis is None:
            run.why_no_scene[nxt] = f"part {part.index} could not run: {why}"
            return
        try:
            robot.ensure(width, scene)
            result, _ = robot.run(analysis.plan, scene, ([], []))
            if result.completed and not result.faults:
                run.scenes[nxt] = robot.session.feed.latest()
            else:
                run.why_no_scene[nxt] = (f"part {part.index}'s prelude stopped with "
                                         + ", ".join(f.code for f in result.faults))
        except Exception as exc:
            run.why_no_scene[nxt] = f"part {part.index}'s prelude: {type(exc).__name__}: {exc}"
            robot.close()


def _run_case(robot: _Robot, case: Case, plan: Any, scene: Any, part: PlanPart, rec: CaseRecord) -> None:
    """One case on the open session; fills ``rec``."""
    ex = robot.session.executor
    dt = robot.cfg.dt
    log = CommandLog(ex, dt)
    ctx = FaultContext(None, ex, None, robot.session.feed, log, case.plan, case.variant,
                       case_rng(case.seed, case.fault, case.variant))
    trigger = MomentTrigger(ctx, FAULT_TYPES[case.fault], case.moment)
    result, lost = robot.run(plan, scene, ([log.tick, trigger], [log.brake_tick]))

    rec.injected_tick, rec.injection, rec.injection_error = ctx.injected_tick, ctx.detail, trigger.error
    rec.codes = [f.code for f in result.faults]
    rec.completed, rec.steps_done = bool(result.completed), part.first + int(result.steps_done)
    rec.retargeted = len(getattr(ex, "retargeted", []))
    rec.duration_s = round(float(result.duration_s), 3)
    if result.faults:
        f = result.faults[0]
        rec.fault_tick, rec.fault_detail = int(f.tick), str(getattr(f, "detail", "") or "")
        if ctx.injected_tick is not None:
            rec.latency_ticks = int(f.tick) - ctx.injected_tick
    _stop(rec, result, log, robot.session.arm.ticks, robot.target.arm.joints, dt)
    _robot_figures(rec, result, robot.session.arm, lost)
    compute = len(result.recorder.compute)
    control_ticks = result.stop.start_tick if result.stop is not None else log.ticks
    rec.log_complete = bool(log.ticks == ex.k and compute == control_ticks
                            and (result.completed or (result.stop is not None and result.stop.rest_tick is not None))
                            and (result.completed != bool(result.faults)))


def _stop(rec: CaseRecord, result: Any, log: CommandLog, ticks: Any, limits: Any, dt: float) -> None:
    """The stop in ticks and in the robot's clock, and its commanded kinematics against ``limits`` (up to a
    reflex, if one came: from then on the robot brakes by itself and the log holds its measured state)."""
    if result.stop is None or not result.faults:
        return
    start, rest = int(result.faults[0].tick), result.stop.rest_tick
    if rest is not None:
        rec.franka["stop_ticks"] = int(rest) - start
        periods = ticks.period[start:int(rest)]
        robot_s = float(np.sum(periods)) if len(periods) == int(rest) - start else None
        rec.franka["stop_robot_s"] = None if robot_s is None else round(robot_s, 4)
        rec.stop_s = round(max((int(rest) - start) * dt, robot_s or 0.0), 4)
    end = int(rest) if rest is not None else log.ticks - 1
    aborted = [int(f.tick) for f in [*result.faults, *result.stop_violations] if f.code == "FLT526"]
    if aborted:  # after a reflex the robot brakes by itself: what follows is measured, not commanded
        end = min(end, min(aborted) - 1)
    record_stop_kinematics(rec, stop_kinematics(log, int(result.stop.start_tick), end, limits), limits,
                           result.stop_violations)


def _robot_figures(rec: CaseRecord, result: Any, arm: Any, lost: int | None) -> None:
    """Reflexes, missed states, libfranka's success rate, franka-sim's lost commands, the final state."""
    from famhri_rt.kinematics.panda import PandaKinematics
    from famhri_rt.robots.franka_session import cycle_figures

    codes = [f.code for f in result.faults] + [v.code for v in result.stop_violations]
    figures = cycle_figures(arm.ticks)
    rate = figures["success_rate_min"]
    rec.franka.update(reflexes=codes.count("FLT526"), cycles=figures["cycles"], missed_states=figures["missed_states"],
                      success_rate_min=None if rate is None else round(rate, 4), sim_lost_commands=lost)
    st = arm.read_state()
    dq = float(np.max(np.abs(st.dq)))
    tcp = PandaKinematics().tcp_pose(st.q).translation
    rec.final = {"completed": rec.completed, "steps_done": rec.steps_done, "max_dq_measured": round(dq, 5),
                 "at_rest": bool(dq < REST_MEASURED), "gripper_width_m": round(float(st.gripper_width), 4),
                 "tcp_m": [round(float(v), 4) for v in tcp]}
