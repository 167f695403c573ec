"""The prepared robot view: the same answers as the one-shot call, its window lookup, and its guards."""

from __future__ import annotations

import numpy as np
import pytest

from famhri_rt.alignment import (
    AlignmentParams,
    Candidate,
    InputError,
    OrbBackend,
    PreparedRobotView,
    Rect,
    Target,
    align,
    prepare_robot_view,
    robot_windows,
)
from famhri_rt.alignment.align import _in_windows


def _cands(pair, category: str) -> list[Candidate]:  # type: ignore[no-untyped-def]
    return [Candidate(d.id, d.box, d.mask) for d in pair.robot.values() if d.category == category]


@pytest.fixture(scope="module")
def view(sim_pair_90) -> PreparedRobotView:  # type: ignore[no-untyped-def]
    return prepare_robot_view(sim_pair_90.robot_rgb)


@pytest.mark.parametrize("referred", ["cup_2", "plate_1", "fruit_1"])
def test_a_prepared_view_gives_the_one_shot_answer(sim_pair_90, view: PreparedRobotView, referred: str) -> None:  # type: ignore[no-untyped-def]
    det = sim_pair_90.human[referred]
    target, cands = Target(det.box, det.mask), _cands(sim_pair_90, det.category)
    one_shot = align(sim_pair_90.human_rgb, sim_pair_90.robot_rgb, target, cands)
    fast = align(sim_pair_90.human_rgb, view, target, cands)
    assert fast.object_id == one_shot.object_id == referred
    assert fast.plane_ok and one_shot.plane_ok and not fast.weak
    assert fast.mapped_footprint is not None and one_shot.mapped_footprint is not None
    # the view's features come from the whole frame, the one-shot's from its windows: a few keypoints
    # near the window borders differ, the plane they give does not
    assert np.hypot(*np.subtract(fast.mapped_footprint, one_shot.mapped_footprint)) < 3.0  # robot px


def test_the_window_lookup_keeps_exactly_the_keypoints_inside(sim_pair_90, view: PreparedRobotView) -> None:  # type: ignore[no-untyped-def]
    params = AlignmentParams()
    for k, mp in enumerate(params.passes):
        rects = robot_windows(view.shape, _cands(sim_pair_90, "cup"), mp)
        every = view.pass_features(k)
        got = view.features_in(k, rects)
        want = every.subset(_in_windows(every.points, rects))
        assert len(got) == len(want) > 0
        assert sorted(map(tuple, got.points.tolist())) == sorted(map(tuple, want.points.tolist()))
        assert view.features_in(k, rects) is got  # kept for the next target of the category


def test_a_lazy_view_computes_a_pass_only_when_asked(sim_pair_90) -> None:  # type: ignore[no-untyped-def]
    lazy = prepare_robot_view(sim_pair_90.robot_rgb, eager=False)
    assert not lazy._sets
    det = sim_pair_90.human["cup_2"]
    res = align(sim_pair_90.human_rgb, lazy, Target(det.box, det.mask), _cands(sim_pair_90, "cup"))
    assert res.object_id == "cup_2" and res.plane_ok
    pass_1 = lazy.params.passes[0]
    assert {(scale, dense) for scale, dense, _ in lazy._sets} == {(pass_1.robot_scale, pass_1.dense)}  # the dense one never ran


def test_a_view_refuses_other_params_or_backend(sim_pair_90, view: PreparedRobotView) -> None:  # type: ignore[no-untyped-def]
    det = sim_pair_90.human["cup_1"]
    target, cands = Target(det.box, det.mask), _cands(sim_pair_90, "cup")
    with pytest.raises(InputError, match="AlignmentParams"):
        align(sim_pair_90.human_rgb, view, target, cands, AlignmentParams(min_inliers=20))
    with pytest.raises(InputError, match="backend"):
        align(sim_pair_90.human_rgb, view, target, cands, backend=OrbBackend())
    with pytest.raises(InputError, match="pass 5"):
        view.features_in(5, [Rect(0, 0, 10, 10)])


def test_an_empty_frame_gives_a_weak_answer() -> None:
    empty = prepare_robot_view(np.zeros((0, 0, 3), np.uint8))
    img = np.zeros((100, 100, 3), np.uint8)
    two = [Candidate("a", (0, 0, 5, 5)), Candidate("b", (50, 50, 60, 60))]
    res = align(img, empty, Target((0, 0, 10, 10)), two)
    assert res.weak and "empty" in res.reason
    with pytest.raises(InputError):
        prepare_robot_view(np.zeros((4, 4, 2), np.uint8))
