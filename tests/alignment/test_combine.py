"""The combined decision: the plane separates twins, votes break ties, near ties are weak."""

from __future__ import annotations

import pytest

from famhri_rt.alignment import (
    AlignmentParams,
    BoxVotes,
    MatchPass,
    PlaneEvidence,
    combine,
)

IDS = ("cup_1", "cup_2")
P = AlignmentParams()


def test_a_trusted_plane_decides_between_twins() -> None:
    c = combine(IDS, PlaneEvidence((0.0, 0.0), (0.3, 3.5)), True, "", BoxVotes((0, 0), 0), P)
    assert c.index == 0 and c.decided_by == "plane" and not c.weak_reason
    assert c.posterior[0] > 0.99


def test_votes_for_the_wrong_twin_do_not_outvote_the_plane() -> None:
    c = combine(IDS, PlaneEvidence((0.0, 0.0), (3.9, 0.45)), True, "", BoxVotes((36, 2), 38), P)
    assert IDS[c.index] == "cup_2" and c.decided_by == "plane"


def test_agreeing_votes_are_reported() -> None:
    c = combine(IDS, PlaneEvidence((0.0, 0.0), (0.2, 2.8)), True, "", BoxVotes((5, 0), 5), P)
    assert c.index == 0 and c.decided_by == "plane+votes"


def test_without_a_plane_votes_break_the_tie_but_stay_weak() -> None:
    c = combine(IDS, None, False, "5 plane inliers (< 12)", BoxVotes((4, 1), 5), P)
    assert c.index == 0 and c.decided_by == "votes"
    assert "near tie" in c.weak_reason


def test_no_evidence_is_weak_with_both_reasons() -> None:
    c = combine(IDS, None, False, "no matches", BoxVotes((0, 0), 0), P)
    assert c.decided_by == "none" and c.posterior == (0.5, 0.5)
    assert "no usable evidence" in c.weak_reason and "no matches" in c.weak_reason


def test_a_footprint_mapped_near_no_candidate_carries_no_weight() -> None:
    """The outlier floor: a wrong plane that lands far from every candidate leaves the posterior flat."""
    c = combine(IDS, PlaneEvidence((0.0, 0.0), (9.0, 10.0)), True, "", BoxVotes((0, 0), 0), P)
    assert abs(c.posterior[0] - 0.5) < 0.01 and c.weak_reason


def test_nine_pawns_do_not_dilute_a_clear_plane() -> None:
    ids = tuple(f"pawn_{k}" for k in range(1, 10))
    d = (12.0, 10.0, 11.0, 0.2, 10.0, 13.0, 14.0, 20.0, 10.5)
    c = combine(ids, PlaneEvidence((0.0, 0.0), d), True, "", BoxVotes((0,) * 9, 0), P)
    assert ids[c.index] == "pawn_4" and c.posterior[c.index] > 0.95 and not c.weak_reason


def test_parameters_are_checked() -> None:
    with pytest.raises(ValueError):
        MatchPass(robot_scale=0.5, human_scale=1.0, human_min_half=160.0, tilts=(0.0,))
    with pytest.raises(ValueError):
        AlignmentParams(vote_odds=0.5)
