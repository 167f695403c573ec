"""Scoring of labelled commands (famhri_rt.agents.evaluation) with hand-written analyses and plans; no model needed."""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path
from typing import Any

import pytest

from famhri_rt.agents.contracts import CommandAnalysis, TargetMention
from famhri_rt.agents.evaluation import (LabelError, LabelledCommand, load_set, referred_of, score_effects,
                                         score_targets)
from famhri_rt.agents.text_words import words_from_text
from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.targets import TableTarget

SETS = Path(__file__).resolve().parents[2] / "benchmarks" / "agents"


@lru_cache(None)
def scene_of(scenario: str, seed: int) -> Scene:
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.world import build_world

    return SimChannels(build_world(scenario, seed)).latest()


def make_label(text: str, targets: list[dict[str, Any]], effects: list[dict[str, Any]], scenario: str = "S3",
               seed: int = 1, style: str = "rule") -> LabelledCommand:
    words = [w.model_dump() for w in words_from_text(text)]
    return LabelledCommand.model_validate({"text": text, "words": words, "style": style, "scenario": scenario, "seed": seed,
                                           "targets": targets, "effects": effects})


def mention(label: LabelledCommand, index: int, category: str, kind: str = "object", same_as: int | None = None,
            noun: str | None = None) -> TargetMention:
    w = label.words[index]
    return TargetMention(word=w.word, index=index, start=w.start, end=w.end, noun=noun, category=category, kind=kind,  # type: ignore[arg-type]
                         same_as=same_as)


def tgt(span: tuple[int, int], category: str, obj: Any = None, kind: str = "object", same_as: int | None = None) -> dict[str, Any]:
    return {"words": list(span), "category": category, "kind": kind, "same_as": same_as, "object": obj}


O = {"action": "open_gripper"}
C = {"action": "close_gripper"}


def plan(*steps: dict[str, Any]) -> dict[str, Any]:
    return {"steps": list(steps)}


def pixel_of(scene: Scene, object_id: str) -> dict[str, list[float]]:
    o = scene.object(object_id)
    assert o is not None and o.image_box is not None
    x0, y0, x1, y1 = o.image_box
    return {"pixel": [(x0 + x1) / 2, (y0 + y1) / 2]}


# ---------------------------------------------------------------- targets

LIFT = make_label("grab the glass and lift it up ten centimetres, then turn it ninety degrees.",
                  [tgt((1, 2), "cup", "cup_2"), tgt((5, 5), "cup", same_as=0), tgt((11, 11), "cup", same_as=0)],
                  [{"kind": "held", "objects": [0]}, {"kind": "moved", "objects": [0], "offset": {"up": 0.10, "right": 0, "forward": 0}},
                   {"kind": "turned", "objects": [0], "degrees": 90}], scenario="S2", seed=9)


def lift_analysis(**change: Any) -> CommandAnalysis:
    ts = [mention(LIFT, 2, "cup", noun="glass"), mention(LIFT, 5, "cup", same_as=0), mention(LIFT, 11, "cup", same_as=0)]
    k = change.pop("at", None)
    if k is not None:
        ts[k] = ts[k].model_copy(update=change)
    return CommandAnalysis(targets=ts)


def test_the_right_analysis_scores() -> None:
    assert score_targets(LIFT, lift_analysis()) == (True, "")


def test_any_index_inside_the_span_scores() -> None:
    ok, _ = score_targets(LIFT, lift_analysis(at=0, index=1, word="the"))
    assert ok


@pytest.mark.parametrize(("change", "says"), [
    ({"at": 0, "category": "fruit"}, "category"),
    ({"at": 0, "category": "stuff"}, "category"),
    ({"at": 0, "index": 3, "word": "and"}, "outside the span"),
    ({"at": 1, "index": 4, "word": "lift"}, "outside the span"),
    ({"at": 2, "same_as": None}, "same_as"),
    ({"at": 0, "kind": "position"}, "kind"),
])
def test_a_wrong_entry_fails(change: dict[str, Any], says: str) -> None:
    ok, why = score_targets(LIFT, lift_analysis(**change))
    assert not ok and says in why


def test_a_wrong_same_as_fails() -> None:
    label = make_label("put this on that then pour this on it",
                       [tgt((1, 1), "stuff", "fruit_1"), tgt((3, 3), "stuff", "plate_1"), tgt((6, 6), "stuff", "cup_1"),
                        tgt((8, 8), "stuff", same_as=0)],
                       [{"kind": "on", "objects": [0, 1]}, {"kind": "poured", "objects": [2, 3]}, {"kind": "held", "objects": [2]}],
                       scenario="S4")
    right = [mention(label, 1, "stuff"), mention(label, 3, "stuff"), mention(label, 6, "stuff"), mention(label, 8, "stuff", same_as=0)]
    assert score_targets(label, CommandAnalysis(targets=right))[0]
    wrong = right[:3] + [mention(label, 8, "stuff", same_as=1)]
    ok, why = score_targets(label, CommandAnalysis(targets=wrong))
    assert not ok and "same_as 1, labelled 0" in why


