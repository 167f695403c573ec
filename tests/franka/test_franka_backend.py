"""The FR3 backend through libfranka against franka-sim (both enforcement flags): the motion lifecycle, the
verified ready move, a 30 ms stall ending in libfranka's communication reflex as FLT526 (never a crash), the
passive stop after it, recovery, and an external stop through the safe stop, with no reflex."""

from __future__ import annotations

import os
import time

import numpy as np
import pytest

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.scene_io import load_scene
from famhri_rt.executor.config import ExecutorConfig
from famhri_rt.robot import READY_Q, RobotAborted
from famhri_rt.robots.franka_sim_process import FrankaSimServer, availability, cpus_off_loop
from famhri_rt.motion.brake import brake_time_bound
from famhri_rt.robots.franka_session import franka_metrics
from famhri_rt.robots.joint_move import JointMoveRefused, plan_joint_move, run_joint_move
from famhri_rt.safety.faults import FLT521_EXTERNAL_STOP, FLT526_ROBOT_REFLEX
from famhri_rt.safety.limits import FR3_ARM, PANDA_ARM
from famhri_rt.skills.reachability import ReachabilityCheck

pytest.importorskip("pylibfranka")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
#: Seconds to wait while another franka-sim holds the fixed port.
PORT_WAIT_S = 600.0
FRANKA_SIM_START = np.array([0.0, 0.0, 0.0, -1.57, 0.0, 1.57, 0.785])


@pytest.fixture(scope="module")
def session():
    found = availability()
    if not found.ok:
        if os.environ.get("CI") == "true":
            pytest.fail(f"franka-sim is missing under CI: {found.reason}; {found.install_line}")
        pytest.skip(f"franka-sim is not installed ({found.reason}): {found.install_line}")
    from famhri_rt.robots.franka_session import open_session

    scene = load_scene(os.path.join(ROOT, "examples", "scene.json"))
    server = FrankaSimServer(gripper_object_width=0.05, cpus=cpus_off_loop())
    server.start(wait_for_ports_s=PORT_WAIT_S)  # another developer's franka-sim: wait, never touch it
    with server:
        s = open_session("127.0.0.1", scene, FR3_ARM, config=ExecutorConfig(paced=True, cpu_time=True, arm=FR3_ARM))
        yield s
        s.close()


def test_the_session_starts_at_the_ready_pose_after_a_verified_move(session):
    st = session.arm.read_state()
    assert session.ready_move_s > 0.5  # franka-sim starts elsewhere: a real move was made
    assert np.max(np.abs(st.q - READY_Q)) < 2e-3
    # after the motion franka-sim holds where the arm is (libfranka's q_d): the next plan starts from there
    assert np.max(np.abs(st.q_commanded - st.q)) < 2e-3
    assert not session.arm.in_motion  # between plans nothing is commanded


def test_a_move_that_the_panda_allows_but_the_fr3_does_not_is_refused_before_it_is_sent():
    q = READY_Q.copy()
    q[5] = 0.2  # joint 6 below the FR3's 0.5445 rad (the Panda's range starts at -0.0175)
    plan_joint_move(READY_Q, q, PANDA_ARM)
    with pytest.raises(JointMoveRefused, match="joint 6"):
        plan_joint_move(READY_Q, q, FR3_ARM)


def _shelf_scene(base):
    """``base`` with cup_2 on a shelf 0.7 m up beside the base: the Panda reaches it top-down with joint 6 at
    0.49 rad, inside its range (-0.0175) and below the FR3's (0.5445)."""
    data = base.model_dump(mode="json")
    data["workspace"] = {"min": [0.0, -0.6, 0.0], "max": [0.9, 0.6, 1.2]}
    for o in data["objects"]:
        if o["id"] == "cup_2":
            o["position"] = [0.05, 0.2, 0.7]
    return type(base).model_validate(data)


def test_a_move_past_the_fr3_joint6_range_is_refused_by_the_verifier_and_stopped_before_libfranka(session):
    cfg = session.executor.cfg
    scene = _shelf_scene(session.feed.base)
    text = '{"steps": [{"action": "move_to", "target": "cup_2"}]}'
    panda = ReachabilityCheck(cfg.skills, arm=PANDA_ARM)
    allowed = analyse(text, scene, extra_checks=[panda])
    assert allowed.ok and min(float(s.q[5]) for s in panda.solutions) < FR3_ARM.joints.q_min[5]
    refused = analyse(text, scene, extra_checks=[ReachabilityCheck(cfg.skills, arm=FR3_ARM)])
    assert not refused.ok and "FAM401" in {d.code for d in refused.diagnostics}
    # the Panda-verified plan forced onto the FR3: our own checks stop it, and libfranka never sees a command
    # past the range (no reflex; every measured and commanded joint 6 stays inside the FR3's)
    base = session.feed.base
    session.feed.reset(scene)
    session.arm.ticks.clear()
    try:
        result = session.run(allowed.plan)
    finally:
        session.feed.reset(base)
    assert not result.completed and result.faults
    assert FLT526_ROBOT_REFLEX not in {f.code for f in result.faults}, [(f.code, f.tick, f.values, f.detail) for f in result.faults]
    if session.arm.ticks.q_d:
        assert min(float(q[5]) for q in session.arm.ticks.q_d) >= FR3_ARM.joints.q_min[5]


