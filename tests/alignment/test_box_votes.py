"""The paper's count: matches from inside the human-view box, counted inside each robot-view detection."""

from __future__ import annotations

import numpy as np

from famhri_rt.alignment import Candidate, Matches, Target, count_box_votes


def _matches(pairs: list[tuple[tuple[float, float], tuple[float, float]]]) -> Matches:
    h = np.array([p[0] for p in pairs], dtype=float)
    r = np.array([p[1] for p in pairs], dtype=float)
    return Matches(h, r, np.zeros(len(pairs)))


def test_votes_count_matches_from_the_box_into_each_detection() -> None:
    target = Target((100.0, 100.0, 150.0, 160.0))
    cands = [Candidate("cup_1", (10.0, 10.0, 60.0, 80.0)), Candidate("cup_2", (200.0, 10.0, 260.0, 80.0))]
    m = _matches([
        ((120, 120), (30, 40)), ((125, 130), (35, 50)), ((140, 150), (210, 20)),  # from the box: 2 + 1
        ((10, 10), (30, 40)),  # starts outside the human box: no vote
        ((130, 130), (500, 500)),  # lands on no detection
    ])
    v = count_box_votes(m, target, cands)
    assert v.votes == (2, 1)
    assert v.on_target == 4 and v.total == 3


def test_a_point_in_two_boxes_votes_for_the_smaller() -> None:
    target = Target((0.0, 0.0, 10.0, 10.0))
    cands = [Candidate("plate_1", (0.0, 0.0, 200.0, 200.0)), Candidate("fruit_1", (50.0, 50.0, 80.0, 80.0))]
    v = count_box_votes(_matches([((5, 5), (60, 60)), ((5, 5), (150, 150))]), target, cands)
    assert v.votes == (1, 1)


def test_masks_are_used_when_given() -> None:
    human_mask = np.zeros((50, 50), bool)
    human_mask[10:20, 10:20] = True
    robot_mask = np.zeros((50, 50), bool)
    robot_mask[30:40, 30:40] = True
    target = Target((0.0, 0.0, 50.0, 50.0), human_mask)
    cands = [Candidate("a", (0.0, 0.0, 50.0, 50.0), robot_mask), Candidate("b", (0.0, 0.0, 25.0, 25.0))]
    m = _matches([((15.5, 15.5), (35.5, 35.5)), ((2, 2), (35.5, 35.5)), ((15, 15), (5, 5))])
    v = count_box_votes(m, target, cands)
    assert v.on_target == 2  # (2, 2) is in the box but off the mask
    assert v.votes == (1, 1)  # (5, 5) is in a's box but off its mask, and in b's box


def test_no_matches_or_no_candidates_give_zero_votes() -> None:
    target = Target((0.0, 0.0, 10.0, 10.0))
    assert count_box_votes(Matches.empty(), target, [Candidate("a", (0, 0, 5, 5))]).votes == (0,)
    assert count_box_votes(_matches([((1, 1), (1, 1))]), target, []).votes == ()
