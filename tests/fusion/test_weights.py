"""The weightings: the paper's alpha rule, uniform, linear 0.1 -> 0.49, last gaze."""

from __future__ import annotations

import numpy as np
import pytest

from famhri_rt.fusion.weights import (
    exponential_weights,
    last_weights,
    linear_weights,
    paper_alpha,
    recency_alpha,
    uniform_weights,
    weighted_costs,
    weighted_median,
)


@pytest.mark.parametrize(("n", "alpha"), [(1, 0.1), (2, 0.0), (3, 0.3), (5, 0.5), (6, 0.6), (30, 0.6)])
def test_paper_alpha(n: int, alpha: float) -> None:
    assert paper_alpha(n) == pytest.approx(alpha)


def test_exponential_weights_are_exp_alpha_n_minus_N_normalised() -> None:
    w = exponential_weights(4)
    raw = np.exp(0.4 * (np.arange(4) - 4))
    assert w == pytest.approx(raw / raw.sum()) and w.sum() == pytest.approx(1.0)
    assert np.all(np.diff(w) > 0)  # later samples weigh more


def test_n2_weights_are_uniform() -> None:
    assert exponential_weights(2) == pytest.approx([0.5, 0.5])


def test_uniform_and_last() -> None:
    assert uniform_weights(4) == pytest.approx([0.25] * 4)
    assert last_weights(3).tolist() == [0.0, 0.0, 1.0]


def test_linear_runs_from_0_1_to_0_49_before_normalising() -> None:
    w = linear_weights(5)
    assert w[-1] / w[0] == pytest.approx(0.49 / 0.1) and w.sum() == pytest.approx(1.0)
    assert np.allclose(np.diff(w), np.diff(w)[0])
    assert linear_weights(1).tolist() == [1.0]


def test_weighted_costs_are_weighted_mean_distances() -> None:
    g = np.array([[0.0, 0.0], [10.0, 0.0]])
    c = np.array([[0.0, 0.0], [10.0, 0.0]])
    assert weighted_costs(g, c, np.array([0.25, 0.75])) == pytest.approx([7.5, 2.5])


def test_weighted_median_minimises_the_weighted_distance_sum() -> None:
    g = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0], [100.0, 100.0]])
    w = np.array([1.0, 1.0, 1.0, 0.5])
    m = weighted_median(g, w)
    cost = lambda p: float(np.sum(w * np.linalg.norm(g - p, axis=1)))  # noqa: E731
    rng = np.random.default_rng(0)
    assert all(cost(m) <= cost(m + d) + 1e-6 for d in rng.normal(0, 1.0, (50, 2)))


def test_weighted_median_of_one_point_is_that_point() -> None:
    assert weighted_median(np.array([[3.0, 4.0]]), np.array([1.0])).tolist() == [3.0, 4.0]


@pytest.mark.parametrize(("n", "alpha"), [(2, 0.6), (3, 0.6), (4, 0.4), (5, 0.5), (6, 0.6), (30, 0.6)])
def test_recency_alpha_short_windows_use_short_alpha(n: int, alpha: float) -> None:
    assert recency_alpha(n, short=0.6) == pytest.approx(alpha)
    assert recency_alpha(n) == pytest.approx(paper_alpha(n))


def test_short_alpha_weights() -> None:
    assert exponential_weights(2, short=0.6) == pytest.approx([1 / (1 + np.exp(0.6)), np.exp(0.6) / (1 + np.exp(0.6))])
    assert exponential_weights(2, short=None) == pytest.approx([0.5, 0.5])
