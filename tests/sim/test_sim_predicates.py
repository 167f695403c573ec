"""Success predicates on real physics: true when the thing happened, false just beside it."""

from __future__ import annotations

import numpy as np
import pytest
from sim_scripted import hold

from famhri_rt.dsl.scene import READY_TCP
from famhri_rt.robot import READY_Q
from famhri_rt.sim import faults, predicates
from famhri_rt.sim.backend import MujocoPanda
from famhri_rt.sim.world import World, build_world


@pytest.fixture()
def s3() -> tuple[World, MujocoPanda]:
    world = build_world("S3", 8)
    return world, MujocoPanda(world)


def _settle(robot: MujocoPanda, seconds: float = 1.0) -> None:
    hold(robot, READY_Q, seconds)


def test_two_fruits_rest_on_one_plate(s3: tuple[World, MujocoPanda]) -> None:
    world, robot = s3
    c = world.object_pose("plate_2")[0]
    assert not predicates.on_plate(world, "fruit_1", "plate_2")
    faults.move_object(world, "fruit_1", (c[0] + 0.035, c[1], 0.035))
    faults.move_object(world, "fruit_2", (c[0] - 0.035, c[1] + 0.01, 0.035))
    _settle(robot)
    assert predicates.on_plate(world, "fruit_1", "plate_2")
    assert predicates.on_plate(world, "fruit_2", "plate_2")
    assert not predicates.on_plate(world, "fruit_1", "plate_1")
    assert predicates.support_of(world, "fruit_2") == "plate_2"


def test_object_beside_the_plate_is_not_on_it(s3: tuple[World, MujocoPanda]) -> None:
    world, robot = s3
    c = world.object_pose("plate_1")[0]
    faults.move_object(world, "fruit_1", (c[0], c[1] + 0.105 + 0.035, 0.03))  # just outside the rim
    _settle(robot)
    assert not predicates.on_plate(world, "fruit_1", "plate_1")
    assert predicates.touching(world, "fruit_1", "table")


def test_put_at_a_table_position_within_2_cm(s3: tuple[World, MujocoPanda]) -> None:
    world, robot = s3
    faults.move_object(world, "cup_2", (0.45, 0.0, 0.05))
    faults.move_object(world, "fruit_2", (0.45, 0.40, 0.03))
    _settle(robot)
    assert predicates.at_table_position(world, "cup_2", (0.46, 0.01))
    assert not predicates.at_table_position(world, "cup_2", (0.475, 0.0))
    assert predicates.at_rest(world, "cup_2")


def test_swapped_means_each_on_the_others_place(s3: tuple[World, MujocoPanda]) -> None:
    world, robot = s3
    pa, pb = world.rest_positions["cup_1"].copy(), world.rest_positions["fruit_1"].copy()
    assert not predicates.swapped(world, "cup_1", "fruit_1")
    faults.move_object(world, "cup_1", (0.3, 0.0, 0.2))  # out of the way first
    faults.move_object(world, "fruit_1", (pa[0] + 0.01, pa[1], pb[2] + 0.002))
    faults.move_object(world, "cup_1", (pb[0], pb[1] - 0.01, pa[2] + 0.002))
    _settle(robot)
    assert predicates.swapped(world, "cup_1", "fruit_1", pa, pb)
    assert not predicates.swapped(world, "cup_1", "fruit_1", pa + [0.05, 0, 0], pb)


def test_end_effector_at_a_position_within_1_cm(s3: tuple[World, MujocoPanda]) -> None:
    world, _ = s3
    assert predicates.tcp_at(world, READY_TCP)
    assert predicates.tcp_at(world, (READY_TCP[0] + 0.008, READY_TCP[1], READY_TCP[2]))
    assert not predicates.tcp_at(world, (READY_TCP[0], READY_TCP[1] + 0.012, READY_TCP[2]))


def test_pour_counts_spheres_that_left_and_rest_on_the_target_support(s3: tuple[World, MujocoPanda]) -> None:
    world, robot = s3
    plate = world.object_pose("plate_1")[0]
    faults.move_object(world, "fruit_1", (plate[0], plate[1], 0.035))
    m, d = world.model, world.data
    spheres = world.liquid_home["cup_1"]
    rng = np.random.default_rng(0)
    for k, b in enumerate(spheres[:15]):  # 15 of 20 onto the plate around the fruit, 5 stay in the cup
        a = m.jnt_qposadr[m.body_jntadr[b]]
        ang = 2 * np.pi * k / 15
        d.qpos[a:a + 3] = [plate[0] + 0.055 * np.cos(ang), plate[1] + 0.055 * np.sin(ang), 0.02 + 0.001 * k]
        d.qpos[a + 3:a + 7] = [1, 0, 0, 0]
        d.qvel[m.jnt_dofadr[m.body_jntadr[b]]:][:6] = rng.normal(0, 1e-3, 6)
    _settle(robot, 1.5)
    r = predicates.pour_result(world, "cup_1", "fruit_1")
    assert (r.total, r.left) == (20, 15)
    assert r.on_target >= 14
    assert predicates.poured(world, "cup_1", "fruit_1")
    assert not predicates.poured(world, "cup_1", "fruit_2")  # fruit_2 stands on the table elsewhere
    assert predicates.pour_result(world, "cup_1", "plate_1").on_target == r.on_target
    far = predicates.pour_result(world, "cup_1", (0.3, -0.4))
    assert far.on_target == 0
