"""Distances from points to boxes and mask polygons: 0 inside, Euclidean to the boundary outside."""

from __future__ import annotations

import numpy as np
import pytest

from famhri_rt.fusion.geometry2d import (
    box_centre,
    pairwise_distances,
    point_box_distance,
    point_in_polygon,
    point_polygon_distance,
)

SQUARE = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
#: An L shape: the square minus its upper-right quarter (concave).
ELL = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 5.0], [5.0, 5.0], [5.0, 10.0], [0.0, 10.0]])


def test_box_centre_is_the_midpoint() -> None:
    assert box_centre(np.array([10.0, 20.0, 30.0, 60.0])) == pytest.approx([20.0, 40.0])


@pytest.mark.parametrize(
    ("point", "expected"),
    [((5, 5), 0.0), ((0, 0), 0.0), ((13, 5), 3.0), ((5, -4), 4.0), ((13, 14), 5.0)],
)
def test_point_box_distance_inside_zero_outside_euclidean(point, expected) -> None:
    assert float(point_box_distance(np.array(point, float), np.array([0, 0, 10, 10.0]))) == pytest.approx(expected)


def test_point_box_distance_vectorised() -> None:
    d = point_box_distance(np.array([[5.0, 5.0], [13.0, 5.0]]), np.array([0, 0, 10, 10.0]))
    assert d.shape == (2,) and d.tolist() == pytest.approx([0.0, 3.0])


def test_polygon_distance_is_zero_inside_and_on_the_boundary() -> None:
    assert float(point_polygon_distance(np.array([5.0, 5.0]), SQUARE)) == 0.0
    assert float(point_polygon_distance(np.array([10.0, 5.0]), SQUARE)) == pytest.approx(0.0)


def test_polygon_distance_outside_is_distance_to_the_nearest_edge() -> None:
    assert float(point_polygon_distance(np.array([13.0, 5.0]), SQUARE)) == pytest.approx(3.0)
    assert float(point_polygon_distance(np.array([13.0, 14.0]), SQUARE)) == pytest.approx(5.0)


def test_concave_mask_notch_is_outside_although_inside_the_box() -> None:
    p = np.array([8.0, 8.0])  # in the missing quarter of the L
    assert not point_in_polygon(p, ELL)[0]
    assert float(point_polygon_distance(p, ELL)) == pytest.approx(3.0)  # to the inner corner edges
    assert float(point_box_distance(p, np.array([0, 0, 10, 10.0]))) == 0.0


def test_polygon_orientation_does_not_matter() -> None:
    pts = np.array([[5.0, 5.0], [13.0, 5.0], [-2.0, -2.0]])
    assert point_polygon_distance(pts, SQUARE) == pytest.approx(point_polygon_distance(pts, SQUARE[::-1]))


def test_polygon_needs_three_vertices() -> None:
    with pytest.raises(ValueError):
        point_polygon_distance(np.array([0.0, 0.0]), SQUARE[:2])


def test_pairwise_distances_symmetric_zero_diagonal() -> None:
    p = np.array([[0.0, 0.0], [3.0, 4.0], [6.0, 8.0]])
    d = pairwise_distances(p)
    assert d == pytest.approx(d.T) and np.diag(d).tolist() == [0, 0, 0] and d[0, 2] == pytest.approx(10.0)
