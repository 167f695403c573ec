"""The paper's commands through both embedded agents: the appendix plans' effects, and the 21 rows of its table.

For the 8 commands of :mod:`famhri_rt.appendix`, the agents' plan for the spoken
command must intend exactly what the hand-written plan intends, in the
simulated scene of that command (seed 1). For the 21 rows of the paper's
per-command table (8 by name, 8 with "this"/"that", 5 fuzzy) the analysis and
the effects of the verified plan are checked on ``examples/scene.json``.
"""

from __future__ import annotations

import json
from functools import lru_cache

import pytest

from famhri_rt.agents import PlanRequest, request_of
from famhri_rt.agents.evaluation import compare_effects
from famhri_rt.agents.text_words import words_from_text
from famhri_rt.appendix import COMMANDS
from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.bind import bind_pixels
from famhri_rt.dsl.scene_io import load_scene
from famhri_rt.effects import intended_effects

SPOKEN = {
    "pick": ("pick up the mango", ["fruit_1"]),
    "put_on_plate": ("put the mango on the plate", ["fruit_1", "plate_1"]),
    "put_then_pour": ("put the mango on the plate then pour something from the cup on it", ["fruit_1", "plate_1", "cup_1"]),
    "put_this_there": ("put this there", ["fruit_1", "THERE"]),
    "two_on_one_plate": ("put the mango and the apple on the plate", ["fruit_1", "fruit_2", "plate_1"]),
    "one_on_each_plate": ("put the mango on this plate then the apple on the other plate",
                          ["fruit_1", "plate_1", "fruit_2", "plate_2"]),
    "lift_and_turn": ("grab the cup and lift up for ten centimetres then turn it for ninety degrees", ["cup_1"]),
    "swap": ("swap the two fruits", ["fruit_1", "fruit_2"]),
}


@lru_cache(maxsize=None)
def sim_scene(scenario: str):
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.world import build_world

    return SimChannels(build_world(scenario, 1)).latest()


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_spoken_appendix_command_intends_what_the_hand_written_plan_does(command, analyse, planner):
    scenario, build = COMMANDS[command]
    scene = sim_scene(scenario)
    reference = bind_pixels(analyse_plan(json.dumps(build(scene)), scene), scene)
    text, referred = SPOKEN[command]
    if "THERE" in referred:  # the free table spot the hand-written plan puts it on
        referred[referred.index("THERE")] = {"table": list(reference.steps[3].target.table)}
    a = analyse(text)
    out = planner.plan(PlanRequest(text=text, analysis=a, referred=referred, scene=scene))
    assert out.verified, out.diagnostics
    ok, why = compare_effects(intended_effects(reference, scene), intended_effects(out.typed, scene))
    assert ok, why


def analyse_plan(text, scene):
    result = analyse(text, scene)
    assert result.ok, result.diagnostics
    return result.plan


# (text, categories of the distinct targets in order, what they are in examples/scene.json, effect kinds of the plan)
ROWS = [
    ("pick up the dragon fruit", ["fruit"], ["fruit_1"], ["held"]),
    ("put the mango on the plate", ["fruit", "plate"], ["fruit_1", "plate_1"], ["on"]),
    ("put the mango on the plate then pour something from the cup on it", ["fruit", "plate", "cup"], ["fruit_1", "plate_1", "cup_1"], ["on", "poured", "held"]),
    ("put this mango there", ["fruit", "table"], ["fruit_1", {"table": [0.45, -0.05]}], ["at"]),
    ("put the mango and the apple on the plate", ["fruit", "fruit", "plate"], ["fruit_1", "fruit_2", "plate_1"], ["on", "on"]),
    ("put the mango on the plate then put the apple on the other plate", ["fruit", "plate", "fruit", "plate"], ["fruit_1", "plate_1", "fruit_2", "plate_2"], ["on", "on"]),
    ("grab the mug and lift up for 10 cm then turn it for 45 degrees", ["cup"], ["cup_1"], ["held", "moved", "turned"]),
    ("swap the mango and the apple", ["fruit", "fruit"], ["fruit_1", "fruit_2"], ["swapped"]),
    ("pick up this", ["stuff"], ["cup_1"], ["held"]),
    ("put this on that", ["stuff", "stuff"], ["fruit_1", "plate_1"], ["on"]),
    ("put this on that then pour something from this on it", ["stuff", "stuff", "stuff"], ["fruit_1", "plate_1", "cup_1"], ["on", "poured", "held"]),
    ("put this there", ["stuff", "table"], ["fruit_1", {"table": [0.45, -0.05]}], ["at"]),
    ("put this and this on that", ["stuff", "stuff", "stuff"], ["fruit_1", "fruit_2", "plate_1"], ["on", "on"]),
    ("put this on this then put this on that", ["stuff", "stuff", "stuff", "stuff"], ["fruit_1", "plate_1", "fruit_2", "plate_2"], ["on", "on"]),
    ("grab this and lift it up for five centimetres then turn it for thirty degrees", ["stuff"], ["cup_1"], ["held", "moved", "turned"]),
    ("swap this and that", ["stuff", "stuff"], ["fruit_1", "fruit_2"], ["swapped"]),
    ("show me the cup", ["cup"], ["cup_1"], ["tcp_at"]),
    ("show me that", ["stuff"], ["cup_1"], ["tcp_at"]),
    ("I want to eat this with the plate", ["stuff", "plate"], ["fruit_1", "plate_1"], ["on"]),
    ("I'm hungry, I want some fruit, I think this is better, I want to eat with the plate", ["fruit", "plate"], ["fruit_1", "plate_1"], ["on"]),
    ("I want to eat this using the plate, some cream from the cup on it would be better", ["stuff", "plate", "cup"], ["fruit_1", "plate_1", "cup_1"], ["on", "poured", "held"]),
]

_SCENE = load_scene("examples/scene.json")


@pytest.mark.parametrize("text,categories,referred,kinds", ROWS, ids=[r[0][:40] for r in ROWS])
def test_paper_table_rows(text, categories, referred, kinds, analyse, planner):
    a = analyse(text)
    assert [a.targets[i].category for i in a.distinct()] == categories
    out = planner.plan(PlanRequest(text=text, analysis=a, referred=referred, scene=_SCENE))
    assert out.verified and out.attempts == 1, out.diagnostics
    assert sorted(e.kind for e in intended_effects(out.typed, _SCENE)) == sorted(kinds)


@pytest.mark.parametrize("spoken,offset,degrees", [
    ("grab the cup and lift it up ten centimetres then turn it ninety degrees", (0.10, 0.0, 0.0), 90.0),
    ("grab the cup and lift it up 5 cm then turn it 30 degrees", (0.05, 0.0, 0.0), 30.0),
    ("take the cup, raise it by twenty millimetres and rotate it forty-five degrees clockwise", (0.02, 0.0, 0.0), -45.0),
    ("pick up the mug, move it 7 cm to the left, then give it a quarter turn", (0.0, -0.07, 0.0), 90.0),
])
def test_distances_and_angles_in_words_and_digits(spoken, offset, degrees, analyse, planner):
    a = analyse(spoken)
    out = planner.plan(PlanRequest(text=spoken, analysis=a, referred=["cup_1"], scene=_SCENE))
    assert out.verified, out.diagnostics
    steps = out.plan["steps"]
    move = next(s for s in steps if s["action"] == "move")["offset"]
    assert (move["up"], move["right"], move["forward"]) == pytest.approx(offset)
    assert next(s for s in steps if s["action"] == "rotate")["degrees"] == pytest.approx(degrees)
