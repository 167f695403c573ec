"""Full interactions with the simulated Panda: one per scenario, each staging one of the paper's conflict cases.

Through :func:`famhri_rt.trial.run_trial` (the synthetic user speaks and looks,
its Aria recording is read back, the pipeline fuses, aligns, asks, plans and
the arm executes; the judge checks the ground truth). The seeds are fixed and
known to succeed:

=====  =======================  ====================================================================
 S1    C2 then C3               ``away_looks``: the gaze rests on the bare table during "pawn"; the
                                window widens, then each pawn is hovered and asked about in turn
 S2    C1                       a plain look at one of two cups: select, hover, "yes"
 S3    C4 (then C3)             ``neighbour_looks``: the gaze is on the fruit's neighbour, a cup; the
                                user refuses it, and the target is resolved again without it
 S4    C1 x 3, put then pour    three plain looks, a causal two-step plan
=====  =======================  ====================================================================

Every episode is written and read back: it is complete, its words reread with
:func:`famhri_rt.gaze.read_words`, and its agents' calls replay through
:class:`~famhri_rt.agents.backends.replay.ReplayBackend` to the same analysis
and plan. Four interactions, about 10-35 s each on two cores.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest

from famhri_rt.agents import CommandAgent, PlanningAgent, PlanRequest, request_of
from famhri_rt.agents.backends.replay import ReplayBackend
from famhri_rt.gaze import read_eyegaze, read_words
from famhri_rt.interaction.episode import is_complete, read_manifest
from famhri_rt.sim.user.options import UserOptions
from famhri_rt.trial import Agents, TrialResult, TrialSpec, run_trial

pytestmark = pytest.mark.slow

#: Stages every object interaction that executes goes through, each with a wall-clock time.
STAGES = {"command", "robot_view", "fusion", "frames", "detection", "alignment", "planning", "execution"}
#: Stages timed once per target.
PER_TARGET = {"fusion", "frames", "detection", "alignment"}


@dataclass(frozen=True)
class Run:
    """One trial, what the user meant, and the folder its episode went to."""

    result: TrialResult
    looks: list[str]
    out_dir: Path


def _run(agents: Agents, tmp: pytest.TempPathFactory, scenario: str, seed: int, say: str, looks: list[str],
         options: UserOptions = UserOptions()) -> Run:
    out = tmp.mktemp(f"episodes_{scenario}")
    return Run(run_trial(TrialSpec(scenario, seed, say, list(looks), options=options), agents, out_dir=out), looks, out)


@pytest.fixture(scope="module")
def s1(agents: Agents, tmp_path_factory: pytest.TempPathFactory) -> Run:
    """S1 seed 2, C2 then C3: nine pawns; the gaze stays on the bare table while "pawn" is said."""
    return _run(agents, tmp_path_factory, "S1", 2, "pick up this pawn", ["pawn_5"],
                UserOptions(pattern="G1", away_looks=(0,)))


@pytest.fixture(scope="module")
def s2(agents: Agents, tmp_path_factory: pytest.TempPathFactory) -> Run:
    """S2 seed 1, C1: a plain look at one of two cups."""
    return _run(agents, tmp_path_factory, "S2", 1, "pick up that cup", ["cup_2"])


@pytest.fixture(scope="module")
def s3(agents: Agents, tmp_path_factory: pytest.TempPathFactory) -> Run:
    """S3 seed 4, C4: the gaze on "this" goes to fruit_1's neighbour."""
    return _run(agents, tmp_path_factory, "S3", 4, "put this on that plate", ["fruit_1", "plate_2"],
                UserOptions(neighbour_looks=(0,)))


@pytest.fixture(scope="module")
def s4(agents: Agents, tmp_path_factory: pytest.TempPathFactory) -> Run:
    """S4 seed 2: put the fruit on the plate, then pour from the cup onto it; three plain looks."""
    return _run(agents, tmp_path_factory, "S4", 2, "put the fruit on the plate then pour something from the cup on it",
                ["fruit_1", "plate_2", "cup_1"])


RUNS = ("s1", "s2", "s3", "s4")


def _user(result: TrialResult) -> dict[str, Any]:
    """The synthetic user's ``user.json``, as the episode keeps it."""
    extra = json.loads((result.episode / "extra/user.json").read_text(encoding="utf-8"))
    return json.loads(extra["user_file"])


def _check_success(result: TrialResult, looks: list[str]) -> None:
    out = result.outcome
    assert result.success, (out.failure_stage, out.failure)
    assert out.failure is None and not result.repeated
    assert out.referred == looks and result.looks_ok
    assert result.verdicts and all(v["held"] for v in result.verdicts)
    assert out.execution is not None and out.execution.completed and not out.execution.faults
    # every question answered as the user means it, and the last question of each target was a yes
    assert all(c.answer == (c.object_id in looks) for c in out.confirmations)
    for t in out.targets:
        assert t.confirmations and t.confirmations[-1].yes and t.confirmations[-1].object_id == t.choice.object_id
        assert all(c.hover_s > 0.0 and not c.problem for c in t.confirmations)  # the hand hovered before asking


