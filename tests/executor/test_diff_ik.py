"""The OSQP diff-IK with the Ruckig reference and the jerk filter, integrated
on Pinocchio alone: tracking, limits, dampers and failure statuses."""

from __future__ import annotations

import numpy as np

from famhri_rt.ik import CollisionRow, DamperParams, DiffIK, DiffIKConfig, DiffIKStatus
from famhri_rt.ik.bounds import joint_velocity_bounds
from famhri_rt.kinematics import PandaKinematics
from famhri_rt.motion import CartesianReference, CartesianState, CircleReference, JointFilter
from famhri_rt.robot import READY_Q
from famhri_rt.safety.limits import PANDA

DT = 0.001


def track(kin: PandaKinematics, ref, n: int, cfg: DiffIKConfig | None = None):
    ik, filt = DiffIK(kin, cfg), JointFilter(READY_Q, DT)
    q, dq = READY_Q.copy(), np.zeros(7)
    errors, dqs = [], [np.zeros(7)]
    for _ in range(n):
        res = ik.step(q, dq, ref.state, READY_Q)  # the reference at the current time
        assert res.ok, res.status
        ref.step()
        cmd = filt.step(res.dq)
        q, dq = cmd.q, cmd.dq  # what the arm receives is the next tick's state
        dqs.append(cmd.dq)
        errors.append(np.linalg.norm(kin.tcp_pose(q).translation - ref.state.p))
    return np.array(errors), np.array(dqs), q


def test_tracks_a_10cm_circle_at_025_m_s(kin: PandaKinematics) -> None:
    M = kin.tcp_pose(READY_Q)
    ref = CircleReference(M.translation, M.rotation, radius=0.05, speed=0.25, dt=DT)
    errors, dq, _ = track(kin, ref, 4000)  # ramp + about 2.5 turns
    rms, worst = np.sqrt(np.mean(errors**2)), errors.max()
    print(f"circle tracking: rms {1e3 * rms:.3f} mm, max {1e3 * worst:.3f} mm")
    assert worst < 1e-3
    ddq = np.diff(dq, axis=0) / DT
    dddq = np.diff(ddq, axis=0) / DT
    assert np.all(np.abs(dq) <= PANDA.dq_max) and np.all(np.abs(ddq) <= PANDA.ddq_max)
    assert np.all(np.abs(dddq) <= PANDA.dddq_max)


def test_tracks_a_straight_segment_with_orientation(kin: PandaKinematics) -> None:
    M = kin.tcp_pose(READY_Q)
    ref = CartesianReference(CartesianState.at_rest(M.translation, M.rotation), DT)
    R1 = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])  # 90 deg about z, still pointing down
    ref.set_target(M.translation + np.array([0.15, 0.1, -0.2]), R1)
    errors, _, q = track(kin, ref, 3000)
    assert errors.max() < 1e-3
    assert ref.finished
    np.testing.assert_allclose(kin.tcp_pose(q).rotation, R1, atol=1e-3)


def test_joint_limit_margin_holds_when_the_target_is_beyond(kin: PandaKinematics) -> None:
    cfg = DiffIKConfig()
    ik = DiffIK(kin, cfg)
    q, dq = READY_Q.copy(), np.zeros(7)
    M = kin.tcp_pose(READY_Q)
    far = CartesianState.at_rest(M.translation + np.array([0.0, 0.0, 0.8]), M.rotation)  # out of reach upward
    for _ in range(3000):
        res = ik.step(q, dq, far, READY_Q)
        assert res.ok
        dq = res.dq
        q = q + dq * DT
    assert np.all(q <= PANDA.q_max - cfg.q_margin + 1e-3) and np.all(q >= PANDA.q_min + cfg.q_margin - 1e-3)


def test_bounds_collapse_instead_of_crossing() -> None:
    cfg = DiffIKConfig()
    q = PANDA.q_max - cfg.q_margin - 1e-4
    lo, hi, relaxed = joint_velocity_bounds(q, 0.9 * PANDA.dq_max, cfg)  # too fast to stop in time
    assert relaxed and np.all(lo <= hi)
    assert np.all(hi >= 0.9 * PANDA.dq_max - cfg.acceleration_factor * PANDA.ddq_max * DT - 1e-12)


