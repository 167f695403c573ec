"""The looked-at point of a place: a fixation's samples, else the settled end of the window, never the saccade."""

from __future__ import annotations

import numpy as np

from famhri_rt.fusion import FusionParams, place_point
from famhri_rt.fusion.place_point import settled_tail

PARAMS = FusionParams().with_scale(10.0)  # 10 px per cm


def test_no_sample_gives_no_point() -> None:
    assert place_point(np.zeros((0, 2)), PARAMS) is None


def test_samples_still_on_the_saccade_are_left_out() -> None:
    """Four samples at 10 Hz: two on the way from the previous target (60 and 25 cm off), two settled."""
    target = np.array([400.0, 300.0])
    gaze = np.array([target + [600, 0], target + [250, 10], target + [3, -2], target + [-2, 4]])
    p = place_point(gaze, PARAMS)
    assert p is not None and p.how == "settled_tail" and (p.start, p.stop) == (2, 4)
    assert np.linalg.norm(p.uv - target) < 5.0
    mean = gaze.mean(axis=0)
    assert np.linalg.norm(mean - target) > 100.0  # what averaging would have given


def test_the_longest_fixation_wins_over_a_short_late_glance() -> None:
    rng = np.random.default_rng(3)
    a, b = np.array([200.0, 200.0]), np.array([700.0, 420.0])
    gaze = np.vstack([a + rng.normal(0, 3, (8, 2)), b + rng.normal(0, 3, (3, 2))])
    p = place_point(gaze, PARAMS)
    assert p is not None and p.how == "fixation" and p.samples >= 7
    assert np.linalg.norm(p.uv - a) < 5.0


def test_a_tail_spread_wider_than_the_fixation_bound_keeps_only_the_last_sample() -> None:
    gaze = np.array([[0.0, 0.0], [300.0, 0.0], [600.0, 0.0]])
    assert settled_tail(gaze, PARAMS) == 2
    p = place_point(gaze, PARAMS)
    assert p is not None and p.samples == 1 and np.allclose(p.uv, [600.0, 0.0])