def _check_stages(result: TrialResult) -> None:
    out = result.outcome
    names = [s.name for s in out.stages]
    assert STAGES <= set(names), STAGES - set(names)
    assert all(math.isfinite(s.ms) and s.ms >= 0.0 for s in out.stages)
    assert names.count("command") == names.count("planning") == names.count("execution") == 1
    targets = {t.index for t in out.targets}
    for name in PER_TARGET:
        assert {s.target for s in out.stages if s.name == name} == targets, name
    # processing: the system's own work between the last word and the first motion (rendering frames, a camera's
    # work, and executing are not part of it)
    own = ("command", "robot_view", "detection", "fusion", "alignment", "planning")
    assert 0.0 < out.processing_ms == pytest.approx(sum(s.ms for s in out.stages if s.name in own))
    speech = out.speech_s[1] - out.speech_s[0]
    assert out.interaction_time_s() > speech > 0.0


def _check_episode(result: TrialResult, out_dir: Path) -> None:
    ep = result.episode
    assert ep is not None and ep.parent == out_dir and is_complete(ep)
    assert [p.name for p in out_dir.iterdir()] == [ep.name]  # no partial folder left behind
    manifest = read_manifest(ep)
    assert manifest["success"] is True and manifest["scenario"] == result.spec.scenario
    for rel in manifest["files"]:
        assert (ep / rel).is_file(), rel
    files = set(manifest["files"])
    assert {"words.csv", "agents.jsonl", "plan.json", "outcome.json", "detections.json", "frames/robot.png",
            "inputs/eye_gaze.csv", "inputs/closed_loop_trajectory.csv", "inputs/online_calibration.jsonl"} <= files
    # words: the paper's CSV, as spoken
    words = read_words(ep / "words.csv")
    assert [w.text for w in words] == result.spec.say.split()
    assert [(w.start_s, w.end_s) for w in words] == [(w.start_s, w.end_s) for w in read_words(ep / "inputs/words.csv")]
    # images: the robot frame, and per target and try its glasses frame and overlay
    assert cv2.imread(str(ep / "frames/robot.png")).shape == (720, 1280, 3)
    humans = sorted(f for f in files if f.startswith("frames/human_"))
    assert humans and all(cv2.imread(str(ep / f)).shape == (1408, 1408, 3) for f in humans)
    for t in result.outcome.targets:
        for k in range(len(t.windows)):
            assert f"overlays/target_{t.index}_try{k + 1}.png" in files
        assert json.loads((ep / f"gaze/target_{t.index}.json").read_text(encoding="utf-8")) == t.windows
    detections = json.loads((ep / "detections.json").read_text(encoding="utf-8"))
    assert {f"human_{f[len('frames/human_'):-len('.png')]}" for f in humans} | {"robot"} == set(detections)
    saved = json.loads((ep / "outcome.json").read_text(encoding="utf-8"))
    assert saved["success"] is True and saved["referred"] == result.outcome.referred
    # the agents replay: the same analysis from the episode's words, the same plan from the same request
    replay = ReplayBackend(ep / "agents.jsonl")
    assert len(replay) >= 2
    categories = sorted({o.category for o in result.outcome.plan_scene.objects})
    cmd = CommandAgent(replay).analyse(request_of(words, categories))
    assert cmd.analysis == result.outcome.analysis
    plan = PlanningAgent(replay).plan(PlanRequest(text=result.spec.say, analysis=cmd.analysis,
                                                  referred=result.outcome.referred, scene=result.outcome.plan_scene))
    assert plan.plan == json.loads((ep / "plan.json").read_text(encoding="utf-8"))["plan"]


def _samples(ep: Path, first: int, last: int) -> int:
    """Gaze rows of the episode's recording inside words ``[first, last]``."""
    words = read_words(ep / "inputs/words.csv")
    t = read_eyegaze(ep / "inputs/eye_gaze.csv").t_us
    return int(((t >= round(words[first].start_s * 1e6)) & (t <= round(words[last].end_s * 1e6))).sum())


@pytest.mark.parametrize("run", RUNS)
def test_the_interaction_succeeds_on_what_the_user_meant(run: str, request: pytest.FixtureRequest) -> None:
    r: Run = request.getfixturevalue(run)
    _check_success(r.result, r.looks)


@pytest.mark.parametrize("run", RUNS)
def test_every_stage_is_there_with_a_time(run: str, request: pytest.FixtureRequest) -> None:
    _check_stages(request.getfixturevalue(run).result)


@pytest.mark.parametrize("run", RUNS)
def test_the_episode_is_complete_and_replays(run: str, request: pytest.FixtureRequest) -> None:
    r: Run = request.getfixturevalue(run)
    _check_episode(r.result, r.out_dir)


