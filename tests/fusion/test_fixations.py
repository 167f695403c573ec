"""Fixations: OPTICS clusters at any density level, time-contiguous, MEC within the gaze-error bound."""

from __future__ import annotations

import numpy as np
import pytest

from fusion_helpers import around, line, square
from famhri_rt.fusion import FusionParams, choose_fixation, find_fixations
from famhri_rt.fusion.fixations import passing_through


def test_a_steady_fixation_is_one_fixation_over_the_window() -> None:
    g = around(np.random.default_rng(0), (100.0, 300.0), 20)
    fixes = find_fixations(g, FusionParams())
    assert len(fixes) == 1
    assert (fixes[0].segment.start, fixes[0].segment.stop) == (0, 20)
    assert fixes[0].centre == pytest.approx([100.0, 300.0], abs=6.0)


def test_a_sweep_is_no_fixation() -> None:
    assert find_fixations(line((100.0, 300.0), (580.0, 300.0), 20), FusionParams()) == []


def test_fewer_than_three_points_have_no_fixation() -> None:
    assert find_fixations(np.array([[0.0, 0.0], [1.0, 1.0]]), FusionParams()) == []


def test_a_fixation_chained_to_a_slow_sweep_is_still_found() -> None:
    """At coarse levels fixation and sweep are one cluster (MEC too big); at a finer one the fixation stands."""
    rng = np.random.default_rng(1)
    g = np.vstack([around(rng, (100.0, 300.0), 15, sigma=3.0), line((120.0, 300.0), (400.0, 300.0), 15)])
    fixes = find_fixations(g, FusionParams())
    first = fixes[0]
    assert first.segment.start == 0 and 15 <= first.segment.stop <= 17
    assert first.centre == pytest.approx([100.0, 300.0], abs=15.0)


def test_dispersion_bound_scales_with_px_per_cm() -> None:
    """Eight samples on a 30 px circle, visited in alternating order: valid at 16 px/cm (bound 45 px),
    not at 8 px/cm (bound 22.6 px)."""
    ang = np.deg2rad([0, 180, 45, 225, 90, 270, 135, 315])
    g = 200.0 + 30.0 * np.stack([np.cos(ang), np.sin(ang)], axis=1)
    wide = find_fixations(g, FusionParams(px_per_cm=16.0))
    assert len(wide) == 1 and wide[0].circle.radius == pytest.approx(30.0)
    assert find_fixations(g, FusionParams(px_per_cm=8.0)) == []


def test_two_visits_are_two_fixations_in_time_order() -> None:
    rng = np.random.default_rng(2)
    g = np.vstack([around(rng, (100.0, 300.0), 10), around(rng, (340.0, 300.0), 6)])
    fixes = find_fixations(g, FusionParams())
    assert [(f.segment.start, f.segment.stop) for f in fixes] == [(0, 10), (10, 16)]


def test_choose_longest_or_latest(row) -> None:
    rng = np.random.default_rng(3)
    g = np.vstack([around(rng, (100.0, 300.0), 10), around(rng, (340.0, 300.0), 6)])
    fixes = find_fixations(g, FusionParams())
    assert choose_fixation(fixes, row, FusionParams()).segment.start == 0
    assert choose_fixation(fixes, row, FusionParams(segment_choice="latest")).segment.start == 10


def test_equal_lengths_go_to_the_latest(row) -> None:
    rng = np.random.default_rng(4)
    g = np.vstack([around(rng, (100.0, 300.0), 6), around(rng, (340.0, 300.0), 6)])
    fix = choose_fixation(find_fixations(g, FusionParams()), row, FusionParams())
    assert fix.segment.start == 6


