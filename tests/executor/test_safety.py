"""Monitors flag each kind of violation with a typed fault; the deadline rule
depends on pacing; the safe stop brakes to rest within the limits and holds."""

from __future__ import annotations

import numpy as np
import pytest

from famhri_rt.motion import JointCommandState
from famhri_rt.robot import READY_Q
from famhri_rt.safety import faults as F
from famhri_rt.safety.deadline import DeadlineMonitor
from famhri_rt.safety.limits import PANDA
from famhri_rt.safety.monitors import JointMonitor, check_cartesian_speed, check_min_distance, check_workspace
from famhri_rt.safety.safe_stop import SafeStop

DT = 0.001


def test_fault_table_is_consistent() -> None:
    codes = [f.code for f in F.FAULTS]
    assert len(codes) == len(set(codes)) and all(c.startswith("FLT5") for c in codes)
    fault = F.Fault(F.FLT502_JOINT_VELOCITY, 12, {"joint": 4.0, "value": 2.3, "limit": 2.175})
    js = fault.to_json()
    assert js["code"] == "FLT502" and js["tick"] == 12 and js["severity"] == "error"


def monitor_at_rest() -> JointMonitor:
    m = JointMonitor(DT)
    m.seed(np.zeros(7), np.zeros(7))
    return m


def test_smooth_commands_pass() -> None:
    m = monitor_at_rest()
    t = np.arange(1, 2000) * DT
    for k, tk in enumerate(t):
        dq = 0.5 * (1.0 - np.cos(2.0 * np.pi * tk)) * np.ones(7)
        assert m.check(k, READY_Q, dq) is None


@pytest.mark.parametrize(("q", "dq", "code"), [
    (READY_Q + np.array([0, 0, 0, 3.1, 0, 0, 0]), np.zeros(7), F.FLT501_JOINT_POSITION),
    (READY_Q, np.array([0, 0, 0, 0, 0, 0, 2.7]), F.FLT502_JOINT_VELOCITY),
    (READY_Q, np.array([0, 0.008, 0, 0, 0, 0, 0]), F.FLT503_JOINT_ACCELERATION),  # 8 rad/s^2 > 7.5
    (READY_Q, np.array([np.nan, 0, 0, 0, 0, 0, 0]), F.FLT512_NON_FINITE),
])
def test_each_joint_violation_is_typed(q: np.ndarray, dq: np.ndarray, code: str) -> None:
    fault = monitor_at_rest().check(3, q, dq)
    assert fault is not None and fault.code == code and fault.tick == 3


def test_jerk_from_second_differences() -> None:
    m = monitor_at_rest()
    assert m.check(0, READY_Q, np.full(7, 0.001)) is None  # 1 rad/s^2, jerk 1000 < 3750
    fault = m.check(1, READY_Q, np.full(7, 0.001 + 0.006))  # 6 rad/s^2 after 1: jerk 5000 on joint 2
    assert fault is not None and fault.code == F.FLT504_JOINT_JERK and fault.values["joint"] == 2.0


def test_cartesian_checks() -> None:
    assert check_cartesian_speed(0, np.array([0.2, 0.1, 0.0]), 0.25) is None
    assert check_cartesian_speed(0, np.array([0.2, 0.2, 0.0]), 0.25).code == F.FLT505_CARTESIAN_SPEED
    lo, hi = np.array([0.1, -0.5, 0.0]), np.array([0.8, 0.5, 0.8])
    assert check_workspace(0, np.array([0.3, 0.0, 0.4]), lo, hi) is None
    assert check_workspace(0, np.array([0.3, 0.0, -0.01]), lo, hi).values["axis"] == 2.0
    assert check_workspace(0, np.array([0.9, 0.0, 0.4]), (0.1, -0.5, 0.0), (0.8, 0.5, 0.8)).values["axis"] == 0.0
    assert check_workspace(0, np.array([np.nan, 0.0, 0.4]), lo, hi) is None  # non-finite: FLT512 is the joint monitor's
    assert check_min_distance(5, 0.004, 0.005).code == F.FLT507_MIN_DISTANCE
    assert check_min_distance(5, 0.006, 0.005) is None


def test_deadline_in_simulated_time_only_injected() -> None:
    d = DeadlineMonitor(paced=False)
    assert d.check(0, 0.5, injected_overrun=False) is None  # slow compute does not count
    assert d.check(1, 0.0, injected_overrun=True).code == F.FLT508_DEADLINE_INJECTED


def test_deadline_paced_consecutive_and_hard_bound() -> None:
    d = DeadlineMonitor(paced=True, max_consecutive=20)
    for k in range(19):
        assert d.check(k, 0.0015) is None
    assert d.check(19, 0.0002) is None  # the run is broken
    for k in range(20, 39):
        assert d.check(k, 0.0015) is None
    assert d.check(39, 0.0015).code == F.FLT509_DEADLINE_CONSECUTIVE
    assert d.missed == 39
    assert DeadlineMonitor(paced=True).check(0, 0.006).code == F.FLT510_DEADLINE_HARD


def test_safe_stop_reaches_rest_within_limits_and_holds() -> None:
    start = JointCommandState(READY_Q.copy(), 0.8 * PANDA.dq_max * np.array([1, 1, -1, 1, -1, 1, -1.0]),
                              0.3 * PANDA.ddq_max)
    stop = SafeStop(F.Fault(F.FLT507_MIN_DISTANCE, 100, {}), start, tick=100, dt=DT)
    m = JointMonitor(DT)
    m.seed(start.dq, start.ddq)
    k = 100
    while not stop.at_rest and k < 2000:
        k += 1
        s = stop.step()
        assert m.check(k, s.q, s.dq) is None
    assert stop.at_rest and np.max(np.abs(stop.state.dq)) < 1e-3
    q_rest = stop.state.q.copy()
    for _ in range(10):
        s = stop.step()
        np.testing.assert_array_equal(s.q, q_rest)
        np.testing.assert_array_equal(s.dq, np.zeros(7))
    rep = stop.report()
    assert rep.start_tick == 100 and rep.rest_tick is not None and rep.rest_tick - 100 < 600


def test_safe_stop_with_a_non_finite_seed_holds() -> None:
    bad = JointCommandState(READY_Q.copy(), np.full(7, np.nan), np.zeros(7))
    stop = SafeStop(F.Fault(F.FLT512_NON_FINITE, 0, {}), bad, tick=0)
    s = stop.step()
    assert stop.at_rest and np.all(np.isfinite(s.q)) and np.all(s.dq == 0.0)
