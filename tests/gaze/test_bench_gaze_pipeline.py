"""The end-to-end gaze benchmark runs on the real MPS sample and prints one figure per window length."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_gaze_pipeline.py"


def test_prints_median_and_p99_for_every_window_length(aria: Path) -> None:
    env = {**os.environ, "FAMHRI_ARIA_DATA": str(aria)}
    r = subprocess.run([sys.executable, str(BENCH), "--repeats", "10", "--json"], capture_output=True, text=True, env=env,
                       timeout=300, check=True)
    out = json.loads(r.stdout)
    assert sorted(out, key=int) == ["1", "2", "3", "5", "10", "20", "30"]
    for v in out.values():
        assert 0 < v["median_us"] <= v["p99_us"]
