"""The gaze generator of ``benchmarks/bench_gaze_filter.py``: the patterns look as the paper defines them."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

from famhri_rt.fusion import FusionParams, run_method
from famhri_rt.fusion.candidate import centres

_PATH = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_gaze_filter.py"


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("bench_gaze_filter", _PATH)
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault(spec.name, mod)  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


def trials(bench, pattern: str, short: bool, n: int = 40, sweep: str = "mixed"):
    rng = np.random.default_rng(5)
    return [bench.make_trial(rng, ("S1", "S234")[i % 2], pattern, short, bench.NOISE["paper"], sweep)
            for i in range(n)]


def dist_cm(tr, n: int) -> float:
    return float(np.linalg.norm(tr.gaze[n] - tr.look_px) / tr.k)


def test_g4_is_a_sweep_from_far_that_arrives_at_the_end(bench) -> None:
    """G4 long windows open tens of cm from the target and end on it within gaze-noise amounts."""
    ts = trials(bench, "G4", short=False)
    assert np.median([dist_cm(t, 0) for t in ts]) > 15.0
    assert np.median([dist_cm(t, -1) for t in ts]) < 4.0
    assert all(t.gaze.shape[0] > 3 for t in ts)


def test_g3_starts_on_the_target_and_leaves(bench) -> None:
    ts = trials(bench, "G3", short=False)
    assert np.median([dist_cm(t, 0) for t in ts]) < 3.0
    assert np.median([dist_cm(t, -1) for t in ts]) > 5.0


def test_short_windows_are_two_or_three_samples_at_10_hz(bench) -> None:
    ts = trials(bench, "G2", short=True)
    assert {t.gaze.shape[0] for t in ts} <= {2, 3} and {t.rate for t in ts} == {10.0}


def test_fixation_error_matches_the_paper(bench) -> None:
    e = np.concatenate([np.linalg.norm(t.gaze - t.look_px, axis=1) / t.k for t in trials(bench, "G1", False, 60)])
    assert 1.3 < e.mean() < 1.9


def test_run_cells_shape(bench) -> None:
    rates, cover, _ = bench.run_cells(4, 0, bench.NOISE["paper"], "mixed", FusionParams(), ("S1", "S234"))
    assert set(rates) == set(bench.PAPER) and all(len(rates[m]["short"]) == 4 for m in rates)
    assert all(0.0 <= a <= 1.0 for m in cover for w in cover[m].values() for a in w)


def nearest_is_target(tr, points: np.ndarray) -> np.ndarray:
    """Per point: is the target the candidate whose centre is nearest?"""
    c = centres(tr.candidates)
    return np.argmin(np.linalg.norm(points[:, None, :] - c[None, :, :], axis=2), axis=1) == tr.target


@pytest.mark.parametrize("short", [True, False])
def test_g4_searches_over_a_look_alike_and_reaches_the_target_late(bench, short: bool) -> None:
    """G4: most samples of a window lie nearer another candidate than the target (the search over
    a look-alike), the last one nearer the target (the late arrival)."""
    ts = trials(bench, "G4", short=short, n=60)
    share_other = [1.0 - nearest_is_target(t, t.gaze).mean() for t in ts]
    assert np.median(share_other) > 0.5
    assert np.mean([nearest_is_target(t, t.gaze[-1:])[0] for t in ts]) > 0.9


@pytest.mark.parametrize("short", [True, False])
def test_g4_uniform_weight_fails_and_recency_wins(bench, short: bool) -> None:
    """The paper's G4 finding on the generator: uniform weight mostly wrong, the full filter right."""
    ts = trials(bench, "G4", short=short, n=60)
    hits = {m: np.mean([run_method(m, t.gaze, t.candidates, FusionParams().with_scale(t.px_per_cm)).index
                        == t.target for t in ts]) for m in ("uniform", "full")}
    assert hits["uniform"] < 0.5
    assert hits["full"] > 0.9
