"""Plan-time IK (casadi + IPOPT): reachable poses are solved within the limits,
unreachable ones are reported, never raised."""

from __future__ import annotations

import numpy as np
import pytest

from famhri_rt.kinematics import PandaKinematics
from famhri_rt.kinematics.ik import IKSettings, PandaIK
from famhri_rt.robot import READY_Q


@pytest.fixture(scope="module")
def ik() -> PandaIK:
    return PandaIK()


def test_reachable_targets_are_solved(ik: PandaIK, kin: PandaKinematics, rng: np.random.Generator) -> None:
    times = []
    for _ in range(10):
        q_true = np.clip(READY_Q + rng.normal(0.0, 0.4, 7), kin.q_min + 0.1, kin.q_max - 0.1)
        M = kin.tcp_pose(q_true)
        res = ik.solve(M.translation, M.rotation, [READY_Q])
        times.append(res.solve_time_s)
        assert res.success, res
        assert res.position_error < 1e-4 and res.rotation_error < 1e-3
        assert np.all(res.q >= kin.q_min + 0.05 - 1e-8) and np.all(res.q <= kin.q_max - 0.05 + 1e-8)
        M2 = kin.tcp_pose(res.q)  # Pinocchio agrees with the casadi model
        assert np.linalg.norm(M2.translation - M.translation) < 1e-4
    print(f"IK median solve time {1e3 * np.median(times):.1f} ms")


def test_grasp_pose_above_the_table(ik: PandaIK, kin: PandaKinematics) -> None:
    down = np.diag([1.0, -1.0, -1.0])
    res = ik.solve(np.array([0.5, 0.15, 0.1]), down, [READY_Q])
    assert res.success
    np.testing.assert_allclose(kin.tcp_pose(res.q).translation, [0.5, 0.15, 0.1], atol=1e-4)


def test_unreachable_target_reports_failure(ik: PandaIK) -> None:
    res = ik.solve(np.array([1.5, 0.0, 0.5]), np.eye(3), [READY_Q, np.zeros(7)])
    assert not res.success
    assert res.position_error > 0.3


def test_margin_is_respected() -> None:
    ik = PandaIK(IKSettings(margin=0.2))
    res = ik.solve(np.array([0.4, 0.0, 0.4]), np.diag([1.0, -1.0, -1.0]), [READY_Q])
    assert np.all(res.q >= ik.q_lo - 1e-8) and np.all(res.q <= ik.q_hi + 1e-8)
