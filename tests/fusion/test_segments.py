"""Time-contiguous segments: runs of one cluster label, at least min_len samples, noise breaks them."""

from __future__ import annotations

import numpy as np

from famhri_rt.fusion.optics import NOISE
from famhri_rt.fusion.segments import Segment, contiguous_segments


def test_runs_of_one_label() -> None:
    labels = np.array([0, 0, 0, 1, 1, 1, 1])
    assert contiguous_segments(labels, 3) == [Segment(0, 0, 3), Segment(1, 3, 7)]


def test_short_runs_are_dropped() -> None:
    assert contiguous_segments(np.array([0, 0, 1, 1, 1]), 3) == [Segment(1, 2, 5)]


def test_a_return_visit_is_a_separate_segment() -> None:
    labels = np.array([0, 0, 0, 1, 1, 1, 0, 0, 0])
    segs = contiguous_segments(labels, 3)
    assert [(s.label, s.start, s.stop) for s in segs] == [(0, 0, 3), (1, 3, 6), (0, 6, 9)]


def test_noise_breaks_a_run_and_is_never_a_segment() -> None:
    labels = np.array([0, 0, NOISE, 0, 0, 0, NOISE, NOISE, NOISE])
    assert contiguous_segments(labels, 3) == [Segment(0, 3, 6)]


def test_segment_length_and_indices() -> None:
    s = Segment(2, 4, 9)
    assert s.length == 5 and s.indices().tolist() == [4, 5, 6, 7, 8]


def test_several_clusterings_give_their_distinct_runs() -> None:
    rows = np.array([[0, 0, 0, 0, 0, 0], [0, 0, 0, 1, 1, 1], [0, 0, 0, 1, 1, NOISE]])
    segs = contiguous_segments(rows, 3)
    assert [(s.start, s.stop) for s in segs] == [(0, 3), (0, 6), (3, 6)]


def test_empty_labels() -> None:
    assert contiguous_segments(np.zeros(0, dtype=int), 3) == []
