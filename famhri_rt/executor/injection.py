"""Faults the loop injects into itself at chosen ticks, for tests and the fault campaign.

Each entry makes a real detection fire through its normal path; nothing is
skipped or faked downstream of the injection point:

- ``overrun_ticks``: the tick counts as an injected overrun (FLT508 at that
  tick; when paced it also sleeps ``2 dt`` so the wall clock sees the miss);
- ``compute_times``: tick -> compute time (s) that the deadline rule judges
  instead of the measured one, so its three outcomes are reached in
  simulated time (:mod:`famhri_rt.safety.deadline`);
- ``qp_fail_ticks``: the diff-IK result of the tick is treated as failed
  (FLT511 through the controller's failed-QP path);
- ``non_finite_ticks``: the tick's command carries a NaN on joint 1 (the
  joint monitor reports FLT512 and the command is never written);
- ``stall_ticks``: tick -> seconds the loop sleeps after the tick's command was
  sent, outside the measured compute (so the hard bound cannot fire first): on
  the Franka between ``writeOnce`` and ``readOnce``
  (:meth:`~famhri_rt.robots.franka.FrankaArm.stall_after_write`), where 30 ms
  ends in libfranka's ``communication_constraints_violation`` (FLT526).

The simulation's helpers (``famhri_rt.sim.loop_faults``) fill these in.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class LoopInjection:
    """Ticks (and scripted compute times, s) at which the loop breaks on purpose."""

    overrun_ticks: set[int] = field(default_factory=set)
    compute_times: dict[int, float] = field(default_factory=dict)
    qp_fail_ticks: set[int] = field(default_factory=set)
    non_finite_ticks: set[int] = field(default_factory=set)
    stall_ticks: dict[int, float] = field(default_factory=dict)