def test_a_missing_or_extra_entry_fails() -> None:
    ok, why = score_targets(LIFT, CommandAnalysis(targets=lift_analysis().targets[:2]))
    assert not ok and "2 targets, labelled 3" in why
    assert score_targets(LIFT, None) == (False, "no analysis")


def test_plural_entries_share_the_span() -> None:
    label = make_label("put these two on that plate",
                       [tgt((1, 2), "stuff", "fruit_1"), tgt((1, 2), "stuff", "fruit_2"), tgt((4, 5), "plate", "plate_2")],
                       [{"kind": "on", "objects": [0, 2]}, {"kind": "on", "objects": [1, 2]}], seed=3)
    got = CommandAnalysis(targets=[mention(label, 1, "stuff"), mention(label, 1, "stuff"), mention(label, 5, "plate", noun="plate")])
    assert score_targets(label, got) == (True, "")


# ---------------------------------------------------------------- referred

def test_referred_skips_repeats_and_keeps_table_points() -> None:
    assert referred_of(LIFT) == ["cup_2"]
    label = make_label("put this there", [tgt((1, 1), "stuff", "fruit_1"), tgt((2, 2), "table", {"table": [0.5, 0.1]}, kind="position")],
                       [{"kind": "at", "objects": [0, 1]}])
    assert referred_of(label) == ["fruit_1", TableTarget(table=(0.5, 0.1))]


# ---------------------------------------------------------------- effects

def lift_plan(up: float = 0.10, degrees: float = 90, right: float = 0.0) -> dict[str, Any]:
    return plan(O, {"action": "pick", "target": "cup_2"}, C, {"action": "move", "offset": {"up": up, "right": right, "forward": 0.0}},
                {"action": "rotate", "degrees": degrees})


def test_the_right_lift_and_turn_plan_scores() -> None:
    assert score_effects(LIFT, lift_plan(), scene_of("S2", 9)) == (True, "")
    assert score_effects(LIFT, lift_plan(up=0.103, degrees=90.8), scene_of("S2", 9))[0]  # within 5 mm and 1 degree


def test_five_centimetres_instead_of_ten_fails() -> None:
    ok, why = score_effects(LIFT, lift_plan(up=0.05), scene_of("S2", 9))
    assert not ok and "moved" in why


def test_a_sideways_move_fails() -> None:
    assert not score_effects(LIFT, lift_plan(right=0.01), scene_of("S2", 9))[0]


@pytest.mark.parametrize("degrees", [45, -90, 92])
def test_a_wrong_angle_fails(degrees: float) -> None:
    ok, why = score_effects(LIFT, lift_plan(degrees=degrees), scene_of("S2", 9))
    assert not ok and "turned" in why


def test_a_plan_without_the_rotation_fails() -> None:
    p = lift_plan()
    p["steps"] = p["steps"][:-1]
    ok, why = score_effects(LIFT, p, scene_of("S2", 9))
    assert not ok and "missing" in why
    assert score_effects(LIFT, None, scene_of("S2", 9)) == (False, "no plan")


POUR = make_label("put the peach on the plate, then pour some milk from the mug onto it.",
                  [tgt((1, 2), "fruit", "fruit_2"), tgt((4, 5), "plate", "plate_1"), tgt((11, 12), "cup", "cup_1"),
                   tgt((14, 14), "fruit", same_as=0)],
                  [{"kind": "on", "objects": [0, 1]}, {"kind": "poured", "objects": [2, 3]}, {"kind": "held", "objects": [2]}],
                  scenario="S4", seed=5)


def test_a_pixel_plan_is_bound_before_scoring() -> None:
    scene = scene_of("S4", 5)
    p = plan(O, {"action": "pick", "target": pixel_of(scene, "fruit_2")}, C, {"action": "put", "target": pixel_of(scene, "plate_1")}, O,
             {"action": "pick", "target": "cup_1"}, C, {"action": "pour", "target": pixel_of(scene, "fruit_2")})
    assert score_effects(POUR, p, scene) == (True, "")


def test_the_wrong_plate_or_pour_target_fails() -> None:
    scene = scene_of("S4", 5)
    wrong_plate = plan(O, {"action": "pick", "target": "fruit_2"}, C, {"action": "put", "target": "plate_2"}, O,
                       {"action": "pick", "target": "cup_1"}, C, {"action": "pour", "target": "fruit_2"})
    ok, why = score_effects(POUR, wrong_plate, scene)
    assert not ok and "fruit_2 on plate_2" in why
    onto_plate = plan(O, {"action": "pick", "target": "fruit_2"}, C, {"action": "put", "target": "plate_1"}, O,
                      {"action": "pick", "target": "cup_1"}, C, {"action": "pour", "target": "plate_1"})
    assert not score_effects(POUR, onto_plate, scene)[0]


