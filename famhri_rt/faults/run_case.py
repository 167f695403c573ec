"""Run one case on the simulated Panda and keep its record.

Composition (this is a composition root, like the CLI): the case's world
(:func:`famhri_rt.sim.world.build_world`, scenario of the appendix command,
seeded), the plan built for that scene and verified (once per plan and seed
in a process), and the executor on

    FaultySensors( StopLog( MujocoPanda(world) ) )   robot: lying readings over the true arm
    PerceptionDropout( SimChannels(world) )          perception that can stop delivering

with a :class:`~.trigger.MomentTrigger` in its tick hooks. After the run:
the intended effects are judged by the simulation's predicates; the stop
(from the first fault's tick to the commanded rest, plus the hold) is read
from the stop log: commanded speed, acceleration and jerk against
:data:`famhri_rt.safety.limits.PANDA`, and the contact pairs, of which those
that involve the robot or the held object and are neither adjacent links,
the segment's planned contacts, liquid, nor the injected thing (nor the
injected thing's own with anything but the robot: a slipped object falling
on a plate) are unplanned. The record is judged (:mod:`.judge`).

:func:`run_case` never raises: an exception of the campaign's own becomes
the record's ``error``. With ``case.plots``, an unexpected case's record
carries its executor recorder under ``"_recorder"`` for the plots.
"""

from __future__ import annotations

import json
import os
import time
from typing import Any

import numpy as np

from famhri_rt.motion.brake import BRAKE_TIME_BOUND
from famhri_rt.safety.limits import PANDA

from .cases import Case
from .catalog import FAULT_TYPES
from .context import FaultContext, case_rng
from .judge import judge
from .record import CaseRecord
from .stop_log import StopLog, record_stop_kinematics, stop_kinematics
from .trigger import MomentTrigger

os.environ.setdefault("MUJOCO_GL", "egl")

ROBOT_PREFIX = "panda_"
LIQUID = "liquid"
HAND = frozenset({"panda_hand", "panda_leftfinger", "panda_rightfinger", "panda_link7", "panda_link8"})
REST_MEASURED = 5e-3  # rad/s: the arm counts as at rest at the end when every measured joint is slower

_ANALYSED: dict[tuple[str, int], Any] = {}


def _adjacent(a: str, b: str) -> bool:
    """Robot parts that touch by design: hand and fingers, consecutive links."""
    if a in HAND and b in HAND:
        return True
    na, nb = a.removeprefix("panda_link"), b.removeprefix("panda_link")
    return na.isdigit() and nb.isdigit() and abs(int(na) - int(nb)) <= 1


def unplanned(pairs: list[list[Any]], allowed: set[str], held: str | None,
              injected: str | None = None) -> list[list[Any]]:
    """The pairs ``[a, b, force]`` that touch what they may not (see the module docstring).

    ``injected``: the thing the fault put into play (an obstacle, an object slipping out of the hand); the
    robot may touch it, and whatever it touches apart from the robot is its own doing."""
    out = []
    for a, b, force in pairs:
        ra, rb = a.startswith(ROBOT_PREFIX), b.startswith(ROBOT_PREFIX)
        if ra and rb:
            if not _adjacent(a, b):
                out.append([a, b, force])
            continue
        if ra or rb:
            other = b if ra else a
        elif injected is not None and injected in (a, b):
            continue
        elif held is not None and held in (a, b):
            other = b if a == held else a
        else:
            continue
        if other not in allowed and other != held:
            out.append([a, b, force])
    return out


def _plan(case: Case, scene: Any, cfg: Any) -> Any:
    from famhri_rt.appendix import COMMANDS
    from famhri_rt.dsl.analysis import analyse
    from famhri_rt.skills.reachability import ReachabilityCheck

    key = (case.plan, case.seed)
    if key not in _ANALYSED:
        text = json.dumps(COMMANDS[case.plan][1](scene))
        _ANALYSED[key] = analyse(text, scene, extra_checks=[ReachabilityCheck(cfg.skills)])
    return _ANALYSED[key]


def run_case(case: Case) -> dict[str, Any]:
    """Run ``case`` and return its judged record as a dict (see the module docstring)."""
    t0 = time.perf_counter()
    rec = CaseRecord(case.case_id, case.fault, case.moment, case.plan, case.seed, case.variant,
                     brake_bound_s=round(BRAKE_TIME_BOUND, 4))
    recorder = None
    try:
        recorder = _run(case, rec)
    except Exception as exc:  # one broken case must not end the campaign
        rec.error = f"{type(exc).__name__}: {exc}"
    rec.wall_s = round(time.perf_counter() - t0, 2)
    judge(rec)
    out = rec.to_dict()
    if case.plots and not rec.as_expected and recorder is not None:
        out["_recorder"] = recorder
    return out


