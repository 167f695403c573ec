"""``MujocoPanda`` behaves like the robot interface promises, on real physics."""

from __future__ import annotations

import numpy as np
import pytest
from sim_scripted import hold, quintic, run

from famhri_rt.robot import GRIPPER_MAX_WIDTH, READY_Q, GripperCommand, JointCommand, RobotBackend
from famhri_rt.safety.limits import PANDA
from famhri_rt.sim.backend import GRIPPER_SPEED, CommandError, MujocoPanda
from famhri_rt.sim.panda_model import KP
from famhri_rt.sim.world import build_world


@pytest.fixture()
def robot() -> MujocoPanda:
    return MujocoPanda(build_world("S1", 0))


def test_is_a_robot_backend_starting_ready_and_open(robot: MujocoPanda) -> None:
    assert isinstance(robot, RobotBackend)
    assert robot.dt == pytest.approx(0.001)
    s = robot.read_state()
    assert s.t == 0.0
    np.testing.assert_allclose(s.q, READY_Q, atol=1e-6)
    np.testing.assert_allclose(s.dq, 0.0, atol=1e-6)
    assert s.gripper_width == pytest.approx(GRIPPER_MAX_WIDTH, abs=1e-4)
    robot.write_command(JointCommand(q=READY_Q, dq=np.zeros(7)))
    for _ in range(5):
        robot.step()
    assert robot.read_state().t == pytest.approx(0.005)


def test_tracks_a_joint_space_move_within_10_mrad(robot: MujocoPanda) -> None:
    # every joint 0.6 rad in 1 s: peak 1.1 rad/s, 5.8 rad/s^2 (half the Panda's joint-2 limit)
    goal = READY_Q + np.array([0.6, 0.4, -0.6, 0.6, 0.6, -0.6, 0.6])
    worst = run(robot, quintic(READY_Q, goal, 1.0, robot.dt))
    assert worst < 0.01
    settle = hold(robot, goal, 0.5)
    assert settle < 0.01
    np.testing.assert_allclose(robot.read_state().q, goal, atol=1e-4)


def test_feed_forward_torque_adds_to_the_servo(robot: MujocoPanda) -> None:
    tau = np.zeros(7)
    tau[6] = 4.0  # N m on joint 7: the servo settles tau / kp away from the reference
    cmd = JointCommand(q=READY_Q, dq=np.zeros(7), tau_ff=tau)
    run(robot, (cmd for _ in range(1500)))
    offset = robot.read_state().q - READY_Q
    assert offset[6] == pytest.approx(4.0 / KP[6], rel=0.05)
    assert np.abs(offset[:6]).max() < 2e-4


def test_torque_stays_within_tau_max_when_far_off(robot: MujocoPanda) -> None:
    cmd = JointCommand(q=READY_Q + 0.8, dq=np.zeros(7), tau_ff=PANDA.tau_max * 2)
    peak = np.zeros(7)
    for _ in range(100):
        robot.write_command(cmd)
        robot.step()
        peak = np.maximum(peak, np.abs(robot.read_state().tau))
    assert np.all(peak <= PANDA.tau_max + 1e-6)


def test_gripper_moves_at_its_speed_and_reaches_the_width(robot: MujocoPanda) -> None:
    robot.command_gripper(GripperCommand(width=0.03, force=40.0))
    hold_q = READY_Q.copy()
    hold(robot, hold_q, 0.1)
    w = robot.read_state().gripper_width
    assert GRIPPER_MAX_WIDTH - w <= GRIPPER_SPEED * 0.1 + 2e-3  # rate limited
    assert GRIPPER_MAX_WIDTH - w > 0.005  # but moving
    hold(robot, hold_q, 0.8)
    assert robot.read_state().gripper_width == pytest.approx(0.03, abs=1e-3)
    robot.command_gripper(GripperCommand(width=0.08))
    hold(robot, hold_q, 0.8)
    assert robot.read_state().gripper_width == pytest.approx(0.08, abs=1e-3)


@pytest.mark.parametrize(
    "cmd",
    [
        JointCommand(q=np.full(7, np.nan), dq=np.zeros(7)),
        JointCommand(q=np.zeros(6), dq=np.zeros(7)),
        JointCommand(q=np.zeros(7), dq=np.zeros(7), tau_ff=np.array([np.inf] * 7)),
    ],
)
def test_refuses_malformed_joint_commands(robot: MujocoPanda, cmd: JointCommand) -> None:
    with pytest.raises(CommandError):
        robot.write_command(cmd)


def test_refuses_gripper_force_beyond_the_hand(robot: MujocoPanda) -> None:
    with pytest.raises(CommandError):
        robot.command_gripper(GripperCommand(width=0.0, force=500.0))
