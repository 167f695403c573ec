"""The interaction pipeline stage by stage, on fixed inputs, without an executor.

One world (S3 seed 4: two cups, two fruits, two plates) and three synthetic
users saying "put this on that plate" (words: put 0, this 1, on 2, that 3,
plate 4) while they look at ``fruit_1`` on "this" and ``plate_2`` on "plate",
with a fixed gaze pattern (G1):

* ``plain``: both looks on target (rule C1);
* ``away``: look 0 on the bare table (rule C2, ``away_looks``);
* ``neighbour``: look 0 on the object nearest fruit_1 (rule C4, ``neighbour_looks``).

Each recording goes through the real writers and readers (``write_recording``
then ``load_recording``). Ground truth comes from the simulation only to
judge: :meth:`SimDetector.truth` maps a human-view label back to its object.
Renders: about ten glasses frames and one robot frame in all (a few seconds).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from famhri_rt.agents.contracts import STUFF
from famhri_rt.fusion.decision import AskEach, GiveUp, Select
from famhri_rt.interaction import Frame, Recording, load_recording
from famhri_rt.interaction.episode import FORMAT, EpisodeWriter, is_complete, read_manifest
from famhri_rt.interaction.expectations import parse_expect
from famhri_rt.interaction.gaze_window import widened, window_gaze
from famhri_rt.interaction.human_choice import choose
from famhri_rt.interaction.robot_choice import RobotView, align_object, table_point
from famhri_rt.sim import cameras
from famhri_rt.sim.executor_channels import SimChannels
from famhri_rt.sim.table import TABLE_HEIGHT
from famhri_rt.sim.user.detector import SimDetector
from famhri_rt.sim.user.frames import SimFrameSource
from famhri_rt.sim.user.options import UserOptions
from famhri_rt.sim.user.targets import clearance_cm, scene_of
from famhri_rt.sim.user.user import SyntheticUser, make_user, write_recording
from famhri_rt.sim.world import World, build_world

SAY = "put this on that plate"
THIS, PLATE = 1, 4  # word indices of the two looks
LOOKS = ["fruit_1", "plate_2"]
#: A free table point of S3 seed 4 (m, base frame): at least 8 cm clear of every footprint (checked below).
FREE_POINT = (0.70, 0.00)


@dataclass
class Staged:
    """One synthetic user, its recording read back, its frames."""

    user: SyntheticUser
    rec: Recording
    frames: SimFrameSource


@pytest.fixture(scope="module")
def world() -> World:
    return build_world("S3", 4)


@pytest.fixture(scope="module")
def detector(world: World) -> SimDetector:
    return SimDetector(world)


def _staged(world: World, folder: Path, options: UserOptions, seed: int = 0) -> Staged:
    user = make_user(world, SAY, LOOKS, [THIS, PLATE], options, seed=seed)
    write_recording(user, folder)
    rec = load_recording(folder)
    return Staged(user, rec, SimFrameSource(world, rec.trajectory, user.camera))


@pytest.fixture(scope="module")
def users(world: World, tmp_path_factory: pytest.TempPathFactory):
    root = tmp_path_factory.mktemp("users")
    out = {
        "plain": _staged(world, root / "plain", UserOptions(pattern="G1")),
        "away": _staged(world, root / "away", UserOptions(pattern="G1", away_looks=(0,))),
        "neighbour": _staged(world, root / "neighbour", UserOptions(pattern="G1", neighbour_looks=(0,))),
    }
    yield out
    for s in out.values():
        s.frames.close()


@pytest.fixture(scope="module")
def robot_view(world: World, users: dict[str, Staged], detector: SimDetector) -> RobotView:
    frame = users["plain"].frames.robot_frame()
    return RobotView(frame, detector.detect(frame, None, "robot"), SimChannels(world).latest())


def _box_distance(box: tuple[float, float, float, float], uv: np.ndarray) -> np.ndarray:
    """Distance (px) of pixel-centre points (N, 2) from a pixel-edge box (0 inside)."""
    c = uv + 0.5
    dx = np.maximum.reduce([box[0] - c[:, 0], np.zeros(len(c)), c[:, 0] - box[2]])
    dy = np.maximum.reduce([box[1] - c[:, 1], np.zeros(len(c)), c[:, 1] - box[3]])
    return np.hypot(dx, dy)


# --- gaze window -------------------------------------------------------------------------------------------------


def test_the_window_spans_its_word_and_starts_at_its_first_sample(users: dict[str, Staged]) -> None:
    s = users["plain"]
    win = window_gaze(s.rec, s.frames, THIS, THIS)
    word = s.rec.words[THIS]
    assert (win.t0_us, win.t1_us) == (round(word.start_s * 1e6), round(word.end_s * 1e6))
    inside = s.rec.gaze.t_us[(s.rec.gaze.t_us >= win.t0_us) & (s.rec.gaze.t_us <= win.t1_us)]
    assert win.n_samples == len(inside) >= 2  # 10 Hz over one word, every sample in the image
    assert win.ref_us == inside[0]
    assert win.frame.t_us == s.frames.frame_time(win.ref_us)
    rows = (s.user.t_us >= win.t0_us) & (s.user.t_us <= win.t1_us)  # px/cm = f / (100 d), d the median depth
    assert win.px_per_cm == pytest.approx(cameras.GLASSES_INTRINSICS.fx * 0.01 / np.median(s.user.depth_m[rows]))
    assert widened(THIS, THIS, len(s.rec.words)) == (THIS - 1, THIS + 1)
    assert widened(0, len(s.rec.words) - 1, len(s.rec.words)) == (0, len(s.rec.words) - 1)


@pytest.mark.parametrize("look, word", [(0, THIS), (1, PLATE)])
def test_window_gaze_lands_on_the_looked_at_objects_detection(users: dict[str, Staged], detector: SimDetector,
                                                              look: int, word: int) -> None:
    s = users["plain"]
    win = window_gaze(s.rec, s.frames, word, word)
    dets = detector.detect(win.frame, None, "human")
    truth = {detector.truth(win.frame.t_us, d.id): d for d in dets}
    target = truth[LOOKS[look]]
    uv = win.uv[np.isfinite(win.uv).all(axis=1)]
    d = _box_distance(target.box, uv)
    # the tracker error is 1.58 +- 0.62 cm: every sample within 4 cm of the box, the median inside 2 cm of it
    assert d.max() <= 4.0 * win.px_per_cm
    assert float(np.median(d)) <= 2.0 * win.px_per_cm
    # and no other detection is nearer the gaze's centre
    centre = np.median(uv, axis=0, keepdims=True)
    nearest = min(dets, key=lambda x: float(_box_distance(x.box, centre)[0]))
    assert detector.truth(win.frame.t_us, nearest.id) == LOOKS[look]


# --- human choice (C1, C2, C4) -----------------------------------------------------------------------------------


@pytest.mark.parametrize("category", [STUFF, "fruit"])
def test_c1_a_g1_look_selects_the_meant_object(users: dict[str, Staged], detector: SimDetector, category: str) -> None:
    s = users["plain"]
    human = choose(s.rec, s.frames, detector, THIS, category)
    d = human.decision
    assert isinstance(d, Select) and not human.widened
    assert detector.truth(human.window.frame.t_us, d.id) == "fruit_1"
    assert d.distance_px <= d.threshold_px and d.candidates[0] == d.id
    assert {x.id for x in human.detections} == set(d.candidates)
    if category == "fruit":  # the category filters the detections: only the two fruits are candidates
        assert sorted(detector.truth(human.window.frame.t_us, c) for c in d.candidates) == ["fruit_1", "fruit_2"]
    assert human.detection(d.id).category == "fruit"


def test_c1_the_plate_look_selects_the_meant_plate(users: dict[str, Staged], detector: SimDetector) -> None:
    s = users["plain"]
    human = choose(s.rec, s.frames, detector, PLATE, "plate")
    assert isinstance(human.decision, Select)
    assert detector.truth(human.window.frame.t_us, human.decision.id) == "plate_2"


def test_c2_a_look_away_widens_then_asks_each_or_gives_up(users: dict[str, Staged], detector: SimDetector) -> None:
    s = users["away"]
    assert s.user.gaze_targets[0] == "table" and s.user.targets[0].conflict == "C2"
    single = window_gaze(s.rec, s.frames, THIS, THIS)
    human = choose(s.rec, s.frames, detector, THIS, "fruit")
    assert human.widened
    assert (human.window.first, human.window.last) == widened(THIS, THIS, len(s.rec.words))
    assert human.window.n_samples > single.n_samples
    d = human.decision
    assert isinstance(d, (AskEach, GiveUp))
    if isinstance(d, AskEach):  # every fruit is asked about, the meant one among them
        t = human.window.frame.t_us
        assert sorted(detector.truth(t, c) for c in d.candidates) == ["fruit_1", "fruit_2"]
        assert "after widening" in d.message


def test_c4_a_look_at_the_neighbour_selects_the_neighbour(users: dict[str, Staged], detector: SimDetector) -> None:
    s = users["neighbour"]
    looked = s.user.gaze_targets[0]
    assert looked != "fruit_1" and s.user.targets[0].conflict == "C4"
    human = choose(s.rec, s.frames, detector, THIS, STUFF)  # "this": any object can be meant
    assert isinstance(human.decision, Select) and not human.widened
    t = human.window.frame.t_us
    assert detector.truth(t, human.decision.id) == looked  # the confirmation is what will refuse it
    # refused, the neighbour is never chosen again; the target is resolved among the others
    again = choose(s.rec, s.frames, detector, THIS, STUFF, rejected=(human.decision.id,))
    assert human.decision.id not in again.decision.to_dict()["candidates"]
    assert getattr(again.decision, "id", None) != human.decision.id


def test_every_candidate_refused_gives_up(users: dict[str, Staged], detector: SimDetector) -> None:
    s = users["plain"]
    first = choose(s.rec, s.frames, detector, THIS, "fruit")
    assert isinstance(first.decision, Select)
    human = choose(s.rec, s.frames, detector, THIS, "fruit", rejected=first.decision.candidates)
    assert isinstance(human.decision, GiveUp) and human.decision.reason == "all_rejected"


def test_a_category_nobody_sees_gives_up(users: dict[str, Staged], detector: SimDetector) -> None:
    s = users["plain"]
    human = choose(s.rec, s.frames, detector, THIS, "pawn")
    assert isinstance(human.decision, GiveUp) and human.decision.reason == "no_candidates"


# --- robot choice --------------------------------------------------------------------------------------------------


def test_align_object_finds_the_same_object_in_the_robot_view(users: dict[str, Staged], detector: SimDetector,
                                                              robot_view: RobotView) -> None:
    s = users["plain"]
    human = choose(s.rec, s.frames, detector, THIS, STUFF)
    t = human.window.frame.t_us
    for det in human.detections:
        oid = detector.truth(t, det.id)
        if oid is None or not oid.startswith(("fruit", "plate")):
            continue  # two twins of each kind is where alignment is hard; cups cost time and add nothing
        choice = align_object(human.window.frame, det, det.category, robot_view)
        assert choice.object_id == oid, (det.id, choice)
        assert choice.referred() == oid


def test_align_object_without_robot_candidates_is_weak(users: dict[str, Staged], detector: SimDetector,
                                                       robot_view: RobotView) -> None:
    s = users["plain"]
    human = choose(s.rec, s.frames, detector, THIS, "fruit")
    choice = align_object(human.window.frame, human.detection(human.decision.id), "pawn", robot_view)
    assert choice.object_id is None and choice.weak and "pawn" in choice.reason


def test_table_point_maps_a_free_table_point_within_3_cm(world: World, users: dict[str, Staged], detector: SimDetector,
                                                         robot_view: RobotView) -> None:
    scene = scene_of(world)
    assert clearance_cm(scene, np.array(FREE_POINT) * 100.0)[0] >= 8.0  # the fixed point is really free
    s = users["plain"]
    win = window_gaze(s.rec, s.frames, THIS, THIS)
    T = s.frames.camera_pose(win.frame.t_us)
    uv_edge, z = cameras.project(cameras.GLASSES_INTRINSICS, T, np.array([[*FREE_POINT, TABLE_HEIGHT]]))
    assert z[0] > 0 and (0 < uv_edge[0]).all() and (uv_edge[0] < 1408).all()
    uv = uv_edge[0] - 0.5  # gaze pixels have their centres at integers
    choice = table_point(win.frame, uv, robot_view, detector.detect(win.frame, None, "human"))
    assert choice.table is not None, choice.reason
    assert math.dist(choice.table, FREE_POINT) <= 0.03
    assert choice.object_id is None and choice.referred() == {"table": [round(c, 4) for c in choice.table]}


def test_table_point_without_a_robot_camera_is_weak(users: dict[str, Staged], robot_view: RobotView) -> None:
    s = users["plain"]
    frame = s.frames.frame_at(int(s.rec.gaze.t_us[0]))
    view = RobotView(robot_view.frame, robot_view.detections, robot_view.scene.model_copy(update={"camera": None}))
    choice = table_point(frame, np.array([700.0, 700.0]), view)
    assert choice.table is None and choice.weak and "calibration" in choice.reason


# --- expectations --------------------------------------------------------------------------------------------------

IDS = ("fruit_1", "fruit_2", "plate_1", "plate_2", "cup_1", "cup_2")


@pytest.mark.parametrize("text, kind, objects, fields", [
    ("on:fruit_1,plate_2", "on", ("fruit_1", "plate_2"), {}),
    ("at:fruit_1,0.5,-0.2", "at", ("fruit_1",), {"point": (0.5, -0.2)}),
    ("poured:cup_1,fruit_2", "poured", ("cup_1", "fruit_2"), {}),
    ("swapped:plate_1,plate_2", "swapped", ("plate_1", "plate_2"), {}),
    ("held:cup_2", "held", ("cup_2",), {}),
    ("tcp_at:fruit_2", "tcp_at", ("fruit_2",), {}),
    # up 0.1, right 0.02, forward 0.03 -> base (forward, -right, up)
    ("moved:fruit_1,0.1,0.02,0.03", "moved", ("fruit_1",), {"offset": (0.03, -0.02, 0.1)}),
    ("turned:cup_1,-90", "turned", ("cup_1",), {"degrees": -90.0}),
    (" on : fruit_1 , plate_2 ", "on", ("fruit_1", "plate_2"), {}),  # spaces around the parts are fine
])
def test_parse_expect_reads_every_kind(text: str, kind: str, objects: tuple[str, ...], fields: dict) -> None:
    e = parse_expect(text, IDS)
    assert (e.kind, e.objects) == (kind, objects)
    for name in ("point", "offset", "degrees"):
        want = fields.get(name)
        got = getattr(e, name)
        if want is None:
            assert got is None, name
        else:
            np.testing.assert_allclose(got, want, atol=1e-12)
    assert parse_expect(text) == e  # without the scene's ids, nothing is checked against them


@pytest.mark.parametrize("text, words", [
    ("fruit_1,plate_2", ["expected KIND:ARGS", "on, at, poured"]),
    ("onto:fruit_1,plate_2", ["'onto:fruit_1,plate_2'", "expected KIND:ARGS"]),
    ("on:fruit_1", ["on takes 2 object id(s)"]),
    ("on:fruit_1,plate_2,plate_1", ["on takes 2 object id(s)"]),
    ("at:fruit_1,0.5", ["at takes 1 object id(s) and 2 number(s)"]),
    ("moved:fruit_1,0.1", ["moved takes 1 object id(s) and 3 number(s)"]),
    ("held:", ["held takes 1 object id(s)"]),
    ("at:fruit_1,x,0.2", ["x, 0.2 must be numbers"]),
    ("turned:cup_1,ninety", ["ninety must be numbers"]),
    ("on:fruit_9,plate_2", ["unknown object 'fruit_9'", "the scene has cup_1, cup_2, fruit_1"]),
    ("poured:cup_1,bowl", ["unknown object 'bowl'"]),
])
def test_parse_expect_errors_name_the_problem(text: str, words: list[str]) -> None:
    with pytest.raises(ValueError) as err:
        parse_expect(text, IDS)
    msg = str(err.value)
    assert msg.startswith(f"expectation {text!r}")
    for w in words:
        assert w in msg


# --- episodes ------------------------------------------------------------------------------------------------------


def _fill(ep: EpisodeWriter) -> None:
    from famhri_rt.gaze import Word

    ep.words([Word("put", 0.3, 0.5), Word("this", 0.6, 0.8)])
    ep.json("gaze/target_0.json", [[[1.0, 2.0], [3.0, 4.0]]])
    ep.frame("frames/robot.png", Frame(t_us=0, rgb=np.zeros((8, 12, 3), np.uint8)))
    ep.image("overlays/target_0_try1.png", np.full((8, 12, 3), 200, np.uint8))
    ep.jsonl("agents.jsonl", [{"request": {"agent": "command"}, "answer": "{}"}])


def test_a_closed_episode_has_its_manifest_and_every_listed_file(tmp_path: Path) -> None:
    from famhri_rt.gaze import read_words

    src = tmp_path / "eye_gaze.csv"
    src.write_text("tracking_timestamp_us\n1\n", encoding="utf-8")
    ep = EpisodeWriter(tmp_path / "eps", "ep1")
    _fill(ep)
    ep.inputs([src])
    assert not is_complete(ep.dir) and not ep.final.exists()
    final = ep.close({"success": True, "scenario": "S3"})
    assert final == tmp_path / "eps" / "ep1" and is_complete(final)
    assert not (tmp_path / "eps" / ".ep1.partial").exists()
    manifest = read_manifest(final)
    assert manifest["format"] == FORMAT and manifest["success"] is True and manifest["scenario"] == "S3"
    assert set(manifest["files"]) == {"words.csv", "gaze/target_0.json", "frames/robot.png",
                                      "overlays/target_0_try1.png", "agents.jsonl", "inputs/eye_gaze.csv"}
    for rel in manifest["files"]:
        assert (final / rel).is_file(), rel
    assert [w.text for w in read_words(final / "words.csv")] == ["put", "this"]
    import cv2

    assert cv2.imread(str(final / "overlays/target_0_try1.png")).shape == (8, 12, 3)
    assert (final / "inputs/eye_gaze.csv").read_text(encoding="utf-8") == src.read_text(encoding="utf-8")
    # a second episode of the same name replaces the first, and is complete again
    ep2 = EpisodeWriter(tmp_path / "eps", "ep1")
    ep2.json("outcome.json", {"success": False})
    read = read_manifest(ep2.close({"success": False}))
    assert read["files"] == ["outcome.json"] and not (final / "words.csv").exists()


def test_a_writer_never_closed_leaves_only_a_partial_folder(tmp_path: Path) -> None:
    ep = EpisodeWriter(tmp_path, "ep2")
    _fill(ep)
    assert sorted(p.name for p in tmp_path.iterdir()) == [".ep2.partial"]
    assert not is_complete(ep.dir) and not is_complete(ep.final)
    for folder in (ep.dir, ep.final):
        with pytest.raises(ValueError, match="not a complete episode"):
            read_manifest(folder)


def test_a_partial_folder_with_a_manifest_is_still_not_complete(tmp_path: Path) -> None:
    """A crash between writing the manifest and the rename leaves a folder that looks complete inside."""
    partial = tmp_path / ".ep3.partial"
    partial.mkdir()
    (partial / "manifest.json").write_text(json.dumps({"format": FORMAT, "files": []}), encoding="utf-8")
    assert not is_complete(partial)
    with pytest.raises(ValueError):
        read_manifest(partial)


def test_a_starting_writer_clears_a_stale_partial_folder(tmp_path: Path) -> None:
    stale = tmp_path / ".ep4.partial"
    stale.mkdir()
    (stale / "junk.txt").write_text("left by a crash", encoding="utf-8")
    ep = EpisodeWriter(tmp_path, "ep4")
    ep.json("outcome.json", {})
    final = ep.close({})
    assert sorted(p.name for p in final.iterdir()) == ["manifest.json", "outcome.json"]


@pytest.mark.parametrize("where", ["writing", "closing"])
def test_a_process_killed_midway_leaves_no_complete_episode(tmp_path: Path, where: str) -> None:
    """``os._exit(1)`` while files are being written, or inside ``close`` after the manifest and before the
    rename: no folder under the root may look like a complete episode."""
    script = textwrap.dedent(f"""
        import os, sys
        from pathlib import Path
        import numpy as np
        from famhri_rt.gaze import Word
        from famhri_rt.interaction.episode import EpisodeWriter
        ep = EpisodeWriter(sys.argv[1], "killed")
        ep.words([Word("put", 0.3, 0.5)])
        ep.json("outcome.json", {{"success": True}})
        ep.image("frames/robot.png", np.zeros((4, 4, 3), np.uint8))
        if {where!r} == "closing":
            Path.rename = lambda self, target: os._exit(1)  # die between the manifest and the publication
            ep.close({{"success": True}})
        os._exit(1)
    """)
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    proc = subprocess.run([sys.executable, "-c", script, str(tmp_path)], capture_output=True, text=True, env=env,
                          timeout=120)
    assert proc.returncode == 1, proc.stderr
    folders = list(tmp_path.iterdir())
    assert [p.name for p in folders] == [".killed.partial"]  # the work was there, under its temporary name
    assert (tmp_path / ".killed.partial" / "outcome.json").is_file()
    assert (tmp_path / ".killed.partial" / "manifest.json").is_file() == (where == "closing")
    assert not any(is_complete(p) for p in folders)
    assert not (tmp_path / "killed").exists()


# --- the whole pipeline, with a stand-in for the arm ---------------------------------------------------------------


class StandInCell:
    """The robot side without an arm: the world's scene and robot frame; every plan "runs" at once.

    Hovers (one ``move_to`` step) complete in 1 s; the command's plan completes, or ends in ``fault``.
    """

    def __init__(self, world: World, frame: Frame, fault: str | None = None) -> None:
        self.channels, self._frame, self.fault = SimChannels(world), frame, fault
        self.plans: list[list[str]] = []

    def scene(self):
        return self.channels.latest()

    def frame(self) -> Frame:
        return self._frame

    def execute(self, plan):
        from famhri_rt.executor.executor import ExecutionResult
        from famhri_rt.safety.faults import Fault

        steps = [s.action for s in plan.steps]
        self.plans.append(steps)
        if steps == ["move_to"] or self.fault is None:
            return ExecutionResult(completed=True, steps_done=len(steps), duration_s=1.0)
        return ExecutionResult(completed=False, steps_done=1, faults=[Fault(self.fault, 1234, {"distance_m": 0.007})],
                               duration_s=0.5)


def _interaction(agents, world: World, robot_view: RobotView, detector: SimDetector, fault: str | None = None):
    from famhri_rt.interaction import Interaction
    from famhri_rt.sim.user.confirmer import SimConfirmer

    cell = StandInCell(world, robot_view.frame, fault)
    confirmer = SimConfirmer(LOOKS)
    return Interaction(agents.command, agents.planning, cell, detector, confirmer), cell, confirmer


def test_c4_pipeline_refused_neighbour_is_resolved_again_without_it(agents, world: World, users: dict[str, Staged],
                                                                   detector: SimDetector, robot_view: RobotView) -> None:
    s = users["neighbour"]
    interaction, cell, confirmer = _interaction(agents, world, robot_view, detector)
    out = interaction.run(s.rec, s.frames)
    assert out.failure is None, out.failure
    assert out.referred == LOOKS
    asked = [c.object_id for c in out.confirmations]
    assert asked[0] == s.user.gaze_targets[0] != "fruit_1"  # the neighbour first, and the user said no
    assert [c.answer for c in out.confirmations] == [c.object_id in LOOKS for c in out.confirmations]
    assert asked[-2:] == LOOKS and len(set(asked)) == len(asked)  # nobody asked twice
    first = out.targets[0]
    assert len(first.decisions) >= 2 and first.human_label is not None
    refused = first.decisions[0]["id"]
    assert refused is not None and all(refused not in d.get("candidates", []) for d in first.decisions[1:])
    assert first.human_label != refused
    assert cell.plans[:len(asked)] == [["move_to"]] * len(asked)  # every question hovered first
    assert cell.plans[-1][:2] == ["open_gripper", "pick"]
    assert confirmer.questions == len(asked)
    names = {st.name for st in out.stages}
    assert {"command", "robot_view", "fusion", "frames", "detection", "alignment", "planning", "execution"} <= names
    assert all(math.isfinite(st.ms) and st.ms >= 0.0 for st in out.stages)
    assert {st.target for st in out.stages if st.name == "fusion"} == {0, 1}


def test_a_safe_stop_during_execution_is_a_failure_in_words(agents, world: World, users: dict[str, Staged],
                                                            detector: SimDetector, robot_view: RobotView) -> None:
    """Nothing in the pipeline raises on what the world did: a safe stop is the outcome's failure."""
    s = users["plain"]
    interaction, cell, _ = _interaction(agents, world, robot_view, detector, fault="FLT520")
    out = interaction.run(s.rec, s.frames)
    assert out.referred == LOOKS
    assert out.failure_stage == "execution"
    assert out.failure.startswith("I stopped safely") and "FLT520" in out.failure
    assert "obstacle" in out.failure  # the fault's title, a sentence a user understands
    assert out.to_json()["faults"][0]["code"] == "FLT520"


