"""Contact query for the safety monitor, and the fault hooks that provoke contacts and errors."""

from __future__ import annotations

import numpy as np
import pytest
from sim_scripted import hold, pick_up, quintic, run, solve_ik

from famhri_rt.robot import READY_Q, GripperCommand, JointCommand
from famhri_rt.sim import contacts, faults, predicates
from famhri_rt.sim.backend import MujocoPanda
from famhri_rt.sim.world import build_world


def test_resting_arm_touches_nothing() -> None:
    world = build_world("S4", 1)
    robot = MujocoPanda(world)
    hold(robot, READY_Q, 0.2)
    assert contacts.robot_contacts(world) == []


def test_obstacle_dropped_into_the_path_is_reported_and_stops_the_arm() -> None:
    world = build_world("S1", 1)
    robot = MujocoPanda(world)
    tcp, R = world.tcp_pose()
    goal = solve_ik(world, tcp + np.array([0.0, 0.0, -0.25]), R, READY_Q)
    commands = list(quintic(READY_Q, goal, 1.5, robot.dt))
    run(robot, iter(commands[:300]))  # mid-run ...
    faults.drop_obstacle(world, "obstacle_1", (tcp[0], tcp[1], tcp[2] - 0.21))  # ... a box appears below the hand
    seen: set[tuple[str, str]] = set()
    peak = 0.0
    for cmd in commands[300:]:
        robot.write_command(cmd)
        robot.step()
        for p in contacts.robot_contacts(world):
            if p.involves("obstacle_1"):
                seen.add((p.a, p.b))
                peak = max(peak, p.force)
    assert any(pair for pair in seen if pair[0].startswith("panda_") or pair[1].startswith("panda_"))
    assert peak > 5.0
    error = np.abs(robot.read_state().q - goal).max()
    assert error > 0.01  # blocked: the arm could not reach the goal through the box
    faults.park_obstacle(world, "obstacle_1")
    hold(robot, goal, 1.0)
    assert not any(p.involves("obstacle_1") for p in contacts.contact_pairs(world))
    assert np.abs(robot.read_state().q - goal).max() < 1e-3


def test_grasp_contacts_name_the_fingers_and_the_squeeze() -> None:
    world = build_world("S2", 3)
    robot = MujocoPanda(world)
    pick_up(robot, world, "cup_1", lift=0.05, below_top=0.03)
    pairs = {(p.a, p.b): p for p in contacts.robot_contacts(world)}
    left = pairs[("cup_1", "panda_leftfinger")]
    right = pairs[("cup_1", "panda_rightfinger")]
    for p in (left, right):
        assert 50.0 < p.force < 110.0  # about the 70 N grasp force, plus friction carrying the cup
    liquid = [p for p in contacts.contact_pairs(world) if p.involves("liquid")]
    assert liquid and all(p.involves("cup_1") for p in liquid)  # the spheres ride in the cup


def test_slippery_fingers_drop_the_cup() -> None:
    world = build_world("S2", 3)
    robot = MujocoPanda(world)
    q, _, _ = pick_up(robot, world, "cup_1", lift=0.10, below_top=0.03)
    assert predicates.held_and_lifted(world, "cup_1")
    faults.set_grip_friction(world, 0.001)  # 140 N squeeze x 0.001 holds 0.14 N of the 1.6 N weight
    hold(robot, q, 0.8)
    assert not predicates.held_and_lifted(world, "cup_1")
    assert world.object_pose("cup_1")[0][2] < world.rest_positions["cup_1"][2] + 0.05
    faults.restore_grip_friction(world)


def test_push_and_weak_joint_raise_the_tracking_error() -> None:
    world = build_world("S1", 2)
    robot = MujocoPanda(world)
    faults.push(world, "panda_link7", (0.0, 80.0, 0.0))
    hold(robot, READY_Q, 0.3)
    pushed = np.abs(robot.read_state().q - READY_Q).max()
    faults.clear_push(world)
    hold(robot, READY_Q, 0.5)
    assert pushed > 5e-3 and np.abs(robot.read_state().q - READY_Q).max() < 1e-4
    faults.weaken_joint(world, 3, 0.2)  # joint 4 limited to 17.4 N m: it needs 22 N m to hold the ready pose
    hold(robot, READY_Q, 0.5)
    assert np.abs(robot.read_state().q - READY_Q)[3] > 0.05
    assert np.abs(robot.read_state().tau[3]) <= 17.4 + 1e-6


def test_jammed_gripper_ignores_commands() -> None:
    world = build_world("S1", 2)
    robot = MujocoPanda(world)
    faults.jam_gripper(world)
    robot.command_gripper(GripperCommand(width=0.0))
    hold(robot, READY_Q, 0.6)
    assert robot.read_state().gripper_width > 0.075
    faults.jam_gripper(world, jammed=False)
    hold(robot, READY_Q, 1.0)
    assert robot.read_state().gripper_width < 0.005


def test_faulty_sensors_bias_noise_and_freeze() -> None:
    world = build_world("S1", 2)
    robot = faults.FaultySensors(MujocoPanda(world), q_bias=np.full(7, 0.01), q_noise=1e-3, seed=3)
    s = robot.read_state()
    assert np.abs(s.q - READY_Q - 0.01).max() < 5e-3
    robot.freeze()
    frozen = robot.read_state()
    robot.write_command(JointCommand(q=READY_Q, dq=np.zeros(7)))
    for _ in range(10):
        robot.step()
    assert robot.read_state() is frozen and robot.inner.read_state().t == pytest.approx(0.01)
    robot.unfreeze()
    assert robot.read_state().t == pytest.approx(0.01)
    assert robot.dt == pytest.approx(0.001)
