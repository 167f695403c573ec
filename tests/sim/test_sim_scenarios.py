"""Scenario layouts: feasible for every seed, reproducible, ids in robot-image order."""

from __future__ import annotations

import itertools
import math

import mujoco
import numpy as np
import pytest

from famhri_rt.sim import cameras, scenarios
from famhri_rt.sim.objects import KINDS
from famhri_rt.sim.scenarios import SCENARIOS, image_order, layout, problems
from famhri_rt.sim.table import REACH
from famhri_rt.sim.world import build_world

EXPECTED = {
    "S1": {"pawn": 9},
    "S2": {"cup": 2, "fruit": 2, "plate": 2},
    "S3": {"cup": 2, "fruit": 2, "plate": 2},
    "S4": {"cup": 2, "fruit": 2, "plate": 2},
}


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_every_scenario_builds_for_20_seeds_without_overlap(scenario: str) -> None:
    for seed in range(20):
        world = build_world(scenario, seed, settle=0.0)
        lay = world.layout
        assert problems(lay) == []
        counts = {c: len(lay.of(c)) for c in EXPECTED[scenario]}
        assert counts == EXPECTED[scenario]
        # the physics agrees: at the start no two different things interpenetrate
        mujoco.mj_forward(world.model, world.data)
        for c in world.data.contact[: world.data.ncon]:
            a, b = world.geom_thing[c.geom1], world.geom_thing[c.geom2]
            if a != b and "table" not in (a, b):
                assert c.dist > -1e-4, f"{scenario} seed {seed}: {a} overlaps {b} by {-c.dist:.4f} m"
        # footprints keep the documented gap (pawns: the grid pitch)
        for p, q in itertools.combinations(lay.placements, 2):
            d = math.dist(p.position[:2], q.position[:2])
            gap = 0.0 if p.category == q.category == "pawn" else scenarios.MIN_GAP
            assert d >= KINDS[p.category].diameter / 2 + KINDS[q.category].diameter / 2 + gap


@pytest.mark.parametrize("seed", [20_021, 987_654_321, 2**40 + 3])
def test_unseen_seeds_build_feasible_scenes(seed: int) -> None:
    for scenario in SCENARIOS:
        assert problems(layout(scenario, seed)) == []
    assert build_world("S4", seed, settle=0.0).layout.seed == seed


@pytest.mark.slow
def test_three_hundred_seeds_per_scenario_are_feasible() -> None:
    for scenario, seed in itertools.product(SCENARIOS, range(300)):
        assert problems(layout(scenario, seed)) == [], (scenario, seed)


def test_same_seed_same_layout_other_seed_other_layout() -> None:
    assert layout("S3", 4) == layout("S3", 4)
    assert layout("S3", 4) != layout("S3", 5)
    assert [p.position for p in layout("S2", 4).placements] != [p.position for p in layout("S3", 4).placements]


def test_objects_are_well_inside_reach() -> None:
    for scenario, seed in itertools.product(SCENARIOS, range(20)):
        for p in layout(scenario, seed).placements:
            assert REACH[0] <= math.hypot(p.position[0], p.position[1]) <= REACH[1]


def test_s1_pawns_stand_on_a_15_cm_grid() -> None:
    for seed in range(10):
        pts = np.array([p.position[:2] for p in layout("S1", seed).placements])
        d = np.linalg.norm(pts[:, None] - pts[None], axis=-1) + np.eye(9)
        nearest = d.min(axis=1)
        assert np.all(np.abs(nearest - 0.15) < 0.015)


def test_image_order_rule() -> None:
    # three columns: u 100-108 (gaps <= 10), then 130 (gap 22), then 131.. (gap 1, same column)
    uv = np.array([[108, 50], [100, 300], [104, 10], [130, 200], [131, 100], [300, 5]])
    assert image_order(uv) == [2, 0, 1, 4, 3, 5]
    # a gap of exactly 10 px does not split a column
    assert image_order(np.array([[10, 9], [20, 1]])) == [1, 0]
    assert image_order(np.array([[10, 9], [20.5, 1]])) == [0, 1]


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_ids_follow_the_robot_image_order(scenario: str) -> None:
    K, T = cameras.ROBOT_INTRINSICS, cameras.robot_camera_pose()
    for seed in range(5):
        lay = layout(scenario, seed)
        for category in EXPECTED[scenario]:
            group = lay.of(category)
            assert [p.id for p in group] == [f"{category}_{k}" for k in range(1, len(group) + 1)]
            uv, _ = cameras.project(K, T, np.array([p.position for p in group]))
            assert image_order(uv) == list(range(len(group)))
            assert [p.label for p in group] == [str(k) for k in range(1, len(group) + 1)]


def test_plates_have_room_for_two_fruits() -> None:
    from famhri_rt.sim.objects import FRUIT, PLATE_FLOOR_RADIUS

    assert 2 * FRUIT.diameter + 0.02 <= 2 * PLATE_FLOOR_RADIUS


def test_unknown_scenario_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown scenario"):
        layout("S9", 0)