def _run(case: Case, rec: CaseRecord) -> Any:
    from famhri_rt.appendix import COMMANDS
    from famhri_rt.effects import intended_effects
    from famhri_rt.executor.config import ExecutorConfig
    from famhri_rt.executor.executor import Executor
    from famhri_rt.sim.backend import MujocoPanda
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.faults import FaultySensors
    from famhri_rt.sim.judge import Judge
    from famhri_rt.sim.loop_faults import PerceptionDropout
    from famhri_rt.sim.world import build_world

    cfg = ExecutorConfig()
    world = build_world(COMMANDS[case.plan][0], case.seed)
    channels = SimChannels(world)
    scene = channels.latest()
    analysis = _plan(case, scene, cfg)
    if not analysis.ok or analysis.plan is None:
        rec.error = "the plan does not verify: " + "; ".join(f"{d.code} {d.message}" for d in analysis.diagnostics)
        return None
    log = StopLog(MujocoPanda(world), world, cfg.contact_force)
    sensors = FaultySensors(log, seed=case.seed)
    perception = PerceptionDropout(channels)
    ex = Executor(sensors, perception, channels, channels, cfg)
    ctx = FaultContext(world, ex, sensors, perception, log, case.plan, case.variant,
                       case_rng(case.seed, case.fault, case.variant))
    trigger = MomentTrigger(ctx, FAULT_TYPES[case.fault], case.moment)
    ex.on_tick.extend([trigger, perception.tick])
    result = ex.run(analysis.plan)

    rec.injected_tick, rec.injection, rec.injection_error = ctx.injected_tick, ctx.detail, trigger.error
    rec.codes = [f.code for f in result.faults]
    rec.completed, rec.steps_done = bool(result.completed), int(result.steps_done)
    rec.retargeted = len(getattr(ex, "retargeted", []))
    rec.duration_s = round(float(result.duration_s), 3)
    verdicts = Judge(world).judge(intended_effects(analysis.plan, scene, cfg.skills.geometry), completed=result.completed)
    rec.effects_held = all(v.held for v in verdicts)
    rec.failed_effects = [v.effect.describe() for v in verdicts if not v.held]
    if result.faults:
        f = result.faults[0]
        rec.fault_tick, rec.fault_detail = int(f.tick), str(getattr(f, "detail", "") or "")
        if ctx.injected_tick is not None:
            rec.latency_ticks = int(f.tick) - ctx.injected_tick
    _stop(rec, result, ex, ctx, log, cfg.dt)
    true = log.inner.read_state()
    rec.final = {"completed": rec.completed, "steps_done": rec.steps_done,
                 "max_dq_measured": round(float(np.max(np.abs(true.dq))), 5),
                 "at_rest": bool(float(np.max(np.abs(true.dq))) < REST_MEASURED),
                 "gripper_width_m": round(float(true.gripper_width), 4),
                 "tcp_m": [round(float(v), 4) for v in world.tcp_pose()[0]]}
    compute = len(result.recorder.compute)
    control_ticks = result.stop.start_tick if result.stop is not None else log.ticks
    rec.log_complete = bool(log.ticks == ex.k and compute == control_ticks
                            and (result.completed or (result.stop is not None and result.stop.rest_tick is not None))
                            and (result.completed != bool(result.faults)))
    return result.recorder


def _stop(rec: CaseRecord, result: Any, ex: Any, ctx: FaultContext, log: StopLog, dt: float) -> None:
    """The stop's figures: time to rest, commanded kinematics against the limits, contacts."""
    if result.stop is None or not result.faults:
        return
    start, rest = int(result.faults[0].tick), result.stop.rest_tick
    if rest is not None:
        rec.stop_s = round((int(rest) - start) * dt, 4)
    end = int(rest) if rest is not None else log.ticks - 1
    record_stop_kinematics(rec, stop_kinematics(log, int(result.stop.start_tick), end, PANDA), PANDA,
                           result.stop_violations)
    seen: dict[tuple[str, str], float] = {}
    for c in log.contacts:
        if c.tick >= start:
            seen[(c.a, c.b)] = max(seen.get((c.a, c.b), 0.0), c.force)
    pairs = [[a, b, round(f, 2)] for (a, b), f in sorted(seen.items())]
    seg = ex.segment
    held = (seg.holding if seg is not None else None) or ex.held
    allowed = {LIQUID} | ({ctx.injected_thing} if ctx.injected_thing else set())
    if seg is not None:
        allowed |= set(seg.contact_ok) | set(seg.approach)
    rec.stop_contacts = [p for p in pairs if p[0].startswith(ROBOT_PREFIX) or p[1].startswith(ROBOT_PREFIX)
                         or (held is not None and held in p[:2])]
    rec.unplanned_contacts = unplanned(pairs, allowed, held, ctx.injected_thing)
