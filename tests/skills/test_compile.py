"""Skills compile primitives into segments that keep the primitive table's promises (no simulation needed)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.scene_io import load_scene
from famhri_rt.dsl.state import clearance_tcp_z, initial_state, tallest_top
from famhri_rt.effects import intended_effects
from famhri_rt.skills.advance import advance
from famhri_rt.skills.compile import compile_step
from famhri_rt.skills.config import SkillConfig
from famhri_rt.skills.hand_profile import hand_drop
from famhri_rt.skills.pour_aim import landing_offset
from famhri_rt.kinematics.so3 import log3
from famhri_rt.skills.compile import SPLIT_TURN
from famhri_rt.skills.hand_yaw import WRIST_SLACK
from famhri_rt.skills.segment import R_DOWN, rot_z, yaw_of

ROOT = Path(__file__).resolve().parents[2]
SCENE = load_scene(ROOT / "examples" / "scene.json")
CFG = SkillConfig()


def _compile(steps: list[dict], scene=SCENE) -> list[list]:  # type: ignore[type-arg]
    plan = analyse(json.dumps({"steps": steps}), scene).plan
    assert plan is not None
    state, pos, rot, out = initial_state(scene), np.array(scene.start_tcp), R_DOWN, []
    for i in range(len(plan.steps)):
        segs = compile_step(plan, i, state, scene, pos, rot, CFG)
        out.append(segs)
        for s in segs:
            if s.kind == "move":
                pos, rot = s.position, s.rotation
        state = advance(plan, i, state, scene, segs, CFG.geometry)
    return out


def _put(obj: str, target: object) -> list[dict]:  # type: ignore[type-arg]
    return [{"action": "pick", "target": obj}, {"action": "close_gripper"}, {"action": "put", "target": target}, {"action": "open_gripper"}]


def test_pick_travels_at_clearance_and_descends_to_the_grasp_pose() -> None:
    segs = _compile([{"action": "open_gripper"}, {"action": "pick", "target": "fruit_1"}])[1]
    approach = next(s for s in segs if s.name == "approach")
    descend = next(s for s in segs if s.name == "descend")
    fruit = SCENE.object("fruit_1")
    assert approach.position[2] == pytest.approx(clearance_tcp_z(initial_state(SCENE), SCENE, CFG.geometry, None))
    assert approach.position[2] - CFG.finger_below_tcp >= tallest_top(initial_state(SCENE), SCENE) + CFG.margin - 1e-9
    assert np.allclose(descend.position, fruit.position)
    assert "fruit_1" in descend.approach and descend.transit


def test_close_after_pick_grasps_then_lifts_the_object_clear_of_everything() -> None:
    segs = _compile([{"action": "open_gripper"}, {"action": "pick", "target": "cup_1"}, {"action": "close_gripper"}])[2]
    assert [s.name for s in segs] == ["grasp", "lift"]
    cup = SCENE.object("cup_1")
    grasp_z = cup.top_z - CFG.grasp_below_top  # cups are held near the rim
    lift = segs[1]
    bottom = lift.position[2] - (grasp_z - cup.bottom_z)
    others = max(o.top_z for o in SCENE.objects if o.id != "cup_1")
    assert bottom >= others + CFG.margin - 1e-9
    assert lift.holding == "cup_1"


def test_put_lowers_the_object_onto_its_support_and_release_retreats() -> None:
    segs = _compile([{"action": "open_gripper"}, *_put("fruit_1", "plate_2")])
    place = next(s for s in segs[3] if s.name == "place")
    plate, fruit = SCENE.object("plate_2"), SCENE.object("fruit_1")
    assert place.position[2] == pytest.approx(plate.top_z + fruit.size[2] / 2 + CFG.place_gap)
    assert plate.footprint_contains(place.position[0], place.position[1])
    assert [s.name for s in segs[4]] == ["release", "retreat"]


def test_two_objects_on_one_plate_are_placed_side_by_side() -> None:
    segs = _compile([{"action": "open_gripper"}, *_put("fruit_1", "plate_1"), *_put("fruit_2", "plate_1")])
    p1 = next(s for s in segs[3] if s.name == "place").position
    p2 = next(s for s in segs[7] if s.name == "place").position
    plate, fruit = SCENE.object("plate_1"), SCENE.object("fruit_1")
    assert np.hypot(*(p1[:2] - p2[:2])) >= fruit.size[0]  # the two fruits do not overlap
    assert plate.footprint_contains(p1[0], p1[1], margin=fruit.size[0] / 2) and plate.footprint_contains(p2[0], p2[1], margin=fruit.size[0] / 2)


def test_pour_tilts_about_the_radial_axis_and_aims_the_stream_at_the_target() -> None:
    steps = [{"action": "open_gripper"}, {"action": "pick", "target": "cup_1"}, {"action": "close_gripper"}, {"action": "pour", "target": "plate_1"}]
    segs = _compile(steps)[3]
    names = [s.name for s in segs]
    assert names[-5:] == ["tilt", "pour-tilt", "pour", "tilt-back", "hover"]
    tilt, full, back = (segs[names.index(n)] for n in ("tilt", "pour-tilt", "tilt-back"))
    rel = full.rotation @ back.rotation.T
    angle = np.degrees(np.arccos((np.trace(rel) - 1) / 2))
    assert angle == pytest.approx(np.degrees(CFG.pour_tilt), abs=1e-6)
    axis = np.array([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]])
    axis /= np.linalg.norm(axis)
    plate = SCENE.object("plate_1")
    radial = np.array([plate.position[0], plate.position[1], 0.0]) / np.hypot(*plate.position[:2])
    assert axis == pytest.approx(radial, abs=1e-6)
    assert full.turn_speed == CFG.pour_turn_speed and tilt.turn_speed is None
    assert np.allclose(tilt.position, full.position) and np.allclose(full.position, back.position)
    cup = SCENE.object("cup_1")
    land = full.position[:2] + landing_offset(full.rotation, CFG.grasp_below_top, cup.size[0] / 2, CFG.pour_throw)
    assert land == pytest.approx(np.asarray(plate.position[:2]), abs=1e-9)
    assert full.position[2] >= plate.top_z + CFG.pour_lift
    assert full.position[2] - hand_drop(full.rotation) >= SCENE.table_height + CFG.pour_table_clearance - 1e-9


def _tilt_axis(segs: list) -> np.ndarray:  # type: ignore[type-arg]
    names = [s.name for s in segs]
    full, back = segs[names.index("pour-tilt")], segs[names.index("tilt-back")]
    rel = full.rotation @ back.rotation.T
    axis = np.array([rel[2, 1] - rel[1, 2], rel[0, 2] - rel[2, 0], rel[1, 0] - rel[0, 1]])
    return axis / np.linalg.norm(axis)


def test_a_pour_tilts_the_other_way_when_a_neighbour_stands_in_the_swinging_wrists_way() -> None:
    """S4 seed 1: fruit_2 put on plate_2, then a pour from cup_1. Tilted right-handed, the wrist would pass
    7 mm from cup_2 (the executor stopped it there, FLT520); the other side leaves it over 6 cm clear."""
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.world import build_world
    from famhri_rt.skills.pour_side import TIGHT_CLEARANCE_M, hand_clearance

    scene = SimChannels(build_world("S4", 1)).latest()
    steps = [{"action": "open_gripper"}, {"action": "pick", "target": "fruit_2"}, {"action": "close_gripper"},
             {"action": "put", "target": "plate_2"}, {"action": "open_gripper"}, {"action": "pick", "target": "cup_1"},
             {"action": "close_gripper"}, {"action": "pour", "target": "fruit_2"}]
    pour = _compile(steps, scene)[7]
    plate = scene.object("plate_2")  # where fruit_2 is at the pour
    radial = np.array([plate.position[0], plate.position[1], 0.0]) / np.hypot(*plate.position[:2])
    full = next(s for s in pour if s.name == "pour-tilt")
    assert _tilt_axis(pour) == pytest.approx(-radial, abs=0.02)
    state = initial_state(scene)
    assert hand_clearance(full.position, full.rotation, state, scene, ("cup_1", "fruit_2", "plate_2")) > TIGHT_CLEARANCE_M


def test_swap_uses_a_free_spot_and_exchanges_the_places() -> None:
    segs = _compile([{"action": "open_gripper"}, {"action": "swap", "a": "fruit_1", "b": "fruit_2"}])[1]
    places = [s.position for s in segs if s.name == "place"]
    a, b = SCENE.object("fruit_1").position, SCENE.object("fruit_2").position
    assert len(places) == 3
    spot = places[0]
    for o in SCENE.objects:
        assert np.hypot(spot[0] - o.position[0], spot[1] - o.position[1]) > max(o.size[:2]) / 2 + 0.0275
    assert np.allclose(places[1][:2], a[:2]) and np.allclose(places[2][:2], b[:2])


def test_move_and_rotate_are_relative_to_where_the_tcp_is() -> None:
    segs = _compile([{"action": "move", "offset": {"up": 0.05, "right": 0.1, "forward": -0.02}}, {"action": "rotate", "degrees": 90}])
    start = np.array(SCENE.start_tcp)
    assert np.allclose(segs[0][0].position, start + np.array([-0.02, -0.1, 0.05]))
    assert np.allclose(segs[1][0].position, segs[0][0].position)
    assert np.degrees(yaw_of(segs[1][0].rotation) - yaw_of(segs[0][0].rotation)) == pytest.approx(90.0)


def test_effects_of_a_plan_follow_its_last_puts() -> None:
    steps = [{"action": "open_gripper"}, *_put("fruit_1", "plate_1"), *_put("fruit_1", "plate_2"),
             {"action": "pick", "target": "cup_1"}, {"action": "close_gripper"}, {"action": "pour", "target": "fruit_1"}]
    plan = analyse(json.dumps({"steps": steps}), SCENE).plan
    got = [e.describe() for e in intended_effects(plan, SCENE)]
    assert got == ["fruit_1 on plate_2", "cup_1 poured onto fruit_1", "cup_1 held and lifted"]


@pytest.mark.parametrize("start_yaw", np.deg2rad(np.arange(-180.0, 180.0, 30.0)))
def test_approach_turns_the_way_that_keeps_the_wrist_in_range(start_yaw: float) -> None:
    plan = analyse(json.dumps({"steps": [{"action": "pick", "target": "fruit_1"}]}), SCENE).plan
    assert plan is not None
    start = np.array([0.55, -0.25, 0.2])
    rot = rot_z(start_yaw) @ R_DOWN
    segs = compile_step(plan, 0, initial_state(SCENE), SCENE, start, rot, CFG)
    fruit = SCENE.object("fruit_1")
    total, prev = 0.0, rot
    for s in segs:  # each segment turns the short way (what the reference does): sum the signed turns
        w = log3(s.rotation @ prev.T)
        assert np.linalg.norm(w) < np.pi - 0.1  # unambiguous
        total += float(w[2])
        prev = s.rotation
    a0, a1 = np.arctan2(start[1], start[0]), np.arctan2(fruit.position[1], fruit.position[0])
    o0 = (start_yaw - a0 + np.pi) % (2 * np.pi) - np.pi
    assert abs(o0 + total - (a1 - a0)) <= np.pi / 2 + WRIST_SLACK + 1e-6
    assert ("turn" in [s.name for s in segs]) == (abs(total) > SPLIT_TURN)
