"""The combined decision: a real render pair at 90 degrees, weak evidence, and inputs that must not raise."""

from __future__ import annotations

import numpy as np
import pytest

from famhri_rt.alignment import (
    AlignmentParams,
    AlignmentResult,
    Candidate,
    InputError,
    LightGlueBackend,
    MatcherBackend,
    OrbBackend,
    SiftBackend,
    Target,
    align,
    robot_features,
)
from famhri_rt.alignment.errors import BackendUnavailable


def _cands(pair, category: str) -> list[Candidate]:  # type: ignore[no-untyped-def]
    return [Candidate(d.id, d.box, d.mask) for d in pair.robot.values() if d.category == category]


@pytest.mark.parametrize("referred", ["cup_1", "cup_2", "plate_1"])
def test_the_right_twin_is_chosen_at_90_degrees(sim_pair_90, referred: str) -> None:  # type: ignore[no-untyped-def]
    det = sim_pair_90.human[referred]
    res = align(sim_pair_90.human_rgb, sim_pair_90.robot_rgb, Target(det.box, det.mask),
                _cands(sim_pair_90, det.category))
    assert res.object_id == referred
    assert res.plane_ok and res.plane_choice == referred
    assert res.decided_by in ("plane", "plane+votes")
    assert not res.weak and res.confidence > 0.9
    assert 0.0 <= res.confidence <= 1.0 and abs(sum(res.posterior) - 1.0) < 1e-9


def test_precomputed_robot_features_give_the_same_answer(sim_pair_90) -> None:  # type: ignore[no-untyped-def]
    feats = robot_features(sim_pair_90.robot_rgb)
    det = sim_pair_90.human["fruit_2"]
    res = align(sim_pair_90.human_rgb, sim_pair_90.robot_rgb, Target(det.box, det.mask),
                _cands(sim_pair_90, "fruit"), robot_feats=feats)
    assert res.object_id == "fruit_2" and not res.weak


def test_blank_images_give_a_weak_answer_with_a_reason() -> None:
    human = np.full((1408, 1408, 3), 128, np.uint8)
    robot = np.full((720, 1280, 3), 128, np.uint8)
    cands = [Candidate("cup_1", (300.0, 200.0, 370.0, 300.0)), Candidate("cup_2", (900.0, 340.0, 970.0, 440.0))]
    res = align(human, robot, Target((600.0, 500.0, 650.0, 560.0)), cands)
    assert res.weak and res.reason
    assert "no usable evidence" in res.reason and not res.plane_ok
    assert res.object_id in ("cup_1", "cup_2") and res.confidence <= 0.5 + 1e-9
    assert res.decided_by == "none"


def test_textured_background_but_identical_twins_and_no_plane_is_weak(texture) -> None:  # type: ignore[no-untyped-def]
    """A textureless target and no shared table: nothing to tell the twins apart."""
    human = np.full((600, 600), 90, np.uint8)
    robot = np.dstack([texture] * 3)
    cands = [Candidate("a", (100.0, 100.0, 160.0, 180.0)), Candidate("b", (400.0, 100.0, 460.0, 180.0))]
    res = align(human, robot, Target((250.0, 250.0, 300.0, 320.0)), cands)
    assert res.weak and res.plane_ok is False


def test_empty_inputs_never_raise() -> None:
    img = np.zeros((100, 100, 3), np.uint8)
    none = align(img, img, Target((0, 0, 10, 10)), [])
    assert none.object_id is None and none.weak and "no robot-view candidate" in none.reason
    one = align(img, img, Target((0, 0, 10, 10)), [Candidate("only", (0, 0, 5, 5))])
    assert one.object_id == "only" and one.decided_by == "only_candidate" and not one.weak
    two = [Candidate("a", (0, 0, 5, 5)), Candidate("b", (50, 50, 60, 60))]
    empty = align(np.zeros((0, 0, 3), np.uint8), img, Target((0, 0, 10, 10)), two)
    assert empty.weak and "empty" in empty.reason
    tiny = align(np.zeros((8, 8), np.uint8), np.zeros((8, 8), np.uint8), Target((0, 0, 0, 0)), two)
    assert tiny.weak
    assert isinstance(tiny, AlignmentResult) and isinstance(tiny.to_dict(), dict)


def test_malformed_inputs_raise_input_error() -> None:
    with pytest.raises(InputError):
        Target((1.0, 2.0, 3.0))  # type: ignore[arg-type]
    with pytest.raises(InputError):
        Candidate("a", (0, 0, 1, 1), np.zeros((2, 2, 2), bool))
    with pytest.raises(ValueError):
        AlignmentParams(passes=())


def test_backends_follow_the_protocol_and_learned_ones_need_local_weights(tmp_path) -> None:  # type: ignore[no-untyped-def]
    assert isinstance(SiftBackend(), MatcherBackend) and isinstance(OrbBackend(), MatcherBackend)
    with pytest.raises(BackendUnavailable):
        LightGlueBackend(tmp_path / "aliked.onnx", tmp_path / "lightglue.onnx")
