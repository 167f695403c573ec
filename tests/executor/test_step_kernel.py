"""The casadi step kernel of the diff-IK gives the numpy path's results, tick by tick."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from famhri_rt.ik import DiffIK, DiffIKConfig, DiffIKStatus
from famhri_rt.ik.dampers import DamperRows
from famhri_rt.kinematics import PandaKinematics
from famhri_rt.motion import CartesianState, CircleReference, JointFilter
from famhri_rt.robot import READY_Q
from famhri_rt.safety.limits import PANDA


def _pair(kin: PandaKinematics, cfg: DiffIKConfig | None = None) -> tuple[DiffIK, DiffIK]:
    fast, slow = DiffIK(kin, cfg), DiffIK(kin, cfg, use_kernel=False)
    assert fast.kernel is not None and slow.kernel is None
    return fast, slow


def _ref(kin: PandaKinematics, q: np.ndarray, rng: np.random.Generator, scale: float) -> CartesianState:
    M = kin.tcp_pose(q)
    R = pin.exp3(scale * rng.normal(size=3)) @ M.rotation
    return CartesianState(M.translation + scale * 0.1 * rng.normal(size=3), R, 0.2 * rng.normal(size=3),
                          0.3 * rng.normal(size=3))


def _rows(rng: np.random.Generator, k: int) -> DamperRows:
    rows = DamperRows.empty(12)
    rows.count = k
    rows.rate[:k] = rng.normal(size=(k, 7))
    rows.distance[:k] = np.sort(rng.uniform(0.0, 0.1, size=k))
    return rows


def _qp(ik: DiffIK) -> tuple[np.ndarray, np.ndarray]:
    """``H`` and ``g`` of the last step, from the values the kernel wrote for OSQP."""
    H = np.zeros((7, 7))
    for k, (r, c) in enumerate(zip(*ik._h_idx)):
        H[r, c] = H[c, r] = ik._Px28[k]
    return H, ik._qv7.copy()


def _accurate_qp(H, g, rho, lo, hi, A, b):  # type: ignore[no-untyped-def]
    """The same QP by OSQP at 1e-10 with polishing (the reference optimum)."""
    import osqp
    from scipy import sparse

    P = sparse.csc_matrix(np.block([[H, np.zeros((7, 1))], [np.zeros((1, 7)), np.array([[rho]])]]))
    rows = np.hstack([A, -np.ones((len(b), 1))])
    Am = sparse.csc_matrix(np.vstack([np.eye(8), rows]))
    lo_all = np.concatenate([lo, [0.0], -np.inf * np.ones(len(b))])
    hi_all = np.concatenate([hi, [np.inf], b])
    solver = osqp.OSQP()
    solver.setup(P, np.concatenate([g, [0.0]]), Am, lo_all, hi_all, verbose=False, eps_abs=1e-12, eps_rel=1e-12,
                 polishing=True, max_iter=100000)
    x = solver.solve(raise_error=True).x
    return x[:7], x[7]


def _same(a, b, interior: bool = True, osqp_atol: float = 2e-5) -> None:  # type: ignore[no-untyped-def]
    """Equal results: to rounding from the interior path, to OSQP's tolerance (1e-6 on its residuals) from OSQP."""
    assert a.status == b.status
    np.testing.assert_allclose(a.dq, b.dq, rtol=0.0, atol=1e-9 if interior else osqp_atol)
    assert abs(a.position_error - b.position_error) < 1e-12 and abs(a.rotation_error - b.rotation_error) < 1e-9
    assert a.relaxed_bounds == b.relaxed_bounds and a.active_collision_rows == b.active_collision_rows


def test_kernel_equals_the_numpy_path_on_random_ticks(kin: PandaKinematics, rng: np.random.Generator) -> None:
    fast, slow = _pair(kin)
    used = {"interior": 0, "box": 0, "rows": 0, "osqp": 0, "numpy": 0}
    for t in range(400):
        q = READY_Q + 0.4 * rng.normal(size=7)
        dq_prev = rng.uniform(-0.5, 0.5, size=7)
        ref = _ref(kin, q, rng, [1e-4, 1e-2, 0.2][t % 3])
        rows = _rows(rng, t % 4) if t % 2 else None
        if rows is not None and t % 7 == 1:
            rows.distance[0] = 0.15  # beyond the influence distance: the numpy path filters it out
        if rows is not None and t % 11 == 3:
            rows.rate[rows.count - 1, 2] = np.nan
        fast_rows = rows
        if rows is not None and t % 4 == 3:  # the QP's own buffer, read in place
            fast.rows.rate[:], fast.rows.distance[:], fast.rows.count = rows.rate, rows.distance, rows.count
            fast_rows = fast.rows
        a = fast.step(q, dq_prev, ref, READY_Q, fast_rows)
        b = slow.step(q, dq_prev, ref, READY_Q, rows)
        assert fast.interior == slow.interior
        _same(a, b, fast.interior)
        assert abs(fast.manipulability - slow.manipulability) < 1e-10
        fast_ok = bool(fast.kernel.info[0])  # type: ignore[union-attr]
        path = "interior" if fast.interior else ("rows" if a.slack > 0 else "box") if fast.active_set else "osqp"
        used["numpy" if not fast_ok else path] += 1
    assert used["numpy"] > 0 and used["box"] > 0, used