def test_a_fixation_off_every_candidate_does_not_count() -> None:
    """A long look at something else (900, 300) loses to a shorter look at a candidate."""
    cands = [square("a", 100.0, 300.0), square("b", 340.0, 300.0)]
    rng = np.random.default_rng(5)
    g = np.vstack([around(rng, (900.0, 300.0), 12), around(rng, (340.0, 300.0), 7)])
    fix = choose_fixation(find_fixations(g, FusionParams()), cands, FusionParams())
    assert fix is not None and fix.centre == pytest.approx([340.0, 300.0], abs=8.0)
    only_far = around(rng, (900.0, 300.0), 12)
    assert choose_fixation(find_fixations(only_far, FusionParams()), cands, FusionParams()) is None


def test_a_fixation_holds_a_third_of_the_window() -> None:
    """A 4-sample dwell in a 30-sample window (a pause of a sweep at 90 Hz, 44 ms) is no fixation;
    the paper's bare 3-sample minimum (share 0) takes it."""
    rng = np.random.default_rng(6)
    g = np.vstack([line((0.0, 300.0), (200.0, 300.0), 13), around(rng, (300.0, 300.0), 4, sigma=2.0),
                   line((400.0, 300.0), (700.0, 300.0), 13)])
    assert find_fixations(g, FusionParams(drop_passing=False)) == []
    bare = find_fixations(g, FusionParams(fixation_min_share=0.0, drop_passing=False))
    assert [(f.segment.start, f.segment.stop) for f in bare] == [(13, 17)]
    assert FusionParams().min_fixation_samples(6) == 3 and FusionParams().min_fixation_samples(54) == 18


def test_a_pause_the_gaze_passes_through_is_dropped() -> None:
    """Sweep a -> pause (12 samples) -> on in the same direction: a pause on the way. Coming back
    the way it came, the same dwell is a look at the object and stays."""
    rng = np.random.default_rng(7)
    dwell = around(rng, (340.0, 300.0), 12, sigma=2.0)
    through = np.vstack([line((0.0, 300.0), (250.0, 300.0), 8), dwell, line((430.0, 300.0), (700.0, 300.0), 8)])
    back = np.vstack([line((0.0, 300.0), (250.0, 300.0), 8), dwell, line((250.0, 300.0), (0.0, 300.0), 8)])
    assert find_fixations(through, FusionParams()) == []
    kept = find_fixations(through, FusionParams(drop_passing=False))
    assert len(kept) == 1 and passing_through(kept[0], through, FusionParams().fixation_radius_px)
    assert [(f.segment.start, f.segment.stop) for f in find_fixations(back, FusionParams())] == [(8, 20)]


def test_a_fixation_at_either_end_of_the_window_never_passes() -> None:
    rng = np.random.default_rng(8)
    g = np.vstack([around(rng, (100.0, 300.0), 10, sigma=2.0), line((160.0, 300.0), (600.0, 300.0), 10)])
    fixes = find_fixations(g, FusionParams())
    assert fixes and fixes[0].segment.start == 0


def test_the_dispersion_bound_grows_slowly_with_the_segment() -> None:
    p = FusionParams(px_per_cm=10.0)
    assert p.fixation_limit_px(3) == pytest.approx(28.2) and p.fixation_limit_px(7) == pytest.approx(28.2)
    assert p.fixation_limit_px(54) == pytest.approx(10.0 * (1.58 + 0.62 * np.sqrt(2 * np.log(54))))
    assert FusionParams(px_per_cm=10.0, grow_with_samples=False).fixation_limit_px(54) == pytest.approx(28.2)


def test_a_long_noisy_fixation_fits_the_grown_bound() -> None:
    """40 samples of white noise of the paper's error (1.58 cm mean, 1.26 cm per axis at 10 px/cm):
    the farthest sample lies beyond the fixed 2.82 cm, within the grown bound."""
    g = around(np.random.default_rng(2), (300.0, 300.0), 40, sigma=12.6)  # MEC radius 31.3 px
    p = FusionParams(px_per_cm=10.0)
    fixes = find_fixations(g, p)
    assert len(fixes) == 1 and fixes[0].segment.length == 40
    fixed = find_fixations(g, FusionParams(px_per_cm=10.0, grow_with_samples=False))
    assert not fixed or max(f.segment.length for f in fixed) < fixes[0].segment.length
