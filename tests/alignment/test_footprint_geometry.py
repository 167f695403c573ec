"""Footprints, windows and their merging."""

from __future__ import annotations

import numpy as np

from famhri_rt.alignment import Rect, footprint, merge_windows, window_around


def test_footprint_sits_half_a_half_width_above_the_box_bottom() -> None:
    f = footprint((100.0, 50.0, 160.0, 150.0))
    assert f.a == 30.0 and f.b == 15.0
    assert f.centre == (130.0, 135.0) and f.contact == (130.0, 150.0)
    assert f.distance(np.array([160.0, 135.0])) == 1.0
    assert f.contains(np.array([130.0, 149.0])) and not f.contains(np.array([130.0, 151.0]))
    assert f.polygon(8).shape == (8, 2)


def test_window_around_is_clipped_and_has_a_floor() -> None:
    r = window_around((10.0, 10.0, 20.0, 20.0), grow=5.0, min_half=100.0, shape=(480, 640))
    assert (r.x0, r.y0, r.x1, r.y1) == (0, 0, 115, 115)
    big = window_around((300.0, 200.0, 400.0, 260.0), grow=2.0, min_half=10.0, shape=(480, 640))
    assert big.width == 200 and big.height == 200


def test_overlapping_windows_merge_disjoint_ones_stay_apart() -> None:
    rects = [Rect(0, 0, 10, 10), Rect(5, 5, 20, 20), Rect(100, 100, 110, 110), Rect(18, 0, 30, 3)]
    out = merge_windows(rects)
    assert sorted((r.x0, r.y0, r.x1, r.y1) for r in out) == [(0, 0, 30, 20), (100, 100, 110, 110)]
    assert merge_windows([Rect(0, 0, 0, 5)]) == []