def test_kernel_equals_the_numpy_path_along_a_tracked_circle(kin: PandaKinematics) -> None:
    fast, slow = _pair(kin)
    M = kin.tcp_pose(READY_Q)
    ref = CircleReference(M.translation, M.rotation, radius=0.05, speed=0.25, dt=0.001)
    filt = JointFilter(READY_Q, 0.001)
    q, dq, interior, box = READY_Q.copy(), np.zeros(7), 0, 0
    for _ in range(1500):
        a = fast.step(q, dq, ref.state, READY_Q)
        b = slow.step(q, dq, ref.state, READY_Q)
        assert fast.interior == slow.interior
        _same(a, b, fast.interior)
        interior += fast.interior and bool(fast.kernel.info[0])  # type: ignore[union-attr]
        box += fast.active_set
        ref.step()
        cmd = filt.step(b.dq)
        q, dq = cmd.q, cmd.dq
    assert interior > 1000


def test_kernel_hands_limits_and_starts_to_the_numpy_path(kin: PandaKinematics) -> None:
    fast, slow = _pair(kin)
    M = kin.tcp_pose(READY_Q)
    ref = CartesianState.at_rest(M.translation, M.rotation)
    # the first tick (no previous null-space direction) and a joint at its margin
    for q in (READY_Q, np.minimum(READY_Q + np.array([0, 0, 0, 0, 0, 0, 3.0]), PANDA.q_max - 0.01)):
        a, b = fast.step(q, np.zeros(7), ref, READY_Q), slow.step(q, np.zeros(7), ref, READY_Q)
        assert not fast.kernel.info[0]  # type: ignore[union-attr]
        _same(a, b, fast.interior)


def test_kernel_fails_like_the_numpy_path_on_a_nan(kin: PandaKinematics) -> None:
    fast, slow = _pair(kin)
    M = kin.tcp_pose(READY_Q)
    ref = CartesianState.at_rest(M.translation, M.rotation)
    fast.step(READY_Q, np.zeros(7), ref, READY_Q)
    slow.step(READY_Q, np.zeros(7), ref, READY_Q)
    bad = CartesianState.at_rest(M.translation + np.array([np.nan, 0.0, 0.0]), M.rotation)
    a, b = fast.step(READY_Q, np.zeros(7), bad, READY_Q), slow.step(READY_Q, np.zeros(7), bad, READY_Q)
    assert a.status is DiffIKStatus.FAILED and b.status is DiffIKStatus.FAILED


def test_kernel_tracks_a_configuration_in_the_fr3_config(kin: PandaKinematics, rng: np.random.Generator) -> None:
    from famhri_rt.executor.config import ExecutorConfig
    from famhri_rt.safety.limits import FR3_ARM

    cfg = ExecutorConfig(arm=FR3_ARM).diffik
    assert cfg.envelope is not None
    fast, slow = _pair(kin, cfg)
    kernel_ticks = 0
    for _ in range(100):
        q = READY_Q + 0.3 * rng.normal(size=7)
        ref = _ref(kin, q, rng, 1e-2)
        dq_prev = rng.uniform(-0.3, 0.3, size=7)
        a, b = fast.step(q, dq_prev, ref, READY_Q), slow.step(q, dq_prev, ref, READY_Q)
        _same(a, b, fast.interior and slow.interior)
        kernel_ticks += bool(fast.kernel.info[0])  # type: ignore[union-attr]
    # the envelope is applied inside the kernel, not by sending every FR3 tick to the numpy path
    assert kernel_ticks > 50, kernel_ticks