def test_damper_stops_the_approach_to_an_obstacle(kin: PandaKinematics) -> None:
    """A horizontal plane 5 cm under the TCP; the reference dives 20 cm through it."""
    params = DamperParams(d_influence=0.04, d_safe=0.01, xi=0.2)
    ik = DiffIK(kin, DiffIKConfig(dampers=params))
    M = kin.tcp_pose(READY_Q)
    plane_z = M.translation[2] - 0.05
    ref = CartesianReference(CartesianState.at_rest(M.translation, M.rotation), DT)
    ref.set_target(M.translation - np.array([0.0, 0.0, 0.2]), M.rotation)
    q, dq, dmin = READY_Q.copy(), np.zeros(7), np.inf
    tcp = kin.tcp_id
    for _ in range(2500):
        kin.update(q)
        p = kin.data.oMf[tcp].translation.copy()
        d = p[2] - plane_z
        row = CollisionRow(d, np.array([0.0, 0.0, 1.0]), kin.point_jacobian(tcp, p))
        res = ik.step(q, dq, ref.state, READY_Q, [row])
        assert res.ok and res.active_collision_rows == (1 if d < params.d_influence else 0)
        ref.step()
        dq = res.dq
        q = q + dq * DT
        dmin = min(dmin, d)
    assert dmin > params.d_safe - 1e-3


def test_failed_solve_returns_a_status(kin: PandaKinematics) -> None:
    ik = DiffIK(kin)
    M = kin.tcp_pose(READY_Q)
    bad = CartesianState(np.array([np.nan, 0.0, 0.0]), M.rotation)
    res = ik.step(READY_Q, np.zeros(7), bad, READY_Q)
    assert not res.ok and res.status == DiffIKStatus.FAILED
    np.testing.assert_array_equal(res.dq, np.zeros(7))
    ok = ik.step(READY_Q, np.zeros(7), CartesianState.at_rest(M.translation, M.rotation), READY_Q)
    assert ok.ok  # the QP recovers on the next tick


def test_rejected_problem_data_fail_the_step(kin: PandaKinematics) -> None:
    """OSQP keeps the old problem when it rejects an update (here an empty box, l > u): that
    tick must fail, never return the previous solution. (The numpy path: the bounds are patched,
    which the step kernel computes itself.)"""
    ik = DiffIK(kin, use_kernel=False)
    state = CartesianState.at_rest(kin.tcp_pose(READY_Q).translation, kin.tcp_pose(READY_Q).rotation)
    assert ik.step(READY_Q, np.zeros(7), state, READY_Q).ok
    into = ik._bounds.into

    def inverted(q, dq_prev, lower, upper):
        relaxed = into(q, dq_prev, lower, upper)
        lower[0], upper[0] = 1.0, -1.0
        return relaxed

    ik._bounds.into = inverted
    res = ik.step(READY_Q, np.zeros(7), state, READY_Q)
    assert not res.ok and res.status is DiffIKStatus.FAILED


def test_self_motion_toward_a_far_posture_is_capped_and_keeps_the_tcp_still(kin: PandaKinematics) -> None:
    cfg = DiffIKConfig()
    ik, filt = DiffIK(kin, cfg), JointFilter(READY_Q, DT)
    M = kin.tcp_pose(READY_Q)
    ref = CartesianReference(CartesianState.at_rest(M.translation, M.rotation), DT)
    q_nom = READY_Q + np.array([1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0])  # far along joints 1 and 3
    q, dq, speeds = READY_Q.copy(), np.zeros(7), []
    for _ in range(1500):
        res = ik.step(q, dq, ref.state, q_nom)
        assert res.ok
        J = kin.tcp_jacobian(q)
        n = np.linalg.svd(J)[2][-1]  # unit null-space direction
        speeds.append(abs(float(n @ res.dq)))
        cmd = filt.step(res.dq)
        q, dq = cmd.q, cmd.dq
    assert max(speeds) <= cfg.posture_speed_max + 0.02
    assert max(speeds) > 0.5 * cfg.posture_speed_max  # it does move toward q_nom
    assert np.linalg.norm(kin.tcp_pose(q).translation - M.translation) < 1e-3
