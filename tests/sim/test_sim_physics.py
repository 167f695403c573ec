"""Physical credibility: resting objects stay put, the hand grasps, carries and pours."""

from __future__ import annotations

import numpy as np
import pytest
from sim_scripted import down_rotation, hold, move_through, pick_up, tilt

from famhri_rt.robot import READY_Q, GripperCommand
from famhri_rt.sim import faults, predicates
from famhri_rt.sim.backend import MujocoPanda
from famhri_rt.sim.scenarios import SCENARIOS
from famhri_rt.sim.world import build_world


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_objects_at_rest_drift_under_1_mm_in_2_s(scenario: str) -> None:
    # sleeping off: every body is integrated for the whole 2 s
    world = build_world(scenario, 11, sleep=False)
    robot = MujocoPanda(world)
    start = {oid: world.object_pose(oid)[0] for oid in world.object_ids}
    arm_error = hold(robot, READY_Q, 2.0)
    assert arm_error < 1e-6
    for oid in world.object_ids:
        drift = np.linalg.norm(world.object_pose(oid)[0] - start[oid])
        assert drift < 1e-3, f"{oid} drifted {drift * 1000:.3f} mm"
    for cup in world.liquid_home:
        assert predicates.inside_cup(world, cup, world.liquid_positions(cup)).all()


def test_scripted_grasp_lifts_a_cup_10_cm_and_holds_it_2_s() -> None:
    world = build_world("S2", 3)
    robot = MujocoPanda(world)
    rest = world.object_pose("cup_1")[0]
    assert not predicates.held(world, "cup_1")
    q, _, _ = pick_up(robot, world, "cup_1", lift=0.12, below_top=0.03)
    lifted = world.object_pose("cup_1")[0]
    assert lifted[2] - rest[2] >= 0.10
    assert predicates.held_and_lifted(world, "cup_1")
    # the fingers stop on the cup (6 cm; the corners of its 16-sided wall reach 6.12 cm) and squeeze
    assert 0.058 <= robot.read_state().gripper_width <= 0.0615
    hold(robot, q, 2.0)
    held = world.object_pose("cup_1")[0]
    assert held[2] - rest[2] >= 0.10
    assert np.linalg.norm(held - lifted) < 0.003  # no slipping during the hold
    assert predicates.held_and_lifted(world, "cup_1")
    assert predicates.inside_cup(world, "cup_1", world.liquid_positions("cup_1")).all()


def test_scripted_tilt_pours_at_least_80_percent_of_the_spheres() -> None:
    world = build_world("S4", 5)
    robot = MujocoPanda(world)
    # grasp the top 3 cm, palm 2.5 cm above the rim: a deeper top grasp would cover the mouth
    _, tcp, psi = pick_up(robot, world, "cup_1", lift=0.15, below_top=0.02)
    assert predicates.inside_cup(world, "cup_1", world.liquid_positions("cup_1")).all()
    q = tilt(robot, world, psi, tcp, -135.0)
    hold(robot, q, 1.5)
    inside = predicates.inside_cup(world, "cup_1", world.liquid_positions("cup_1"))
    assert inside.sum() <= 4, f"{inside.sum()} of 20 spheres still in the cup"  # at least 80 % poured
    assert predicates.held(world, "cup_1")  # poured without dropping the cup


@pytest.mark.slow
def test_pour_onto_a_fruit_on_a_plate_is_judged_poured() -> None:
    world = build_world("S4", 3)
    robot = MujocoPanda(world)
    plate = world.object_pose("plate_1")[0]
    faults.move_object(world, "fruit_1", (plate[0], plate[1], 0.035))
    hold(robot, READY_Q, 0.5)
    assert predicates.on_plate(world, "fruit_1", "plate_1")
    q, up, psi = pick_up(robot, world, "cup_1", lift=0.12, below_top=0.02)
    R = down_rotation(psi)
    above = np.array([plate[0], plate[1], 0.26])
    move_through(robot, world, [(np.array([up[0], up[1], 0.26]), R), (above, R)], 1.5)
    q = tilt(robot, world, psi, above, -135.0)
    hold(robot, q, 1.0)
    q = tilt(robot, world, psi, above, -0.01, seconds=1.5, steps=3)
    hold(robot, q, 1.5)
    result = predicates.pour_result(world, "cup_1", "fruit_1")
    assert result.fraction_left >= 0.8
    assert predicates.poured(world, "cup_1", "fruit_1")
    assert not predicates.poured(world, "cup_1", "plate_2")


def test_opening_the_fingers_drops_the_cup_back_on_the_table() -> None:
    world = build_world("S3", 2)
    robot = MujocoPanda(world)
    q, _, _ = pick_up(robot, world, "cup_2", lift=0.02, below_top=0.03)
    robot.command_gripper(GripperCommand(width=0.08))
    hold(robot, q, 1.0)
    assert not predicates.held(world, "cup_2")
    assert predicates.touching(world, "cup_2", "table")
    assert world.object_pose("cup_2")[0][2] == pytest.approx(world.rest_positions["cup_2"][2], abs=0.002)
