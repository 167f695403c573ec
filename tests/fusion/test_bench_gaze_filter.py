"""The gaze generator of ``benchmarks/bench_gaze_filter.py``: the patterns look as the paper defines them."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

from famhri_rt.fusion import FusionParams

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