def test_a_table_point_scores_within_a_centimetre() -> None:
    scene = scene_of("S3", 6)
    label = make_label("set this apple down over there.",
                       [tgt((1, 2), "fruit", "fruit_1"), tgt((4, 5), "table", {"table": [0.571, -0.402]}, kind="position")],
                       [{"kind": "at", "objects": [0, 1]}], seed=6)

    def put_at(x: float, y: float) -> dict[str, Any]:
        return plan(O, {"action": "pick", "target": "fruit_1"}, C, {"action": "put", "target": {"table": [x, y]}}, O)

    assert score_effects(label, put_at(0.571, -0.402), scene)[0]
    assert score_effects(label, put_at(0.578, -0.398), scene)[0]
    assert not score_effects(label, put_at(0.591, -0.402), scene)[0]


def test_swapped_is_an_unordered_pair_and_tcp_at_compares_objects() -> None:
    scene = scene_of("S3", 2)
    label = make_label("the fruits are in the wrong places", [tgt((0, 1), "fruit", "fruit_1"), tgt((0, 1), "fruit", "fruit_2")],
                       [{"kind": "swapped", "objects": [0, 1]}], seed=2, style="fuzzy")
    assert score_effects(label, plan(O, {"action": "swap", "a": "fruit_2", "b": "fruit_1"}), scene)[0]
    show = make_label("show me the mug", [tgt((2, 3), "cup", "cup_1")], [{"kind": "tcp_at", "objects": [0]}], seed=2, style="fuzzy")
    assert score_effects(show, plan({"action": "move_to", "target": pixel_of(scene, "cup_1")}), scene)[0]
    assert not score_effects(show, plan({"action": "move_to", "target": "cup_2"}), scene)[0]
    assert not score_effects(show, plan(O, {"action": "pick", "target": "cup_1"}, C), scene)[0]


def test_an_extra_effect_fails() -> None:
    scene = scene_of("S3", 1)
    label = make_label("pick up the mango", [tgt((2, 3), "fruit", "fruit_1")], [{"kind": "held", "objects": [0]}])
    assert score_effects(label, plan(O, {"action": "pick", "target": "fruit_1"}, C), scene)[0]
    ok, why = score_effects(label, plan(O, {"action": "pick", "target": "fruit_1"}, C, {"action": "rotate", "degrees": 10}), scene)
    assert not ok and "unexpected" in why


# ---------------------------------------------------------------- labels and files

@pytest.mark.parametrize(("targets", "effects", "says"), [
    ([tgt((1, 9), "fruit", "fruit_1")], [], "past the last word"),
    ([tgt((1, 1), "fruit", "fruit_1"), tgt((3, 3), "fruit", same_as=1)], [], "same_as"),
    ([tgt((1, 1), "fruit")], [], "needs its object"),
    ([tgt((1, 1), "table", "fruit_1", kind="position")], [], "position"),
    ([tgt((1, 1), "fruit", "fruit_1")], [{"kind": "on", "objects": [0]}], "takes 2"),
    ([tgt((1, 1), "fruit", "fruit_1")], [{"kind": "moved", "objects": [0]}], "offset"),
    ([tgt((1, 1), "fruit", "fruit_1")], [{"kind": "held", "objects": [3]}], "names target 3"),
])
def test_a_malformed_label_is_refused(targets: list[dict[str, Any]], effects: list[dict[str, Any]], says: str) -> None:
    with pytest.raises(ValueError, match=says):
        make_label("put this on that", targets, effects)


def test_load_set_names_the_file_and_line(tmp_path: Path) -> None:
    good = LIFT.model_dump(mode="json")
    bad = dict(good, targets=[dict(good["targets"][0], same_as=2)] + good["targets"][1:])
    path = tmp_path / "set.jsonl"
    path.write_text(json.dumps(good) + "\n\n" + json.dumps(bad) + "\n")
    with pytest.raises(LabelError, match=rf"set.jsonl:3: "):
        load_set(path)
    path.write_text(json.dumps(good) + "\n{not json\n")
    with pytest.raises(LabelError, match=r"set.jsonl:2: not JSON"):
        load_set(path)
    path.write_text(json.dumps(good) + "\n")
    assert load_set(path) == [LIFT]


def test_the_shipped_sets_load() -> None:
    frozen, project = load_set(SETS / "frozen.jsonl"), load_set(SETS / "commands.jsonl")
    assert len(frozen) == 20 and len(project) >= 40
    for labels in (frozen, project):
        fuzzy = sum(label.style == "fuzzy" for label in labels) / len(labels)
        assert 0.25 <= fuzzy <= 0.40
