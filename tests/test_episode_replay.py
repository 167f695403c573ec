"""Episodes replay: the start state stored, the writer crash-safe, ``famhri replay`` reproducing its episode.

One episode is written by :func:`famhri_rt.trial.run_trial` (embedded agents, S3 seed 1, "pick up this"
with one look at ``fruit_1``) and replayed once through the CLI (with ``--rerun`` when rerun-sdk is
installed); a tampered copy is replayed once more (marked slow). The rest reads files and needs no replay.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")

import pytest  # noqa: E402

from famhri_rt.cli import main  # noqa: E402
from famhri_rt.interaction.episode import EpisodeWriter, clean_partials, is_complete, list_episodes  # noqa: E402
from famhri_rt.replay.compare import compare, compare_plan, compare_referred  # noqa: E402

HAS_RERUN = True
try:
    import rerun  # noqa: F401
except ImportError:  # pragma: no cover - the viz extra is installed by scripts/install.sh
    HAS_RERUN = False


def _cli(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def episode(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """An episode of a successful "pick up this" (one question, answered yes)."""
    from famhri_rt.trial import Agents, TrialSpec, run_trial

    root = tmp_path_factory.mktemp("episodes")
    result = run_trial(TrialSpec("S3", 1, "pick up this", ["fruit_1"]), Agents("embedded"), out_dir=root)
    assert result.success and result.episode is not None
    return result.episode


@pytest.fixture(scope="module")
def replayed(episode: Path, tmp_path_factory: pytest.TempPathFactory) -> tuple[int, dict[str, Any], Path]:
    """``famhri replay EPISODE --json`` (and ``--rerun`` when rerun-sdk is there): exit code, object, .rrd path."""
    rrd = tmp_path_factory.mktemp("rerun") / "episode.rrd"
    code, out, err = _cli(["replay", str(episode), "--json", *(["--rerun", str(rrd)] if HAS_RERUN else [])])
    assert err == ""
    return code, json.loads(out), rrd


def test_the_episode_holds_its_start_state_scenario_seed_and_answers(episode: Path) -> None:
    import mujoco

    state = json.loads((episode / "extra/sim_state.json").read_text())
    assert state["spec"] == int(mujoco.mjtState.mjSTATE_INTEGRATION) and state["mujoco"] == mujoco.__version__
    assert len(state["state"]) == state["size"] and state["time"] == 0.0
    user = json.loads((episode / "extra/user.json").read_text())
    assert (user["scenario"], user["seed"], user["say"], user["looks"]) == ("S3", 1, "pick up this", ["fruit_1"])
    outcome = json.loads((episode / "outcome.json").read_text())
    assert [(c["object"], c["answer"]) for c in outcome["confirmations"]] == [("fruit_1", True)]
    assert "extra/sim_state.json" in json.loads((episode / "manifest.json").read_text())["files"]


def test_the_start_state_restores_the_world_exactly(episode: Path) -> None:
    import numpy as np

    from famhri_rt import sim_state
    from famhri_rt.sim.world import build_world

    doc = json.loads((episode / "extra/sim_state.json").read_text())
    world = build_world("S3", 1)
    world.data.qpos[:] += 0.01  # moved away, then restored
    sim_state.restore(world.model, world.data, doc)
    assert sim_state.capture(world.model, world.data)["state"] == doc["state"]
    assert np.isfinite(world.data.xpos).all()
    with pytest.raises(ValueError, match=r"sim_state.json: 'state' has 3 numbers"):
        sim_state.restore(world.model, world.data, {**doc, "state": [0.0, 0.0, 0.0]})
    with pytest.raises(ValueError, match="'nq' is 7, the rebuilt world has"):
        sim_state.restore(world.model, world.data, {**doc, "nq": 7})


def test_a_replay_gives_the_same_referred_objects_plan_and_outcome(replayed: tuple[int, dict[str, Any], Path]) -> None:
    code, d, _ = replayed
    assert code == 0 and d["same"], d
    assert d["referred"]["replayed"] == ["fruit_1"] and d["referred"]["same"]
    assert [s["action"] for s in d["plan"]["replayed"]["steps"]] == ["open_gripper", "pick", "close_gripper"]
    assert d["outcome"]["replayed"] == {"success": True, "failure_stage": None, "faults": [],
                                        "confirmations": [["fruit_1", True]]}
    assert [(m["agent"], m["how"]) for m in d["agents"]] == [("command", "exact"), ("plan", "exact")]
    assert d["notes"] == []


@pytest.mark.skipif(not HAS_RERUN, reason="rerun-sdk (the viz extra) is not installed")
def test_rerun_writes_a_recording_rerun_reads_back(replayed: tuple[int, dict[str, Any], Path]) -> None:
    import warnings

    from famhri_rt.replay.rerun_recording import entity_paths

    _, d, rrd = replayed
    assert d["rerun"] == str(rrd) and rrd.stat().st_size > 10_000
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        paths = set(entity_paths(rrd))
    expected = {"/glasses/image", "/glasses/image/gaze", "/glasses/image/detections", "/robot/image",
                "/robot/image/detections", "/robot/tcp", "/robot/tcp_path",
                *(f"/joints/j{j}/{s}" for j in range(1, 8) for s in ("q", "q_min", "q_max"))}
    assert expected <= paths, expected - paths


def _copy(episode: Path, dst: Path) -> Path:
    shutil.copytree(episode, dst)
    return dst


@pytest.mark.slow  # a second whole replay (~15 s); the comparisons themselves are checked fast below
def test_a_tampered_outcome_is_reported_different(episode: Path, tmp_path: Path) -> None:
    ep = _copy(episode, tmp_path / "tampered")
    doc = json.loads((ep / "outcome.json").read_text())
    doc["referred"] = ["fruit_2"]
    (ep / "outcome.json").write_text(json.dumps(doc))
    code, out, _ = _cli(["replay", str(ep), "--json"])
    d = json.loads(out)
    assert code == 1 and not d["same"]
    assert not d["referred"]["same"] and "'fruit_2' recorded, 'fruit_1' replayed" in d["referred"]["why"]
    assert d["plan"]["same"] and d["outcome"]["same"]


def test_a_tampered_plan_or_outcome_is_different_within_the_tolerance_not() -> None:
    plan = {"steps": [{"action": "put", "target": {"table": [0.50, -0.10]}}]}
    near = {"steps": [{"action": "put", "target": {"table": [0.503, -0.10]}}]}
    far = {"steps": [{"action": "put", "target": {"table": [0.51, -0.10]}}]}
    assert compare_plan(plan, near)["same"]
    assert "/steps/0/target/table/0" in compare_plan(plan, far)["why"]
    assert not compare_plan(plan, {"steps": [{"action": "pour", "target": {"table": [0.5, -0.1]}}]})["same"]
    assert not compare_plan(plan, None)["same"] and compare_plan(None, None)["same"]
    assert compare_referred([{"table": [0.5, 0.1]}], [{"table": [0.503, 0.1]}])["same"]
    assert not compare_referred([{"table": [0.5, 0.1]}], [{"table": [0.51, 0.1]}])["same"]
    rec = {"referred": ["cup_1"], "plan": plan, "success": True, "failure_stage": None, "faults": [],
           "confirmations": [{"object": "cup_1", "answer": True}]}
    assert compare(rec, dict(rec))["same"]
    assert "success" in compare(rec, {**rec, "success": False})["outcome"]["why"]
    refused = {**rec, "confirmations": [{"object": "cup_1", "answer": False}]}
    assert "confirmations" in compare(rec, refused)["outcome"]["why"]


@pytest.mark.parametrize("remove, named", [("manifest.json", "manifest.json is missing"),
                                           ("extra/sim_state.json", "extra/sim_state.json is missing"),
                                           ("inputs/eye_gaze.csv", "inputs/eye_gaze.csv is missing"),
                                           ("agents.jsonl", "agents.jsonl is missing")])
def test_a_bad_episode_folder_is_exit_2_naming_the_file(episode: Path, tmp_path: Path, remove: str, named: str) -> None:
    ep = _copy(episode, tmp_path / "bad")
    (ep / remove).unlink()
    code, out, err = _cli(["replay", str(ep)])
    assert code == 2 and out == "" and named in err and "Traceback" not in err


def test_a_corrupt_state_or_a_missing_folder_is_exit_2(episode: Path, tmp_path: Path) -> None:
    ep = _copy(episode, tmp_path / "bad")
    (ep / "extra/sim_state.json").write_text('{"spec": 32767, "state": [1, 2}')
    code, _, err = _cli(["replay", str(ep)])
    assert code == 2 and "sim_state.json: invalid JSON" in err
    code, _, err = _cli(["replay", str(tmp_path / "nowhere")])
    assert code == 2 and "no such episode folder" in err


def test_answers_match_by_order_within_the_tolerance(episode: Path, tmp_path: Path) -> None:
    """A recorded request a little off (numeric noise) is matched by agent and attempt; far off it is not."""
    from famhri_rt.agents.backend import AgentRequest
    from famhri_rt.agents.contracts import CommandRequest
    from famhri_rt.replay.answers import EpisodeAnswers

    lines = [json.loads(x) for x in (episode / "agents.jsonl").read_text().splitlines()]
    request = AgentRequest("command", CommandRequest.model_validate(lines[0]["request"]["input"]))
    for shift, how in ((1e-4, "by_order"), (0.1, "missing")):
        noisy = json.loads(json.dumps(lines))
        noisy[0]["request"]["input"]["words"][0]["start"] += shift
        path = tmp_path / f"agents_{shift}.jsonl"
        path.write_text("".join(json.dumps(x) + "\n" for x in noisy))
        answers = EpisodeAnswers(path)
        answer = answers.answer(request)
        assert answers.matches[-1].how == how
        assert (answer.text == lines[0]["answer"]) if how == "by_order" else (answer.text is None and
                                                                             "words/0/start" in answer.error)
    exact = EpisodeAnswers(episode / "agents.jsonl")
    assert exact.answer(request).text == lines[0]["answer"] and exact.matches[-1].how == "exact"


# --- crash safety of the writer ------------------------------------------------------------------------------------

def test_a_writer_never_closed_leaves_only_a_partial_folder_that_is_not_listed_and_is_cleaned(tmp_path: Path) -> None:
    done = EpisodeWriter(tmp_path, "done")
    done.json("outcome.json", {"success": True})
    done.close({"success": True})
    open_ = EpisodeWriter(tmp_path, "crashed")
    open_.json("outcome.json", {"success": True})
    assert sorted(p.name for p in tmp_path.iterdir()) == [".crashed.partial", "done"]
    assert [e["id"] for e in list_episodes(tmp_path)] == ["done"] and list_episodes(tmp_path)[0]["success"] is True
    assert clean_partials(tmp_path) == [tmp_path / ".crashed.partial"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["done"] and clean_partials(tmp_path) == []
    assert list_episodes(tmp_path / "nowhere") == [] and clean_partials(tmp_path / "nowhere") == []


def test_a_writer_killed_with_sigkill_leaves_nothing_that_looks_complete(tmp_path: Path) -> None:
    script = (
        "import os, signal, sys\n"
        "from famhri_rt.interaction.episode import EpisodeWriter\n"
        "ep = EpisodeWriter(sys.argv[1], 'killed')\n"
        "ep.json('outcome.json', {'success': True})\n"
        "ep.json('manifest.json', {'format': 'half written'})\n"  # even a manifest inside the partial folder
        "os.kill(os.getpid(), signal.SIGKILL)\n"
        "ep.close({})\n")
    proc = subprocess.run([sys.executable, "-c", script, str(tmp_path)], capture_output=True, timeout=120)
    assert proc.returncode == -signal.SIGKILL
    assert [p.name for p in tmp_path.iterdir()] == [".killed.partial"]
    assert not is_complete(tmp_path / ".killed.partial") and list_episodes(tmp_path) == []
    code, _, err = _cli(["replay", str(tmp_path / ".killed.partial")])
    assert code == 2 and "partial episode" in err
    assert clean_partials(tmp_path) == [tmp_path / ".killed.partial"] and list(tmp_path.iterdir()) == []


def test_an_episode_name_that_is_not_a_plain_folder_name_is_refused(tmp_path: Path) -> None:
    for bad in ("", ".hidden", "a/b"):
        with pytest.raises(ValueError, match="a plain folder name"):
            EpisodeWriter(tmp_path, bad)


@pytest.mark.slow  # two attempts and a replay (~50 s)
def test_a_repeated_command_stores_and_replays_the_second_attempt(tmp_path: Path,
                                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    """C4: the user refuses every candidate of the first attempt and says it again; the episode holds the
    second attempt's inputs, answers and start state (after the first attempt's hovers), and replays to it."""
    from famhri_rt.sim.user import confirmer as sim_confirmer
    from famhri_rt.trial import REPEAT_SEED, Agents, TrialSpec, run_trial

    made: list[object] = []
    honest = sim_confirmer.SimConfirmer.honest

    def first_user_refuses(self: Any, object_id: str | None, target: int | None = None) -> bool:
        return False if self is made[0] else honest(self, object_id, target)

    init = sim_confirmer.SimConfirmer.__init__

    def remember(self: Any, *a: Any, **k: Any) -> None:
        init(self, *a, **k)
        made.append(self)

    monkeypatch.setattr(sim_confirmer.SimConfirmer, "__init__", remember)
    monkeypatch.setattr(sim_confirmer.SimConfirmer, "honest", first_user_refuses)
    result = run_trial(TrialSpec("S3", 1, "pick up this cup", ["cup_1"]), Agents("embedded"), out_dir=tmp_path)
    assert result.repeated and result.success and len(made) == 2 and result.episode is not None
    state = json.loads((result.episode / "extra/sim_state.json").read_text())
    assert state["time"] > 1.0  # the first attempt's hovers ran before it
    assert json.loads((result.episode / "extra/user.json").read_text())["user_seed"] == REPEAT_SEED
    monkeypatch.undo()
    code, out, _ = _cli(["replay", str(result.episode), "--json"])
    assert code == 0 and json.loads(out)["same"]


@pytest.mark.parametrize("rel, key, value, named", [
    ("extra/user.json", "seed", "one", "'seed' must be an integer >= 0"),
    ("extra/user.json", "user_seed", -3, "'user_seed' must be an integer >= 0"),
    ("extra/user.json", "looks", [3], "looks[0] must be an object id or [x, y]"),
    ("extra/user.json", "scenario", "S9", "unknown scenario 'S9'"),
    ("extra/user.json", "user_file", "{", "'user_file' is not the synthetic user's JSON"),
    ("extra/user.json", "expect_effects", [{"kind": "levitated"}], "'expect_effects' must be a list of effects"),
    ("extra/sim_state.json", "spec", 1, "'spec' is 1; this runtime restores mjSTATE_INTEGRATION"),
    ("outcome.json", "confirmations", "yes", "'confirmations' must be a list of objects with 'answer'"),
])
def test_a_bad_field_is_exit_2_naming_file_and_field(episode: Path, tmp_path: Path, rel: str, key: str, value: Any,
                                                     named: str) -> None:
    ep = _copy(episode, tmp_path / "bad")
    doc = json.loads((ep / rel).read_text())
    doc[key] = value
    (ep / rel).write_text(json.dumps(doc))
    code, out, err = _cli(["replay", str(ep)])
    assert code == 2 and out == "" and named in err and rel in err and "Traceback" not in err


def test_rerun_without_rerun_sdk_is_exit_2_saying_how_to_install(episode: Path, tmp_path: Path,
                                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "rerun", None)  # import rerun now raises ImportError
    code, out, err = _cli(["replay", str(episode), "--rerun", str(tmp_path / "x.rrd")])
    assert code == 2 and out == "" and "pip install 'famhri-rt[viz]'" in err
    assert not (tmp_path / "x.rrd").exists()
