"""Descriptor matching: Lowe's ratio test and the mutual check."""

from __future__ import annotations

import numpy as np

from famhri_rt.alignment import Features, match_features, ratio_test


def _features(desc: np.ndarray) -> Features:
    pts = np.stack([np.arange(len(desc), dtype=np.float32), np.zeros(len(desc), np.float32)], axis=1)
    return Features(pts, desc.astype(np.float32), (640, 480))


def test_ratio_test_keeps_distinct_nearest_neighbours_only() -> None:
    d1 = np.array([1.0, 7.9, 8.0, 2.0])
    d2 = np.array([10.0, 10.0, 10.0, np.inf])
    assert ratio_test(d1, d2, 0.8).tolist() == [True, True, False, True]


def test_a_unique_descriptor_matches_its_noisy_copy() -> None:
    rng = np.random.default_rng(0)
    robot = rng.normal(size=(50, 32))
    human = robot[[7, 21]] + 0.01 * rng.normal(size=(2, 32))
    m = match_features(_features(human), _features(robot), ratio=0.8)
    assert len(m) == 2
    assert m.robot[:, 0].tolist() == [7.0, 21.0]
    assert np.all(m.ratio < 0.8)


def test_twins_fail_the_ratio_test() -> None:
    """A point whose texture appears on two twins has two equally near neighbours: rejected."""
    rng = np.random.default_rng(1)
    robot = rng.normal(size=(40, 32))
    robot[30] = robot[5] + 1e-3  # the same texture spot on the other twin
    human = robot[[5, 12]] + 0.01 * rng.normal(size=(2, 32))
    m = match_features(_features(human), _features(robot), ratio=0.8)
    assert m.robot[:, 0].tolist() == [12.0]


def test_mutual_check_drops_a_match_that_another_point_claims_better() -> None:
    robot = np.array([[0.0, 0.0], [10.0, 0.0]])
    # both human points are nearest to robot 0; only human 1 is robot 0's nearest
    human = np.array([[2.0, 0.0], [0.5, 0.0]])
    loose = match_features(_features(human), _features(robot), ratio=0.95, mutual=False)
    strict = match_features(_features(human), _features(robot), ratio=0.95, mutual=True)
    assert len(loose) == 2
    assert strict.human[:, 0].tolist() == [1.0]


def test_no_descriptors_no_matches() -> None:
    empty = Features.empty((640, 480))
    some = _features(np.eye(4, 128))
    assert len(match_features(empty, some)) == 0
    assert len(match_features(some, empty)) == 0
