"""The fast plan-time IK: the Newton solve lands where IPOPT lands, and never gives a verdict by itself.

``FastPoseIK`` keeps ``PandaIK.solve``'s contract (seeds in turn, first success,
else the best failure), so it can replace it wherever plan-time IK runs (the
verifier's kinematic pass, the executor's pre-segment check).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from famhri_rt.appendix import COMMANDS
from famhri_rt.collision.swept import SweptChecker
from famhri_rt.dsl.analysis import analyse
from famhri_rt.executor.segment_check import SegmentChecker
from famhri_rt.ik.pose_ik import NEWTON_STATUS, FastPoseIK
from famhri_rt.ik.pose_newton import PoseNewton
from famhri_rt.kinematics.ik import PandaIK
from famhri_rt.kinematics.panda import PandaKinematics
from famhri_rt.robot import READY_Q
from famhri_rt.skills.kinematic_solution import solution_for
from famhri_rt.skills.reachability import ReachabilityCheck
from famhri_rt.skills.segment import Segment

DOWN = np.diag([1.0, -1.0, -1.0])


@pytest.fixture(scope="module")
def fast() -> FastPoseIK:
    return FastPoseIK()


@pytest.fixture(scope="module")
def kin() -> PandaKinematics:
    return PandaKinematics()


def _targets(kin: PandaKinematics, n: int, spread: float, seed: int = 3) -> list[tuple[np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        q = np.clip(READY_Q + rng.normal(0.0, spread, 7), kin.q_min + 0.15, kin.q_max - 0.15)
        M = kin.tcp_pose(q)
        out.append((M.translation.copy(), M.rotation.copy()))
    return out


def test_newton_answers_are_ipopt_answers(fast: FastPoseIK, kin: PandaKinematics) -> None:
    """On reachable targets a certain Newton answer is IPOPT's minimiser from the same seed."""
    certain = 0
    for p, R in _targets(kin, 8, 0.3):
        g = fast.newton.solve(p, R, READY_Q)
        exact = fast.exact.solve(p, R, [READY_Q])
        assert exact.success
        if g.certain:
            certain += 1
            assert np.max(np.abs(g.q - exact.q)) < 1e-5
            assert g.position_error < 1e-5 and g.rotation_error < 1e-4
            assert np.all(g.q > fast.q_lo) and np.all(g.q < fast.q_hi)
    assert certain >= 6  # near the seed, Newton is almost always certain


def test_unreachable_target_is_reported_by_ipopt(fast: FastPoseIK) -> None:
    before = fast.stats["ipopt"]
    res = fast.solve(np.array([1.5, 0.0, 0.5]), np.eye(3), [READY_Q, np.zeros(7)])
    assert not res.success and res.position_error > 0.3
    assert res.status != NEWTON_STATUS
    assert fast.stats["ipopt"] == before + 2  # both seeds went to the exact solve


def test_solve_keeps_the_contract_of_pandaik(fast: FastPoseIK, kin: PandaKinematics) -> None:
    p = np.array([0.5, 0.15, 0.1])
    res = fast.solve(p, DOWN, [READY_Q])
    assert res.success
    np.testing.assert_allclose(kin.tcp_pose(res.q).translation, p, atol=1e-4)
    res.q[:] = 0.0  # the caller's copy: the remembered answer is not touched
    again = fast.solve(p, DOWN, [READY_Q])
    np.testing.assert_allclose(kin.tcp_pose(again.q).translation, p, atol=1e-4)


def test_a_path_into_a_bound_is_not_certain() -> None:
    """A target that needs joint 4 past its range: Newton stops at the bound and says so."""
    newton = PoseNewton()
    kin = PandaKinematics()
    q = READY_Q.copy()
    q[3] = -0.02  # beyond q_max - margin = -0.1198 rad
    M = kin.tcp_pose(q)
    r = newton.solve(M.translation, M.rotation, READY_Q)
    assert not r.certain


def test_drop_in_for_the_executors_pre_segment_check(fast: FastPoseIK) -> None:
    """The hook for the executor: ``SegmentChecker(FastPoseIK(), ...)`` checks each segment of a verified
    plan as with ``PandaIK`` (same goal within IPOPT's precision, same sweep), seeded along the path."""
    from famhri_rt.sim.executor_channels import SimChannels  # a composition root may import the simulation
    from famhri_rt.sim.world import build_world


    scene = SimChannels(build_world("S3", 0)).latest()
    reach = ReachabilityCheck()
    a = analyse(json.dumps(COMMANDS["put_on_plate"][1](scene)), scene, extra_checks=[reach])
    assert a.ok
    kin = PandaKinematics()
    exact, quick = SegmentChecker(PandaIK(), SweptChecker(kin)), SegmentChecker(fast, SweptChecker(kin))
    q = READY_Q.copy()
    pose = kin.tcp_pose(q)
    p, R = pose.translation.copy(), pose.rotation.copy()
    for sol in reach.solutions[:3]:  # the first segments: rise, travel, descend to the grasp
        seg = Segment("move", sol.name, sol.step, position=sol.position, rotation=sol.rotation)
        a_chk = exact.check(seg, q, scene, 0.08, p, R)
        b_chk = quick.check(seg, q, scene, 0.08, p, R)
        assert a_chk.q_goal is not None and b_chk.q_goal is not None
        assert np.max(np.abs(a_chk.q_goal - b_chk.q_goal)) < 1e-5
        assert b_chk.clearance == pytest.approx(a_chk.clearance, abs=1e-4)
        assert solution_for(reach.solutions, seg) is not None
        q, p, R = b_chk.q_goal, sol.position, sol.rotation
