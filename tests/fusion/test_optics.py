"""OPTICS (MinPts = 3, eps = inf): core distances, ordering, and clusters at each density level."""

from __future__ import annotations

import numpy as np
import pytest

from famhri_rt.fusion.optics import NOISE, cluster_levels, extract_clusters, optics


def two_groups() -> np.ndarray:
    a = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    return np.vstack([a, a + 100.0])


def test_needs_min_pts_points() -> None:
    with pytest.raises(ValueError):
        optics(np.zeros((2, 2)), min_pts=3)


def test_core_distance_is_the_second_nearest_other_point() -> None:
    p = np.array([[0.0, 0.0], [1.0, 0.0], [3.0, 0.0], [10.0, 0.0]])
    r = optics(p, 3)
    assert r.core_distance.tolist() == pytest.approx([3.0, 2.0, 3.0, 9.0])


def test_ordering_visits_a_dense_group_before_jumping() -> None:
    r = optics(two_groups(), 3)
    assert sorted(r.order[:4].tolist()) == [0, 1, 2, 3]
    assert np.isinf(r.reachability[r.order[0]])
    jump = r.reachability[r.order[4]]
    assert jump > 100 and np.all(r.reachability[r.order[1:4]] < 2)


def test_cut_between_the_densities_separates_the_groups() -> None:
    labels = extract_clusters(optics(two_groups(), 3), eps_cut=5.0)
    assert len(set(labels[:4])) == 1 and len(set(labels[4:])) == 1 and labels[0] != labels[4]
    assert NOISE not in labels


def test_cut_below_every_core_distance_is_all_noise() -> None:
    assert (extract_clusters(optics(two_groups(), 3), eps_cut=0.5) == NOISE).all()


def test_cut_above_everything_is_one_cluster() -> None:
    labels = extract_clusters(optics(two_groups(), 3), eps_cut=1e6)
    assert len(set(labels)) == 1 and labels[0] != NOISE


def test_isolated_point_is_noise() -> None:
    p = np.vstack([two_groups()[:4], [[50.0, 50.0]]])
    assert extract_clusters(optics(p, 3), eps_cut=5.0)[-1] == NOISE


def test_levels_rows_equal_single_cuts() -> None:
    r = optics(np.random.default_rng(0).normal(size=(20, 2)) * 5, 3)
    levels = np.array([0.5, 1.0, 2.0, 5.0, 50.0])
    rows = cluster_levels(r, levels)
    for lev, row in zip(levels, rows):
        assert (row == extract_clusters(r, float(lev))).all()