def test_a_rotate_near_the_joint7_limit_runs_without_a_reflex_and_one_past_it_is_refused(session):
    """The FR3's joint 7 range (+-3.0159) is wider than the Panda's (+-2.8973), so no rotate the Panda allows
    leaves it; near the limit the FR3's position-dependent speed bound is what applies."""
    cfg = session.executor.cfg
    near = '{"steps": [{"action": "move_to", "target": "fruit_1"}, {"Rotate": [[-120]]}]}'
    past = '{"steps": [{"action": "move_to", "target": "fruit_1"}, {"Rotate": [[-130]]}]}'
    check = ReachabilityCheck(cfg.skills, arm=FR3_ARM)
    ok = analyse(near, session.feed.base, extra_checks=[check])
    assert ok.ok and max(float(s.q[6]) for s in check.solutions) > 2.8
    assert not analyse(past, session.feed.base, extra_checks=[ReachabilityCheck(cfg.skills, arm=FR3_ARM)]).ok
    session.feed.reset()
    result = session.run(ok.plan)
    assert result.completed and not result.faults, [f.to_json() for f in result.faults]


def test_a_stall_after_write_ends_in_the_communication_reflex_as_flt526_then_recovery(session):
    plan = analyse('{"steps": [{"action": "move_to", "target": "cup_2"}]}', session.feed.base).plan
    ex = session.executor
    ex.inject.stall_ticks = {400: 0.03}  # mid-motion: 30 ms without a command after writeOnce
    try:
        result = session.run(plan)
    finally:
        ex.inject.stall_ticks = {}
    assert not result.completed
    assert [f.code for f in result.faults] == [FLT526_ROBOT_REFLEX]
    assert "communication_constraints_violation" in result.faults[0].detail
    assert result.stop is not None and result.stop.rest_tick is not None  # the passive stop saw the arm at rest
    assert not session.arm.in_motion
    with pytest.raises(RobotAborted, match="Reflex"):  # the robot takes no motion before recovery
        session.arm.begin_motion()
    session.arm.recover()
    st = session.arm.read_state()
    back = plan_joint_move(st.q_commanded, READY_Q, FR3_ARM)
    run_joint_move(session.arm, back)  # recovered: a motion runs again, to its end
    assert np.max(np.abs(session.arm.read_state().q - READY_Q)) < 2e-3


def test_a_verified_plan_runs_to_its_end_through_libfranka_with_no_reflex(session):
    text = open(os.path.join(ROOT, "examples", "plans", "put_on_plate.json")).read()
    plan = analyse(text, session.feed.base).plan
    session.feed.reset()
    session.arm.ticks.clear()
    result = session.run(plan)
    assert result.completed and not result.faults, [f.to_json() for f in result.faults]
    m = franka_metrics(session.arm.ticks)
    assert m["cycles"] > 2000 and m["tracking_max_mm"] is not None and m["tracking_max_mm"] < 20.0
    deadline = time.monotonic() + 5.0  # the last step opened the hand: the gripper process reports the width
    while session.arm.read_state().gripper_width < 0.07 and time.monotonic() < deadline:
        session.arm.step()
    assert session.arm.read_state().gripper_width > 0.07


def test_an_external_stop_at_speed_brakes_within_the_fr3_bound_without_a_reflex(session):
    session.feed.reset()
    tcp = session.executor.kin.tcp_pose(session.arm.read_state().q).translation
    far = max(("cup_2", "plate_1"), key=lambda i: np.linalg.norm(np.asarray(session.feed.base.object(i).position[:2]) - tcp[:2]))
    plan = analyse(f'{{"steps": [{{"action": "move_to", "target": "{far}"}}]}}', session.feed.base).plan
    ex = session.executor
    peak: dict[str, int] = {}

    def stop_when_fast(k: int) -> None:  # the request at the first tick with a joint commanded above 0.15 rad/s
        if "tick" not in peak and float(np.max(np.abs(ex.commanded.dq))) > 0.15:
            peak["tick"] = k
            ex.request_stop("e-stop test")

    ex.on_tick.append(stop_when_fast)
    try:
        result = session.run(plan)
    finally:
        ex.on_tick.remove(stop_when_fast)
    assert "tick" in peak, "the move never got fast"
    assert [f.code for f in result.faults] == [FLT521_EXTERNAL_STOP]
    assert result.faults[0].tick - peak["tick"] <= 2
    assert result.stop is not None and result.stop.rest_tick is not None
    assert (result.stop.rest_tick - result.faults[0].tick) * 1e-3 <= brake_time_bound(FR3_ARM.joints)
    assert not result.stop_violations
    assert not session.arm.in_motion  # the motion was closed with motion_finished, no reflex
    session.arm.begin_motion()  # and the robot takes the next one at once
    session.arm.end_motion()
