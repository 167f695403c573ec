"""``famhri eval``'s templates, baselines and report, without the simulation's runs (one slow test runs it).

Every template (21 paper rows, 4 scenario protocols) must give, on every seed,
one look per distinct target of the embedded command agent with a fitting
category, and effects naming real ids. The keyword and behaviour-tree baselines
must fail on the fuzzy rows' commands and work on a rule row.
"""

from __future__ import annotations

import json

import pytest

from famhri_rt.agents import CommandAgent, PlanningAgent, PlanRequest, make_backend, request_of
from famhri_rt.agents.text_words import words_from_text
from famhri_rt.effects import intended_effects
from famhri_rt.evaluation import ROWS, SCENARIOS, TEMPLATES, number_words, problems, scene_for
from famhri_rt.evaluation.ablation import FixedWindowCommandAgent, KeywordCommandAgent, TreePlanner
from famhri_rt.evaluation.report import chart, markdown_table, summarise, text_table
from famhri_rt.interaction.gaze_window import mention_words

SEEDS = (1, 2, 3)


@pytest.fixture(scope="module")
def backend():
    b = make_backend("embedded")
    assert b.unavailable is None, b.unavailable
    return b


@pytest.fixture(scope="module")
def agent(backend):
    return CommandAgent(backend)


def _request(text, scene):
    return request_of(words_from_text(text), sorted({o.category for o in scene.objects}))


def _referred(looks):
    return [lk if isinstance(lk, str) else {"table": list(lk)} for lk in looks]


def test_the_papers_table_has_21_rows_and_4_scenarios():
    assert len(ROWS) == 21 and [t.key for t in SCENARIOS] == ["S1", "S2", "S3", "S4"]
    assert sum(t.style == "rule" for t in ROWS) == 16 and sum(t.style == "fuzzy" for t in ROWS) == 5
    assert [t.paper_success for t in SCENARIOS] == [96, 100, 94, 92]


@pytest.mark.parametrize("key", sorted(TEMPLATES))
def test_looks_follow_the_command_agents_distinct_targets(key, agent):
    t = TEMPLATES[key]
    for seed in SEEDS:
        scene = scene_for(t.scenario, seed)
        inst = t.instance(scene, seed)
        assert problems(inst, scene, agent) == []
        assert inst.expect and all(i in scene.ids for e in inst.expect for i in e.objects)
        assert t.instance(scene, seed) == inst  # a seed gives one instance


def test_two_objects_of_one_command_are_distinct():
    for key in ("two_on_one_plate", "one_on_each_plate", "this_on_this_then_that"):
        for seed in SEEDS:
            inst = TEMPLATES[key].instance(scene_for("S3", seed), seed)
            assert len(set(inst.looks)) == len(inst.looks), inst


def test_lift_and_turn_says_the_numbers_it_expects():
    for seed in range(1, 9):
        inst = TEMPLATES["lift_and_turn_named"].instance(scene_for("S2", seed), seed)
        moved = next(e for e in inst.expect if e.kind == "moved")
        turned = next(e for e in inst.expect if e.kind == "turned")
        assert 0.05 <= moved.offset[2] <= 0.15 and 30 <= turned.degrees <= 90
        cm = round(moved.offset[2] * 100)
        assert str(cm) in inst.say or number_words(cm) in inst.say


def test_put_there_points_are_clear_of_every_footprint():
    for seed in SEEDS:
        scene = scene_for("S3", seed)
        x, y = TEMPLATES["put_this_there"].instance(scene, seed).looks[1]
        assert not any(o.footprint_contains(x, y, margin=0.05) for o in scene.objects)


