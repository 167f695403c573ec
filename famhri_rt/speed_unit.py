"""A unit of this machine's speed: one ``pink.solve_ik`` call with daqp on the Panda.

Benchmarks divide their figures by it so that they travel across machines and
loads: a figure in units is a count of pink diff-IK solves, a workload every
robotics machine knows. The problem is pink's usual tracking step: a
``FrameTask`` on ``panda_hand_tcp`` (position and orientation cost 1) whose
target runs on a 5 cm circle in the y-z plane about the ready pose's TCP, and
a ``PostureTask`` (cost 1e-3) toward the ready pose, at ``dt = 1 ms``, on the
arm-only Pinocchio model of :mod:`famhri_rt.kinematics.panda`. Each call
integrates the velocity it returns, so the QP changes from call to call as in
a control loop; only ``pink.solve_ik`` is timed (the ``Configuration.update``
of FK and Jacobians is not).

Printed by ``python benchmarks/speed_unit.py [--calls 2000] [--json]``; used by
the benchmarks and by ``famhri run-plan --robot franka`` (``unit_us``).

Needs the ``bench`` extra (``pip install -e ".[bench]"``: ``pin-pink``, ``daqp``).
Library use: ``measure_unit()`` returns a :class:`SpeedUnit`; ``load_average()``
the 1, 5 and 15 minute load averages to print next to every figure.
"""

from __future__ import annotations

import os
import statistics
import time
from dataclasses import dataclass

import numpy as np

from famhri_rt.kinematics.panda import TCP_FRAME, PandaKinematics
from famhri_rt.robot import READY_Q

DT = 0.001
RADIUS = 0.05
PERIOD_CALLS = 1000


@dataclass(frozen=True)
class SpeedUnit:
    """``pink.solve_ik`` (daqp) timings in milliseconds over ``calls`` calls."""

    median_ms: float
    p99_ms: float
    calls: int
    solver: str = "daqp"

    def units(self, ms: float) -> float:
        """A duration (ms) in this unit (number of median ``pink.solve_ik`` calls)."""
        return ms / self.median_ms


class MissingBenchExtra(RuntimeError):
    """pin-pink or daqp is not installed."""


def load_average() -> tuple[float, float, float]:
    """1, 5 and 15 minute load averages (runnable processes; compare with the core count)."""
    return os.getloadavg()


def p99(xs: list[float]) -> float:
    """The 99th percentile (nearest rank) of a non-empty list."""
    s = sorted(xs)
    return s[min(len(s) - 1, int(round(0.99 * (len(s) - 1))))]


def measure_unit(calls: int = 2000, warmup: int = 200) -> SpeedUnit:
    """Time ``calls`` calls of ``pink.solve_ik`` with daqp (after ``warmup`` untimed ones)."""
    try:
        import pink
        from pink.tasks import FrameTask, PostureTask
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise MissingBenchExtra(f"the speed unit needs pin-pink and daqp: pip install -e \".[bench]\" ({exc})") from exc
    kin = PandaKinematics()
    conf = pink.Configuration(kin.model, kin.model.createData(), READY_Q.copy())
    frame = FrameTask(TCP_FRAME, position_cost=1.0, orientation_cost=1.0)
    posture = PostureTask(cost=1e-3)
    posture.set_target(READY_Q.copy())
    home = conf.get_transform_frame_to_world(TCP_FRAME).copy()
    target = home.copy()
    times: list[float] = []
    for k in range(warmup + calls):
        a = 2.0 * np.pi * k / PERIOD_CALLS
        target.translation = home.translation + RADIUS * np.array([0.0, np.sin(a), 1.0 - np.cos(a)])
        frame.set_target(target)
        t0 = time.perf_counter()
        v = pink.solve_ik(conf, [frame, posture], DT, solver="daqp")
        t1 = time.perf_counter()
        conf.integrate_inplace(v, DT)
        if k >= warmup:
            times.append((t1 - t0) * 1e3)
    return SpeedUnit(statistics.median(times), p99(times), calls)



def measure_unit_us(calls: int = 1000) -> float | None:
    """This machine's ``pink.solve_ik`` median in microseconds, or None without the bench extra."""
    try:
        return measure_unit(calls).median_ms * 1e3
    except MissingBenchExtra:
        return None