@pytest.mark.parametrize("run", RUNS)
def test_the_episode_keeps_the_robot_frame_the_objects_were_aligned_in(run: str, request: pytest.FixtureRequest) -> None:
    """``frames/robot.png`` and the robot detections of ``detections.json`` are the robot view the referred objects
    were found in: every object of the scene, where it stood before the arm moved it (the plan's scene boxes)."""
    r: Run = request.getfixturevalue(run)
    robot = json.loads((r.result.episode / "detections.json").read_text(encoding="utf-8"))["robot"]
    scene = {o.id: o.image_box for o in r.result.outcome.plan_scene.objects}
    assert sorted(d["id"] for d in robot) == sorted(scene)
    for d in robot:
        b, s = d["box"], scene[d["id"]]
        centre, expected = ((b[0] + b[2]) / 2, (b[1] + b[3]) / 2), ((s[0] + s[2]) / 2, (s[1] + s[3]) / 2)
        assert math.dist(centre, expected) <= 10.0, (d["id"], b, s)


def test_s1_c2_widens_then_c3_asks_each_pawn_in_turn(s1: Run) -> None:
    result = s1.result
    user = _user(result)
    assert user["conflicts"] == ["C2"] and user["gaze_targets"] == ["table"]
    (target,) = result.outcome.targets
    word = result.outcome.analysis.targets[0].index  # "pawn", the last word
    # C2: no gaze on a pawn in the word's window, so it widened by a word on each side (inside the command)
    assert len(target.windows) == 1 and len(target.windows[0]) == _samples(result.episode, word - 1, word)
    assert len(target.windows[0]) > _samples(result.episode, word, word)
    # C3: still nothing after widening, so every pawn is a candidate, asked about in turn
    (decision,) = target.decisions
    assert decision["decision"] == "ask_each" and "after widening" in decision["message"]
    assert len(decision["candidates"]) == 9
    asked = [c.object_id for c in target.confirmations]
    assert len(asked) >= 2 and len(set(asked)) == len(asked)  # at least one "no" before the "yes", nobody twice
    assert [c.answer for c in target.confirmations] == [False] * (len(asked) - 1) + [True]
    assert target.choice.object_id == "pawn_5"


def test_s2_c1_selects_the_looked_at_cup_and_the_user_says_yes(s2: Run) -> None:
    result = s2.result
    assert _user(result)["conflicts"] == ["none"]
    (target,) = result.outcome.targets
    (decision,) = target.decisions
    assert decision["decision"] == "select" and decision["distance_px"] <= decision["threshold_px"]
    assert decision["id"] == target.human_label
    assert [(c.object_id, c.answer) for c in target.confirmations] == [("cup_2", True)]
    assert [v["effect"] for v in result.verdicts] == ["cup_2 held and lifted"]


def test_s3_c4_the_refused_neighbour_is_excluded_and_the_meant_fruit_found(s3: Run) -> None:
    result = s3.result
    user = _user(result)
    assert user["conflicts"] == ["C4", "none"]
    neighbour = user["gaze_targets"][0]
    assert neighbour not in s3.looks
    first, second = result.outcome.targets
    # the gaze selected the neighbour; the hand hovered above it and the user said no
    assert first.decisions[0]["decision"] == "select"
    assert (first.confirmations[0].object_id, first.confirmations[0].answer) == (neighbour, False)
    # resolved again with the refused detection excluded, until the meant fruit got its "yes"
    refused = first.decisions[0]["id"]
    assert len(first.decisions) >= 2 and len(first.windows) == len(first.decisions)
    assert all(refused not in d.get("candidates", []) and d.get("id") != refused for d in first.decisions[1:])
    assert first.human_label != refused and first.choice.object_id == "fruit_1"
    asked = [c.object_id for c in first.confirmations]
    assert len(set(asked)) == len(asked) and asked[-1] == "fruit_1"
    assert [(c.object_id, c.answer) for c in second.confirmations] == [("plate_2", True)]
    assert [v["effect"] for v in result.verdicts] == ["fruit_1 on plate_2"]


def test_s4_put_then_pour_with_three_plain_looks(s4: Run) -> None:
    out = s4.result.outcome
    assert [d["decision"] for t in out.targets for d in t.decisions] == ["select"] * 3
    assert [(c.object_id, c.answer) for c in out.confirmations] == [(o, True) for o in s4.looks]
    actions = [s["action"] for s in out.plan_outcome.plan["steps"]]
    assert "pick" in actions and "put" in actions and "pour" in actions
    assert actions.index("put") < actions.index("pour")
    effects = {v["effect"] for v in s4.result.verdicts}
    assert "fruit_1 on plate_2" in effects and "cup_1 poured onto fruit_1" in effects
    assert np.isfinite(out.execution.duration_s) and out.execution.duration_s > 0.0
