"""Minimum enclosing circle: encloses every point, is minimal (brute force), is deterministic."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from famhri_rt.fusion.mec import min_enclosing_circle


def brute_force_radius(p: np.ndarray) -> float:
    """Smallest circle through 1, 2 or 3 of the points that holds all of them."""
    cands = [(q, 0.0) for q in p]
    for a, b in itertools.combinations(p, 2):
        c = (a + b) / 2
        cands.append((c, float(np.linalg.norm(a - c))))
    for a, b, q in itertools.combinations(p, 3):
        (ux, uy), (vx, vy) = b - a, q - a
        d = 2 * (ux * vy - uy * vx)
        if abs(d) < 1e-12:
            continue
        o = a + np.array([(vy * (ux * ux + uy * uy) - uy * (vx * vx + vy * vy)) / d,
                          (ux * (vx * vx + vy * vy) - vx * (ux * ux + uy * uy)) / d])
        cands.append((o, float(np.linalg.norm(a - o))))
    ok = [r for c, r in cands if np.all(np.linalg.norm(p - c, axis=1) <= r * (1 + 1e-9) + 1e-9)]
    return min(ok)


def test_single_point_has_radius_zero() -> None:
    c = min_enclosing_circle(np.array([[3.0, 4.0]]))
    assert c.radius == 0.0 and c.centre.tolist() == [3.0, 4.0]


def test_two_points_give_the_diameter_circle() -> None:
    c = min_enclosing_circle(np.array([[0.0, 0.0], [6.0, 8.0]]))
    assert c.radius == pytest.approx(5.0) and c.centre == pytest.approx([3.0, 4.0])


def test_right_triangle_circle_is_on_the_hypotenuse() -> None:
    c = min_enclosing_circle(np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 3.0]]))
    assert c.radius == pytest.approx(2.5) and c.centre == pytest.approx([2.0, 1.5])


def test_collinear_points() -> None:
    c = min_enclosing_circle(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [5.0, 5.0]]))
    assert c.radius == pytest.approx(np.hypot(5, 5) / 2)


@pytest.mark.parametrize("seed", range(40))
def test_matches_brute_force(seed: int) -> None:
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(int(rng.integers(1, 9)), 2)) * rng.uniform(0.5, 200.0)
    c = min_enclosing_circle(p)
    assert np.all(np.linalg.norm(p - c.centre, axis=1) <= c.radius * (1 + 1e-9) + 1e-9)
    assert c.radius == pytest.approx(brute_force_radius(p), rel=1e-9, abs=1e-9)


def test_deterministic_and_order_independent_radius() -> None:
    p = np.random.default_rng(3).normal(size=(25, 2)) * 30
    a, b = min_enclosing_circle(p), min_enclosing_circle(p)
    assert a.radius == b.radius and a.centre.tolist() == b.centre.tolist()
    assert min_enclosing_circle(p[::-1]).radius == pytest.approx(a.radius)


def test_rejects_empty_input() -> None:
    with pytest.raises(ValueError):
        min_enclosing_circle(np.zeros((0, 2)))
