"""The synthetic user: what it writes reads back with the real Aria readers, and its gaze looks as specified."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from famhri_rt.gaze import (gaze_points, pose_at, read_eyegaze, read_online_calibration, read_trajectory,
                            read_words_csv, reconstruct_window, rgb_camera, t_device_cpf)
from famhri_rt.sim import cameras
from famhri_rt.sim.scenarios import bounding_points
from famhri_rt.sim.user.head import t_device_rgb
from famhri_rt.sim.user.speech import CONFUSIONS, GAP_S, WORD_S, speak
from famhri_rt.sim.user.user import UserOptions, make_user, write_recording
from famhri_rt.sim.world import World

COMMAND = "please put this one over on that one now"  # looks on "this" (2) and "that" (6)


def two_looks(world: World, seed: int) -> list[str]:
    a, b = np.random.default_rng(seed).choice(len(world.object_ids), 2, replace=False)
    return [world.object_ids[a], world.object_ids[b]]


def test_the_recording_reads_back_with_the_real_readers(s4: World, tmp_path: Path) -> None:
    user = make_user(s4, COMMAND, two_looks(s4, 0), [2, 6], UserOptions(misheard_rate=1.0), seed=1)
    paths = write_recording(user, tmp_path / "rec")
    assert {p.name for p in paths.values()} == {"eye_gaze.csv", "closed_loop_trajectory.csv",
                                                 "online_calibration.jsonl", "words.csv", "user.json"}
    g = read_eyegaze(paths["gaze"])
    np.testing.assert_array_equal(g.t_us, user.t_us)
    np.testing.assert_allclose(g.yaw, user.yaw, atol=1e-9)
    np.testing.assert_allclose(g.pitch, user.pitch, atol=1e-9)
    np.testing.assert_allclose(g.depth_m, user.depth_m, atol=1e-6)
    traj = read_trajectory(paths["trajectory"])
    np.testing.assert_array_equal(traj.t_us, user.head.t_us)
    np.testing.assert_allclose(traj.T_world_device, user.head.T_world_device, atol=1e-8)
    assert np.all(np.diff(traj.t_us) == 1000)  # 1 kHz
    cam = rgb_camera(read_online_calibration(paths["calibration"])[0])
    assert cam.model == "pinhole" and cam.size == (1408, 1408)
    K = cameras.GLASSES_INTRINSICS
    np.testing.assert_allclose(cam.params, [K.fx, K.fy, K.cx - 0.5, K.cy - 0.5])
    np.testing.assert_allclose(cam.T_device_camera, t_device_rgb(), atol=1e-12)
    assert read_words_csv(paths["words"]) == list(user.words)
    # the world gaze point comes back through the files: CPF point -> device -> world
    p_cpf = gaze_points(g).points_cpf
    T = np.stack([pose_at(traj, int(t)) for t in g.t_us]) @ t_device_cpf("DVT-S")
    back = np.einsum("nij,nj->ni", T[:, :3, :3], p_cpf) + T[:, :3, 3]
    np.testing.assert_allclose(back, user.gaze_world, atol=1e-5)


def test_the_interaction_loader_reads_the_folder(s4: World, tmp_path: Path) -> None:
    recording = pytest.importorskip("famhri_rt.interaction.recording")
    user = make_user(s4, COMMAND, two_looks(s4, 1), [2, 6], seed=2)
    write_recording(user, tmp_path)
    rec = recording.load_recording(tmp_path)
    assert [w.text for w in rec.words] == [w.text for w in user.words] and len(rec.gaze) == len(user.t_us)


@pytest.mark.parametrize("rate", [10.0, 30.0])
def test_g1_reprojects_onto_the_looked_at_objects_box(s4: World, tmp_path: Path, rate: float) -> None:
    """The paper's reconstruction at the window's first sample lands on the object's projected box,
    give or take the tracker error (3 cm on the table, in px at the object's depth)."""
    K = cameras.GLASSES_INTRINSICS
    for seed in range(6):
        looks = two_looks(s4, seed)
        user = make_user(s4, COMMAND, looks, [2, 6], UserOptions(pattern="G1", rate_hz=rate), seed=seed)
        paths = write_recording(user, tmp_path / f"{rate}_{seed}")
        g, traj = read_eyegaze(paths["gaze"]), read_trajectory(paths["trajectory"])
        cam = rgb_camera(read_online_calibration(paths["calibration"])[0])
        pts = gaze_points(g).points_cpf
        for k, oid in enumerate(looks):
            s, e = (round(1e6 * t) for t in user.windows_s[k])
            win = (g.t_us >= s) & (g.t_us < e)
            t_ref = int(g.t_us[win][0])
            assert user.landed_s[k] <= t_ref * 1e-6
            out = reconstruct_window(g.t_us[win], pts[win], traj, t_ref, cam, t_device_cpf("DVT-S"))
            assert out.ok.all()
            T_base_rgb = pose_at(traj, t_ref) @ cam.T_device_camera
            centre, _ = s4.object_pose(oid)
            ring = bounding_points(s4.objects[oid].kind.category, tuple(centre))
            uv, z = cameras.project(K, T_base_rgb, ring)
            margin = 3.0 * K.fx / (100.0 * float(z.mean()))
            u0 = out.uv[0] + 0.5  # gaze pixels have centres at integers, the sim's box pixels at +0.5
            assert np.all(u0 >= uv.min(axis=0) - margin) and np.all(u0 <= uv.max(axis=0) + margin), (seed, oid)


def test_gaze_error_on_the_table_matches_the_paper(s1: World, s4: World) -> None:
    """G1 samples inside the windows: distance from the point looked at, 1.58 +- 0.62 cm in the paper."""
    errors = []
    for seed in range(120):
        world = (s1, s4)[seed % 2]
        user = make_user(world, COMMAND, two_looks(world, seed), [2, 6], UserOptions(pattern="G1", rate_hz=30.0),
                         seed=seed)
        for k in range(2):
            sel = user.look_index == k
            errors.append(np.linalg.norm(user.gaze_world[sel, :2] - user.look_points_world[k, :2], axis=1) * 100.0)
    e = np.concatenate(errors)
    assert e.size > 2000
    assert 1.40 < e.mean() < 1.75
    assert 0.50 < e.std() < 0.75


def test_word_timings_are_within_their_ranges() -> None:
    rng = np.random.default_rng(0)
    text = "I'm hungry, I want some fruit, I think this is better, I want to eat with the plate"
    rates = []
    for _ in range(50):
        words, miss = speak(text, 0.5, rng)
        assert miss is None and words[0].start_s == 0.5
        d = np.array([w.end_s - w.start_s for w in words])
        gaps = np.array([b.start_s - a.end_s for a, b in zip(words, words[1:])])
        assert np.all(d >= WORD_S[0] - 1e-12) and np.all(d <= WORD_S[1] + 1e-12)
        assert np.all(gaps >= GAP_S[0] - 1e-12) and np.all(gaps <= GAP_S[1] + 1e-12)
        rates.append(len(words) / (words[-1].end_s - words[0].start_s))
        assert [w.text for w in words][:3] == ["I'm", "hungry", "I"] and words[1].raw == "hungry,"
    assert 2.2 < np.mean(rates) < 2.9  # about 2.5 words per second
    long_word = speak("refrigerator", 0.0, rng)[0][0]
    short_word = speak("a", 0.0, rng)[0][0]
    assert long_word.end_s - long_word.start_s > short_word.end_s - short_word.start_s + 0.15


def test_one_word_is_misheard_at_rate_one_with_the_said_words_timing() -> None:
    said, _ = speak("put the cup on the plate", 0.3, np.random.default_rng(4))
    heard, miss = speak("put the cup on the plate", 0.3, np.random.default_rng(4), misheard_rate=1.0)
    assert miss is not None
    differ = [i for i, (a, b) in enumerate(zip(said, heard)) if a.text != b.text]
    assert differ == [miss.index] and heard[miss.index].text == miss.heard
    assert miss.heard in CONFUSIONS[miss.said.lower()]
    assert [(w.start_s, w.end_s) for w in said] == [(w.start_s, w.end_s) for w in heard]


def test_head_moves_less_than_2_cm_and_2_degrees_from_the_glasses_pose(s4: World) -> None:
    head = cameras.HeadPose(0.7, 0.5, 45.0, 60.0)
    user = make_user(s4, COMMAND, two_looks(s4, 3), [2, 6], seed=5, head=head)
    h = user.head
    assert h.head == head
    np.testing.assert_allclose(h.T_world_device[0] @ h.T_device_rgb, cameras.glasses_pose(head), atol=1e-12)
    assert h.t_us[0] <= user.t_us[0] and h.t_us[-1] >= user.t_us[-1]
    assert 0.0 < h.shift_m().max() <= 0.02 + 1e-12
    assert 0.0 < h.turn_deg().max() <= 2.0 + 1e-9
    assert np.abs(np.diff(h.T_world_device[:, :3, 3], axis=0)).max() < 1e-4  # smooth: < 0.1 mm per ms
    drawn = make_user(s4, COMMAND, two_looks(s4, 3), [2, 6], seed=6).head.head
    drawn.check()


def test_c2_leaves_no_gaze_on_any_object_during_the_word(s4: World) -> None:
    for seed in range(8):
        user = make_user(s4, COMMAND, two_looks(s4, seed), [2, 6], UserOptions(away_looks=(1,), rate_hz=30.0),
                         seed=seed)
        sel = user.look_index == 1
        assert sel.any() and user.gaze_targets[1] == "table"
        assert all(user.gaze_on[i] == "" and user.eye_on[i] == "" for i in np.flatnonzero(sel))
        for oid in s4.object_ids:  # clear of every footprint by more than the tracker error
            centre, _ = s4.object_pose(oid)
            gap = np.linalg.norm(user.gaze_world[sel, :2] - centre[:2], axis=1) - s4.objects[oid].kind.diameter / 2
            assert gap.min() > 0.05, (seed, oid)


def test_c4_puts_the_gaze_on_a_neighbour(s4: World) -> None:
    centres = {o: s4.object_pose(o)[0][:2] for o in s4.object_ids}
    for seed in range(6):
        looks = two_looks(s4, seed)
        user = make_user(s4, COMMAND, looks, [2, 6], UserOptions(pattern="G1", neighbour_looks=(0,)), seed=seed)
        nearest = min((o for o in s4.object_ids if o != looks[0]),
                      key=lambda o: np.linalg.norm(centres[o] - centres[looks[0]]))
        assert user.targets[0].meant == looks[0] and user.gaze_targets[0] == nearest
        sel = np.flatnonzero(user.look_index == 0)
        assert sel.size and np.mean([user.eye_on[i] == nearest for i in sel]) == 1.0
        assert user.gaze_targets[1] == looks[1]


def test_the_same_seed_gives_the_same_user_and_speech_errors_leave_the_gaze(s4: World) -> None:
    looks = two_looks(s4, 2)
    a = make_user(s4, COMMAND, looks, [2, 6], seed=11)
    b = make_user(s4, COMMAND, looks, [2, 6], seed=11)
    c = make_user(s4, COMMAND, looks, [2, 6], UserOptions(misheard_rate=1.0), seed=11)
    d = make_user(s4, COMMAND, looks, [2, 6], seed=12)
    for name in ("t_us", "gaze_world", "yaw", "pitch", "depth_m"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
        np.testing.assert_array_equal(getattr(a, name), getattr(c, name))
    np.testing.assert_array_equal(a.head.T_world_device, b.head.T_world_device)
    assert a.words == b.words and a.patterns == b.patterns and c.misheard is not None
    assert a.head.head != d.head.head


def test_patterns_other_than_g1_show_in_the_window(s4: World) -> None:
    """G2 arrives at the target, G3 leaves it, G4 ends near it; default patterns are a mix of all four."""
    dist = {}
    for pattern in ("G2", "G3", "G4"):
        first, last = [], []
        for seed in range(12):
            user = make_user(s4, COMMAND, two_looks(s4, seed), [(2, 3), 6],
                             UserOptions(pattern=pattern, rate_hz=30.0), seed=seed)
            sel = np.flatnonzero(user.look_index == 0)
            d = np.linalg.norm(user.gaze_world[sel, :2] - user.look_points_world[0, :2], axis=1) * 100.0
            first.append(d[0])
            last.append(d[-1])
        dist[pattern] = (np.median(first), np.median(last))
    assert dist["G2"][0] > 10.0 and dist["G2"][1] < 4.0
    assert dist["G3"][0] < 4.0 and dist["G3"][1] > 5.0
    assert dist["G4"][0] > 10.0 and dist["G4"][1] < 5.0
    mixed = [p for s in range(30) for p in make_user(s4, COMMAND, two_looks(s4, s), [2, 6], seed=s).patterns]
    assert set(mixed) == {"G1", "G2", "G3", "G4"}


def test_a_table_point_look(s4: World) -> None:
    user = make_user(s4, "put it there", ["cup_1", (0.45, -0.30)], [1, 2], UserOptions(pattern="G1"), seed=3)
    assert user.gaze_targets == ("cup_1", "table")
    np.testing.assert_allclose(user.look_points_world[1], [0.45, -0.30, 0.0], atol=1e-12)
    assert math.isclose(user.windows_s[1][0], user.words[2].start_s)


@pytest.mark.parametrize("looks, spans, options, message", [
    (["cup_9"], [1], UserOptions(), "unknown object id 'cup_9'"),
    ([(2.0, 0.0)], [1], UserOptions(), "not on the table"),
    (["cup_1"], [9], UserOptions(), "outside the 3 words"),
    (["cup_1", "cup_2"], [1, 1], UserOptions(), "overlaps"),
    (["cup_1", "cup_2"], [1], UserOptions(), "1 word spans for 2 looks"),
    (["cup_1"], [1], UserOptions(pattern="G5"), "unknown gaze pattern 'G5'"),
    (["cup_1"], [1], UserOptions(away_looks=(1,)), "outside the 1 looks"),
    (["cup_1"], [1], UserOptions(rate_hz=0.0), "rate_hz"),
])
def test_bad_input_raises_a_clear_value_error(s4: World, looks, spans, options, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        make_user(s4, "put it there", looks, spans, options)
