"""The monitors of the measured state, the scene's age, the held object and the external stop,
the scripted deadline rule and the brake bound, each on hand-made inputs (no simulator)."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from famhri_rt.executor.stop_request import StopRequest
from famhri_rt.motion.brake import BRAKE_TIME_BOUND, BRAKE_TIME_TOP_SPEED, JointBrake, brake_time
from famhri_rt.motion.joint_filter import JointCommandState
from famhri_rt.robot import READY_Q
from famhri_rt.safety import faults as F
from famhri_rt.safety.deadline import DeadlineMonitor
from famhri_rt.safety.limits import PANDA
from famhri_rt.safety.lost_object import LostObjectMonitor
from famhri_rt.safety.stale_scene import SceneFreshness
from famhri_rt.safety.stale_sensor import StaleSensorMonitor
from famhri_rt.safety.tracking import TrackingMonitor


def test_new_codes_are_in_the_table_with_a_detail_line() -> None:
    for code in ("FLT521", "FLT522", "FLT523", "FLT524", "FLT525"):
        assert F.fault_info(code).title
    js = F.Fault(F.FLT521_EXTERNAL_STOP, 7, {}, "operator e-stop").to_json()
    assert js["detail"] == "operator e-stop"
    assert "detail" not in F.Fault(F.FLT501_JOINT_POSITION, 1).to_json()


def test_tracking_error_must_last() -> None:
    m = TrackingMonitor(bound=0.008, tau=0.005, dt=0.001)
    q = READY_Q.copy()
    spike = q + np.array([0, 0, 0, 0.03, 0, 0, 0])
    assert m.check(0, q, spike) is None  # one 30 mrad reading moves the filter by 6 mrad
    for k in range(1, 30):
        assert m.check(k, q, q) is None
    fault = None
    for k in range(30, 40):  # a lasting 12 mrad error trips it within 10 ticks
        fault = fault or m.check(k, q, q + np.array([0, 0, 0.012, 0, 0, 0, 0]))
    assert fault is not None and fault.code == F.FLT522_TRACKING_ERROR and fault.values["joint"] == 3.0
    bias = TrackingMonitor(bound=0.008, tau=0.005, dt=0.001)
    first = bias.check(0, q, q + np.array([0.05, 0, 0, 0, 0, 0, 0]))
    assert first is not None and first.values["error_rad"] == pytest.approx(0.05)


def test_tracking_error_ignores_noise_and_flags_a_nan() -> None:
    m = TrackingMonitor(bound=0.008, tau=0.005, dt=0.001)
    rng = np.random.default_rng(3)
    for k in range(30000):  # 1 mrad noise on a 3 mrad lag
        assert m.check(k, READY_Q, READY_Q + 0.003 + rng.normal(0.0, 0.001, 7)) is None
    assert m.worst < 0.005  # the filter leaves a third of the noise: 3 + 1.6 mrad at most
    bad = READY_Q.copy()
    bad[2] = np.nan
    fault = m.check(30001, READY_Q, bad)
    assert fault is not None and fault.code == F.FLT522_TRACKING_ERROR and fault.values["finite"] == 0.0


def test_stale_sensor_needs_commanded_motion() -> None:
    m = StaleSensorMonitor(stale_ticks=5, motion_speed=0.01)
    still, moving = np.zeros(7), np.full(7, 0.2)
    for k in range(100):  # at rest a repeated reading is fine
        assert m.check(k, READY_Q, still) is None
    faults = [m.check(100 + k, READY_Q, moving) for k in range(5)]
    assert faults[:4] == [None] * 4
    assert faults[4] is not None and faults[4].code == F.FLT523_STALE_SENSOR and faults[4].tick == 104


def test_a_reading_whose_clock_stopped_is_stale_even_at_rest() -> None:
    m = StaleSensorMonitor(stale_ticks=5)
    for k in range(100):
        assert m.check(k, READY_Q, np.zeros(7), t_measured=k * 0.001) is None  # at rest, time runs: fine
    faults = [m.check(100 + k, READY_Q, np.zeros(7), t_measured=0.099) for k in range(5)]
    assert faults[:4] == [None] * 4
    assert faults[4] is not None and faults[4].code == F.FLT523_STALE_SENSOR and "time" in faults[4].detail


def test_live_readings_are_never_stale() -> None:
    m = StaleSensorMonitor()
    q = READY_Q.copy()
    for k in range(1000):
        q = q + 1e-5
        assert m.check(k, q, np.full(7, 0.01 + 1e-3)) is None


def test_lost_object_by_width_and_by_perception() -> None:
    m = LostObjectMonitor("cup_1", grasp_width=0.060, offset=0.02, last_seen=(0.5, 0.1, 0.05))
    assert m.check_width(1, 0.0595) is None
    fault = m.check_width(2, 0.030)
    assert fault is not None and fault.code == F.FLT524_LOST_OBJECT and "cup_1" in fault.detail
    assert (fault.values["last_seen_x"], fault.values["last_seen_y"]) == (0.5, 0.1)
    tcp = (0.5, 0.1, 0.30)
    assert m.check_perceived(3, (0.5, 0.1, 0.29), tcp) is None
    assert m.check_perceived(4, None, tcp) is None  # not seen: no news, last sighting kept
    fault = m.check_perceived(5, (0.45, 0.2, 0.05), tcp)
    assert fault is not None and fault.values["last_seen_z"] == 0.05 and "(0.450, 0.200, 0.050)" in fault.detail


def test_stale_scene_only_while_the_plan_depends_on_it() -> None:
    f = SceneFreshness(dt=0.001, max_age=0.3)
    f.delivered(100)
    assert f.check(400, depends=True) is None
    assert f.check(1000, depends=False) is None
    fault = f.check(401, depends=True)
    assert fault is not None and fault.code == F.FLT525_STALE_SCENE and fault.values["age_s"] == pytest.approx(0.301)


def _run_script(script: dict[int, float], ticks: int = 100) -> list[F.Fault]:
    m = DeadlineMonitor(dt=0.001, paced=False, max_consecutive=20, hard_bound=0.005)
    out = []
    for k in range(ticks):
        f = m.check(k, 1e-4, scripted=script.get(k))
        if f is not None:
            out.append(f)
            break
    return out


def test_scripted_compute_times_reach_each_deadline_outcome() -> None:
    single = _run_script({10: 0.0015})
    assert [(f.code, f.tick) for f in single] == [("FLT508", 11)] and single[0].values["first_tick"] == 10
    assert [(f.code, f.tick) for f in _run_script({10 + i: 0.0015 for i in range(20)})] == [("FLT509", 29)]
    assert [(f.code, f.tick) for f in _run_script({10 + i: 0.0015 for i in range(19)})] == [("FLT508", 29)]
    assert [(f.code, f.tick) for f in _run_script({10: 0.010})] == [("FLT510", 10)]
    assert _run_script({10: 0.0009}) == []  # on time


def test_stop_request_is_refused_when_idle_and_latched_once_from_any_thread() -> None:
    r = StopRequest()
    assert not r.request("too early", 0) and r.pending() is None
    r.arm()
    threads = [threading.Thread(target=r.request, args=(f"t{i}", i)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    pending = r.pending()
    assert pending is not None and pending[0] == f"t{pending[1]}"  # exactly one request won, whole
    r.arm()
    r.stopping()
    assert r.request("during another fault's stop", 5) and r.pending() is None
    r.disarm()
    assert not r.request("after", 9)
    r.arm()
    assert r.pending() is None  # a new run starts clean


def test_brake_time_formula_matches_the_ruckig_brake() -> None:
    assert BRAKE_TIME_TOP_SPEED == pytest.approx(2.175 / 6.75 + 6.75 / 1875, rel=1e-12)
    assert BRAKE_TIME_BOUND > BRAKE_TIME_TOP_SPEED
    rng = np.random.default_rng(5)
    cases = [(PANDA.dq_max.copy(), np.zeros(7)), (np.full(7, 0.01), np.zeros(7))]
    for _ in range(20):
        dq = rng.uniform(-1, 1, 7) * 0.9 * PANDA.dq_max
        cases.append((dq, np.sign(dq) * rng.uniform(0, 0.8, 7) * PANDA.ddq_max))
    for dq, ddq in cases:
        brake = JointBrake(JointCommandState(READY_Q.copy(), dq, ddq))
        brake.step()
        assert brake.duration == pytest.approx(brake_time(dq, ddq), rel=1e-6, abs=1e-9)
        assert brake.duration <= BRAKE_TIME_BOUND
