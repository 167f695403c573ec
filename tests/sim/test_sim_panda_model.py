"""The simulated Panda is the URDF Pinocchio loads, completed as docs/sim.md says."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from famhri_rt.assets import panda_urdf, share_dir
from famhri_rt.dsl.scene import READY_TCP
from famhri_rt.robot import ARM_JOINTS, READY_Q
from famhri_rt.safety.limits import PANDA
from famhri_rt.sim import panda_model
from famhri_rt.sim.world import World


@pytest.fixture(scope="module")
def arm() -> tuple[mujoco.MjModel, mujoco.MjData]:
    m = panda_model.panda_spec().compile()
    return m, mujoco.MjData(m)


def _set_q(m: mujoco.MjModel, d: mujoco.MjData, q: np.ndarray) -> None:
    for name, qi in zip(ARM_JOINTS, q):
        d.qpos[m.jnt_qposadr[m.joint(name).id]] = qi
    mujoco.mj_kinematics(m, d)


def test_tcp_site_matches_pinocchio_panda_hand_tcp(arm: tuple[mujoco.MjModel, mujoco.MjData]) -> None:
    m, d = arm
    model = pin.buildModelFromUrdf(str(panda_urdf()))
    data = model.createData()
    fid = model.getFrameId("panda_hand_tcp")
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = rng.uniform(PANDA.q_min, PANDA.q_max)
        _set_q(m, d, q)
        qp = np.zeros(model.nq)
        qp[:7] = q
        pin.framesForwardKinematics(model, data, qp)
        T = data.oMf[fid]
        site = m.site(panda_model.TCP_SITE).id
        np.testing.assert_allclose(d.site_xpos[site], T.translation, atol=1e-6)
        np.testing.assert_allclose(d.site_xmat[site].reshape(3, 3), T.rotation, atol=1e-6)
    assert share_dir().is_dir()


def test_ready_pose_tcp_is_the_dsl_default(arm: tuple[mujoco.MjModel, mujoco.MjData]) -> None:
    m, d = arm
    _set_q(m, d, READY_Q)
    np.testing.assert_allclose(d.site_xpos[m.site(panda_model.TCP_SITE).id], READY_TCP, atol=1e-3)


def test_options_actuators_and_the_single_finger_coupling(arm: tuple[mujoco.MjModel, mujoco.MjData]) -> None:
    m, _ = arm
    assert m.opt.timestep == pytest.approx(0.001)
    assert m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert m.opt.impratio == pytest.approx(10.0)
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert m.neq == 1 and m.eq_type[0] == mujoco.mjtEq.mjEQ_JOINT  # the URDF mimic, not duplicated
    assert m.nu == 15  # 7 servos, 7 feed-forward motors, 1 gripper
    for i, name in enumerate(ARM_JOINTS):
        j = m.joint(name).id
        np.testing.assert_allclose(m.jnt_actfrcrange[j], [-PANDA.tau_max[i], PANDA.tau_max[i]])
        assert m.dof_armature[m.jnt_dofadr[j]] == pytest.approx(panda_model.ARMATURE)


def test_gravity_is_compensated_inside_the_torque_clamp(arm: tuple[mujoco.MjModel, mujoco.MjData]) -> None:
    m, d = arm
    mujoco.mj_resetData(m, d)
    _set_q(m, d, READY_Q)
    d.ctrl[:7] = READY_Q
    mujoco.mj_forward(m, d)
    dofs = [m.jnt_dofadr[m.joint(n).id] for n in ARM_JOINTS]
    # at rest on target the only actuator torque is gravity compensation, equal to the bias force
    np.testing.assert_allclose(d.qfrc_actuator[dofs], d.qfrc_bias[dofs], atol=1e-9)
    for _ in range(1000):
        mujoco.mj_step(m, d)
    assert np.abs(d.qpos[[m.jnt_qposadr[m.joint(n).id] for n in ARM_JOINTS]] - READY_Q).max() < 1e-9


def test_total_joint_torque_never_exceeds_tau_max(arm: tuple[mujoco.MjModel, mujoco.MjData]) -> None:
    m, d = arm
    mujoco.mj_resetData(m, d)
    _set_q(m, d, READY_Q)
    d.ctrl[:7] = READY_Q + 1.0  # a rad off on every joint: the servos saturate
    d.ctrl[7:14] = PANDA.tau_max  # and the feed-forward pushes the same way
    dofs = [m.jnt_dofadr[m.joint(n).id] for n in ARM_JOINTS]
    peak = np.zeros(7)
    for _ in range(200):
        mujoco.mj_step(m, d)
        peak = np.maximum(peak, np.abs(d.qfrc_actuator[dofs]))
    assert np.all(peak <= PANDA.tau_max + 1e-6)
    assert np.all(peak >= 0.99 * PANDA.tau_max)  # and they do reach it


def test_every_robot_geom_has_a_link_name(s4: World) -> None:
    robot_things = {t for t in s4.geom_thing if t.startswith("panda_")}
    assert robot_things == {f"panda_link{i}" for i in range(8)} | {"panda_hand", "panda_leftfinger",
                                                                   "panda_rightfinger"}
