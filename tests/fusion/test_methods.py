"""Each filter by name, and what defines it (the paper's ablation baselines)."""

from __future__ import annotations

import numpy as np
import pytest

from fusion_helpers import around, line
from famhri_rt.fusion import FusionParams, UnknownMethodError, method_names, run_method

A, B, C = (100.0, 300.0), (340.0, 300.0), (580.0, 300.0)


def pts(*centres: tuple[float, float]) -> np.ndarray:
    return np.array(centres, dtype=float)


def test_names_in_the_papers_order() -> None:
    assert method_names() == ["uniform", "linear", "optics", "last", "no_optics", "full"]


def test_unknown_method_is_a_clear_error(row) -> None:
    with pytest.raises(UnknownMethodError, match="choose one of"):
        run_method("median", pts(A), row)


def test_last_looks_only_at_the_last_sample(row) -> None:
    assert run_method("last", pts(A, A, A, A, B), row).index == 1


def test_uniform_counts_every_sample_alike(row) -> None:
    assert run_method("uniform", pts(A, A, A, A, B), row).index == 0
    assert run_method("uniform", pts(B, A, A, A, A), row).index == 0


def test_linear_leans_late_but_less_than_the_exponential(row) -> None:
    g = pts(A, A, A, A, A, B, B)
    assert run_method("linear", g, row).index == 0  # 1.15 of weight on A against 0.92 on B
    assert run_method("no_optics", g, row).index == 1  # alpha = 0.6: the last samples dominate
    assert run_method("uniform", g, row).index == 0


def test_optics_alone_answers_only_with_a_valid_fixation(row) -> None:
    rng = np.random.default_rng(0)
    assert run_method("optics", around(rng, B, 8), row).index == 1
    sweep = line(A, C, 8)
    assert run_method("optics", sweep, row).index is None
    assert run_method("optics", pts(B, B), row).index is None  # N < MinPts
    assert run_method("optics", sweep, row).rule == "none"


def test_full_uses_the_fixation_where_recency_would_follow_the_sweep(row) -> None:
    """G3: fixate a, then sweep away onto c; the fixation decides."""
    rng = np.random.default_rng(1)
    g = np.vstack([around(rng, A, 10), line((160.0, 300.0), C, 4)])
    full = run_method("full", g, row)
    assert full.index == 0 and full.rule == "fixation"
    assert run_method("no_optics", g, row).index == 2


def test_full_falls_back_to_the_recency_weighted_distance_on_a_sweep(row) -> None:
    """G4: a sweep from a that ends on c: no fixation, the late samples decide."""
    g = line(A, (600.0, 300.0), 7)
    full = run_method("full", g, row)
    assert full.rule == "weighted" and full.index == run_method("no_optics", g, row).index == 2


def test_n1_every_method_but_optics_takes_the_nearest_centre(row) -> None:
    g = pts((330.0, 310.0))
    for name in ("uniform", "linear", "last", "no_optics", "full"):
        assert run_method(name, g, row).index == 1, name
    assert run_method("optics", g, row).index is None


@pytest.mark.parametrize("seed", range(10))
def test_n2_full_is_the_recency_weighted_sum_with_alpha_0_6(row, seed: int) -> None:
    g = np.random.default_rng(seed).uniform([0.0, 200.0], [700.0, 400.0], (2, 2))
    full = run_method("full", g, row)
    w = np.exp(0.6 * (np.arange(2) - 2))
    w /= w.sum()
    expected = np.linalg.norm(g[None, :, :] - np.array([A, B, C])[:, None, :], axis=2) @ w
    assert full.rule == "weighted" and full.costs == pytest.approx(expected)
    assert full.index == int(np.argmin(expected))


@pytest.mark.parametrize("seed", range(10))
def test_n2_with_the_papers_alpha_is_the_unweighted_sum(row, seed: int) -> None:
    g = np.random.default_rng(seed).uniform([0.0, 200.0], [700.0, 400.0], (2, 2))
    paper = FusionParams(short_alpha=None)
    full, uni = run_method("full", g, row, paper), run_method("uniform", g, row, paper)
    assert full.index == uni.index and full.costs == pytest.approx(uni.costs)