def test_a_streamed_interaction_resolves_targets_while_the_user_speaks_and_ends_as_the_batch_one(
        agents, world: World, users: dict[str, Staged], detector: SimDetector, robot_view: RobotView) -> None:
    """Data arrives word by word (each word final, gaze and head poses up to 0.2 s after it); the target said
    before the last word is fused and aligned ahead, and the outcome is the one of the whole sentence at once."""
    from famhri_rt.interaction.recording import recording_until
    from famhri_rt.interaction.stream import InteractionStream

    s = users["plain"]
    batch, _, _ = _interaction(agents, world, robot_view, detector)
    whole = batch.run(s.rec, s.frames)
    streamed, _, _ = _interaction(agents, world, robot_view, detector)
    stream = InteractionStream(streamed, s.frames, calibration_final=True)
    stream.robot_frame(robot_view.frame)
    started: list[int] = []
    for w in s.rec.words[:-1]:
        started += stream.update(recording_until(s.rec, int(round(w.end_s * 1e6)) + 200_000))
    assert started[0] == 0  # "this" is settled before "plate" ends ("that" may be tried ahead as a pronoun)
    assert {st.name for st in stream.ahead} >= {"robot_view", "robot_features", "command", "fusion", "alignment"}
    out = stream.finish(s.rec)
    assert out.failure is None, out.failure
    assert out.referred == whole.referred == LOOKS
    assert out.plan_outcome.plan == whole.plan_outcome.plan
    assert stream.memo.hits == 2  # target 0's fusion and alignment came from the stream
    assert "robot_view" not in {st.name for st in out.stages}  # the view was prepared when its frame arrived


def test_a_partial_recording_holds_what_had_arrived(users: dict[str, Staged]) -> None:
    from famhri_rt.interaction.recording import recording_until

    rec = users["plain"].rec
    t = int(round(rec.words[2].end_s * 1e6))
    part = recording_until(rec, t)
    assert [w.text for w in part.words] == [w.text for w in rec.words[:3]]
    assert len(part.gaze) == int((rec.gaze.t_us <= t).sum()) and part.gaze.t_us[-1] <= t
    assert part.trajectory.t_us[-1] <= t and len(part.trajectory) < len(rec.trajectory)
    assert np.array_equal(part.gaze.yaw, rec.gaze.yaw[: len(part.gaze)])