@pytest.mark.parametrize("key", [t.key for t in ROWS if t.style == "fuzzy"])
def test_keyword_and_tree_baselines_fail_on_fuzzy_commands(key, agent, backend):
    t = TEMPLATES[key]
    tree = TreePlanner(PlanningAgent(backend, kinematic=False))
    for seed in SEEDS:
        scene = scene_for(t.scenario, seed)
        inst = t.instance(scene, seed)
        assert KeywordCommandAgent().analyse(_request(inst.say, scene)).analysis.targets == []
        a = agent.analyse(_request(inst.say, scene)).analysis
        out = tree.plan(PlanRequest(text=inst.say, analysis=a, referred=_referred(inst.looks), scene=scene))
        assert not out.verified and out.typed is None


@pytest.mark.parametrize("key", ["put_on_plate", "put_then_pour", "put_this_there", "lift_and_turn_this"])
def test_keyword_and_tree_baselines_work_on_rule_rows(key, agent, backend):
    t = TEMPLATES[key]
    planner = PlanningAgent(backend, kinematic=False)
    scene = scene_for(t.scenario, 1)
    inst = t.instance(scene, 1)
    full = agent.analyse(_request(inst.say, scene)).analysis
    kw = KeywordCommandAgent().analyse(_request(inst.say, scene)).analysis
    assert [kw.targets[i].index for i in kw.distinct()] == [full.targets[i].index for i in full.distinct()]
    wanted = sorted(e.kind for e in inst.expect)
    for analysis, plan in ((kw, planner.plan), (full, TreePlanner(planner).plan)):
        out = plan(PlanRequest(text=inst.say, analysis=analysis, referred=_referred(inst.looks), scene=scene))
        assert out.verified, out.diagnostics
        assert sorted(e.kind for e in intended_effects(out.typed, scene)) == wanted


def test_fixed3_moves_each_window_to_the_three_words_before(agent):
    scene = scene_for("S3", 1)
    req = _request("please put the mango on the plate", scene)
    a = FixedWindowCommandAgent(agent).analyse(req).analysis
    words = [w.to_word() for w in req.words]
    assert [(t.word, mention_words(words, t.index, t.start, t.end)) for t in a.targets] == [
        ("mango", (0, 2)), ("plate", (3, 5))]
    t = agent.analyse(req).analysis.targets[0]
    assert mention_words(words, t.index, t.start, t.end) == (t.index, t.index)  # the agent's own window


def test_report_renders_the_table_beside_the_papers(tmp_path):
    trial = {"style": "rule", "success": True, "interaction_time_s": 3.0, "speech_s": 1.0, "processing_ms": 900.0,
             "stage_ms": {"command": 1.0, "robot_view": 50.0, "detection": 100.0, "fusion": 5.0, "alignment": 400.0,
                          "planning": 80.0}, "kinematic_ms": 70.0, "execution_s": 8.0, "hover_s": 1.2}
    results = [{**trial, "key": "S2", "scenario": "S2", "seed": 1},
               {**trial, "key": "S2", "scenario": "S2", "seed": 2, "success": False, "failure_stage": "fusion",
                "failure": "I could not find a fruit where you looked", "say": "pick up the mango"},
               {**trial, "key": "hungry", "scenario": "S3", "style": "fuzzy", "seed": 1}]
    s = summarise(results, "full")
    assert s["scenarios"]["S2"]["success"] == 0.5 and s["scenarios"]["S2"]["stage_ms_median"]["detection"] == 150.0
    assert s["ablation"] == {"name": "full", "rule": None, "fuzzy": 1.0, "paper_rule": 0.98, "paper_fuzzy": 0.91}
    assert "| S2 | 50 | 100 |" in markdown_table(s) and "fusion" in text_table(s)
    assert chart(s, tmp_path / "c.png").stat().st_size > 1000


@pytest.mark.slow
def test_famhri_eval_runs_one_trial_end_to_end(capsys):
    from famhri_rt.cli import main

    assert main(["eval", "--scenarios", "S2", "--trials", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    s2 = out["scenarios"]["S2"]
    assert s2["trials"] == 1 and s2["successes"] == 1, s2["failures"]
    assert s2["interaction_time_s"] > 0 and s2["processing_ms_median"] > 0 and s2["execution_s"] > 0