def test_the_fr3_envelope_bounds_the_kernel_box_near_a_limit(kin: PandaKinematics) -> None:
    from famhri_rt.executor.config import ExecutorConfig
    from famhri_rt.safety.limits import FR3_ARM

    cfg = ExecutorConfig(arm=FR3_ARM).diffik
    fast, slow = _pair(kin, cfg)
    q = READY_Q.copy()
    q[6] = FR3_ARM.joints.q_max[6] - 0.1  # 0.1 rad from joint 7's limit: the envelope is down to 1.5 rad/s
    dq_prev = np.zeros(7)
    ref = _ref(kin, q, np.random.default_rng(3), 1e-2)
    for _ in range(2):  # the first tick (no null-space direction yet) is the numpy path's
        a, b = fast.step(q, dq_prev, ref, READY_Q), slow.step(q, dq_prev, ref, READY_Q)
    _same(a, b, fast.interior and slow.interior)
    assert bool(fast.kernel.info[0])  # type: ignore[union-attr]  # the kernel's own path
    env = cfg.velocity_factor * FR3_ARM.envelope.upper(FR3_ARM.joints, q)[6]
    assert env < cfg.velocity_factor * FR3_ARM.joints.dq_max[6] and a.dq[6] <= env + 1e-9


def test_the_virtual_machine_fallback_gives_the_compiled_results(kin: PandaKinematics, rng: np.random.Generator,
                                                                 monkeypatch) -> None:  # type: ignore[no-untyped-def]
    fast = DiffIK(kin)
    monkeypatch.setenv("FAMHRI_NO_COMPILE", "1")
    vm = DiffIK(kin)
    assert vm.kernel is not None and not vm.kernel.fn.is_a("External")
    for _ in range(50):
        q = READY_Q + 0.3 * rng.normal(size=7)
        ref = _ref(kin, q, rng, 1e-3)
        a, b = fast.step(q, np.zeros(7), ref, READY_Q), vm.step(q, np.zeros(7), ref, READY_Q)
        _same(a, b, fast.interior and vm.interior)


def test_binding_dampers_are_solved_by_the_row_active_set_as_osqp_solves_them(kin: PandaKinematics) -> None:
    """The TCP driven down through a plane 5 cm below it: two near-parallel damper rows bind with a
    positive slack; the row active set (no OSQP) gives OSQP's commands to its tolerance."""
    fast, slow = _pair(kin)
    filt = JointFilter(READY_Q, 0.001)
    M = kin.tcp_pose(READY_Q)
    plane = M.translation[2] - 0.05
    q, dq, rows_path = READY_Q.copy(), np.zeros(7), 0
    for t in range(800):
        kin.update(q)
        p = kin.tcp_pose(q).translation
        Jv = kin.tcp_jacobian(q)[:3]
        rows = DamperRows.empty(12)
        rows.count = 2
        rows.rate[0], rows.distance[0] = Jv[2], p[2] - plane  # d = p_z - plane, d' = v_z
        rows.rate[1], rows.distance[1] = 0.98 * Jv[2] + 0.02 * Jv[0], p[2] - plane + 1e-4
        ref = CartesianState(M.translation - np.array([0.0, 0.0, min(2e-4 * t, 0.12)]), M.rotation,
                             np.array([0.0, 0.0, -0.2 if t < 600 else 0.0]))
        fast.rows.rate[:], fast.rows.distance[:], fast.rows.count = rows.rate, rows.distance, rows.count
        a, b = fast.step(q, dq, ref, READY_Q, fast.rows), slow.step(q, dq, ref, READY_Q, rows)
        if fast.active_set and a.slack > 0:
            # the KKT point: feasible, and no costlier than OSQP's (which is exact only to its tolerance)
            rows_path += 1
            H, g = _qp(fast)
            A = -fast.rows.rate[:2]  # rows -J_n x - s <= b(d)
            bnd = fast._u[fast._nx:fast._nx + 2]
            assert np.all(A @ a.dq - a.slack <= bnd + 1e-9) and a.slack >= 0.0
            assert np.all(fast._l7 <= a.dq) and np.all(a.dq <= fast._u7)
            x_ref, s_ref = _accurate_qp(H, g, fast.cfg.slack_weight, fast._l7, fast._u7, A, bnd)
            np.testing.assert_allclose(a.dq, x_ref, rtol=0.0, atol=1e-7)  # the exact optimum
            assert abs(a.slack - s_ref) < 1e-8
            np.testing.assert_allclose(a.dq, b.dq, rtol=0.0, atol=1e-3)  # and OSQP's, to its tolerance
        else:  # two OSQP solves from different warm starts: the slack weight makes x's error ~1e-5
            _same(a, b, fast.interior, 2e-4)
        cmd = filt.step(b.dq)
        q, dq = cmd.q, cmd.dq
    assert rows_path > 50
