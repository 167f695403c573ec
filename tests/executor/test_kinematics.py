"""Pinocchio model of the arm, its TCP Jacobian, and the casadi FK against it."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from famhri_rt.kinematics import PandaKinematics
from famhri_rt.kinematics.casadi_fk import fk_function
from famhri_rt.robot import ARM_JOINTS, READY_Q
from famhri_rt.safety.limits import PANDA


def test_reduced_model_is_the_arm(kin: PandaKinematics) -> None:
    assert kin.nq == 7
    assert tuple(kin.model.names[1:]) == ARM_JOINTS
    np.testing.assert_allclose(kin.q_min, PANDA.q_min)
    np.testing.assert_allclose(kin.q_max, PANDA.q_max)


def test_ready_pose_tcp(kin: PandaKinematics) -> None:
    M = kin.tcp_pose(READY_Q)
    np.testing.assert_allclose(M.translation, [0.307, 0.0, 0.487], atol=1e-3)
    np.testing.assert_allclose(M.rotation[:, 2], [0.0, 0.0, -1.0], atol=1e-9)  # approach axis points down


def test_tcp_jacobian_matches_finite_differences(kin: PandaKinematics, rng: np.random.Generator) -> None:
    for _ in range(5):
        q = rng.uniform(kin.q_min, kin.q_max)
        J = kin.tcp_jacobian(q)
        M0 = kin.tcp_pose(q)
        h = 1e-7
        for i in range(7):
            dq = np.zeros(7)
            dq[i] = h
            M1 = kin.tcp_pose(q + dq)
            v = (M1.translation - M0.translation) / h
            w = pin.log3(M1.rotation @ M0.rotation.T) / h  # world-aligned angular velocity
            np.testing.assert_allclose(J[:3, i], v, atol=1e-5)
            np.testing.assert_allclose(J[3:, i], w, atol=1e-5)


def test_pose_and_jacobian_together_agree(kin: PandaKinematics) -> None:
    M, J = kin.tcp_pose_and_jacobian(READY_Q)
    np.testing.assert_allclose(M.homogeneous, kin.tcp_pose(READY_Q).homogeneous)
    np.testing.assert_allclose(J, kin.tcp_jacobian(READY_Q), atol=1e-12)


def test_point_jacobian_matches_finite_differences(kin: PandaKinematics) -> None:
    fid = kin.frame_id("panda_link5")
    kin.update(READY_Q)
    local = np.array([0.03, -0.02, 0.1])
    p0 = kin.frame_pose(fid).act(local)
    J = kin.point_jacobian(fid, p0)
    h = 1e-7
    for i in range(7):
        q = READY_Q.copy()
        q[i] += h
        kin.update(q)
        np.testing.assert_allclose(J[:, i], (kin.frame_pose(fid).act(local) - p0) / h, atol=1e-5)


def test_casadi_fk_matches_pinocchio(kin: PandaKinematics, rng: np.random.Generator) -> None:
    fk = fk_function(kin.model)
    for _ in range(300):
        q = rng.uniform(kin.q_min, kin.q_max)
        p, R = fk(q)
        M = kin.tcp_pose(q)
        assert np.max(np.abs(np.asarray(p).ravel() - M.translation)) < 1e-9
        assert np.max(np.abs(np.asarray(R) - M.rotation)) < 1e-9