def test_n2_sweep_from_a_look_alike_goes_to_where_it_arrives(row) -> None:
    """G4 in two samples: the first on candidate a (the sweep's start), the last near b.
    Unweighted (the paper's alpha = 0) the two distance sums tie up to the landing error;
    the recency factor breaks the tie towards the arrival."""
    g = pts(A, (352.0, 306.0))
    assert run_method("full", g, row).index == 1
    assert run_method("full", g, row, FusionParams(short_alpha=None)).index == 0


def test_n2_gaze_leaving_the_target_keeps_it_until_most_of_the_way(row) -> None:
    """G3 in two samples: on b, then on the way to c; b wins while the last sample has gone
    less than 77 % of the way (1 + e^0.6) / (2 e^0.6)."""
    assert run_method("full", pts(B, (340.0 + 0.70 * 240.0, 300.0)), row).index == 1
    assert run_method("full", pts(B, (340.0 + 0.85 * 240.0, 300.0)), row).index == 2


def test_n2_tie_goes_to_the_first_candidate(row) -> None:
    mid = ((A[0] + B[0]) / 2, 300.0)
    assert run_method("full", pts(mid, mid), row).index == 0


def test_n3_compact_window_is_a_fixation(row) -> None:
    res = run_method("full", pts((338.0, 300.0), (342.0, 302.0), (340.0, 297.0)), row)
    assert res.rule == "fixation" and res.index == 1


def test_n3_spread_window_uses_alpha_0_6(row) -> None:
    res = run_method("full", pts(A, B, B), row)
    assert res.rule == "weighted" and res.index == 1
    w = np.exp(0.6 * (np.arange(3) - 3))
    w /= w.sum()
    assert res.costs[0] == pytest.approx(240.0 * (w[1] + w[2]))
    paper = run_method("full", pts(A, B, B), row, FusionParams(short_alpha=None))
    w = np.exp(0.3 * (np.arange(3) - 3))
    w /= w.sum()
    assert paper.costs[0] == pytest.approx(240.0 * (w[1] + w[2]))


def test_n3_sweep_over_a_look_alike_goes_to_the_arrival(row) -> None:
    """G4 in three samples: far, on a (a pause of the sweep), on b. The paper's alpha = 0.3
    gives a (the middle sample weighs as much as the last); 0.6 gives b."""
    g = pts((-150.0, 300.0), (105.0, 304.0), (343.0, 298.0))
    assert run_method("full", g, row).index == 1
    assert run_method("full", g, row, FusionParams(short_alpha=None)).index == 0


def test_long_windows_keep_the_papers_alpha(row) -> None:
    g = np.random.default_rng(3).uniform([0.0, 200.0], [700.0, 400.0], (5, 2))
    a = run_method("no_optics", g, row)
    b = run_method("no_optics", g, row, FusionParams(short_alpha=None))
    assert a.costs == pytest.approx(b.costs)


def test_empty_inputs_give_no_answer(row) -> None:
    for name in method_names():
        assert run_method(name, np.zeros((0, 2)), row).index is None
        assert run_method(name, pts(A, A, A), []).index is None


def test_deterministic(row) -> None:
    g = np.random.default_rng(7).uniform(0, 700, (25, 2))
    for name in method_names():
        a, b = run_method(name, g, row), run_method(name, g.copy(), row)
        assert a.index == b.index and a.rule == b.rule


def test_cm_parameters_scale_with_px_per_cm(row) -> None:
    """A 3 px/cm image makes the same 45 px scatter 15 cm wide: no longer a fixation."""
    ang = np.deg2rad([0, 180, 45, 225, 90, 270, 135, 315])
    g = np.array(B) + 30.0 * np.stack([np.cos(ang), np.sin(ang)], axis=1)
    assert run_method("optics", g, row, FusionParams(px_per_cm=16.0)).index == 1
    assert run_method("optics", g, row, FusionParams(px_per_cm=3.0)).index is None
