"""The run's PNG plots are written, one file per figure."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from famhri_rt.executor.plots import write_plots
from famhri_rt.executor.recorder import Recorder


def test_three_pngs_are_written(tmp_path: Path) -> None:
    rec = Recorder(every=1)
    for k in range(50):
        q = np.full(7, 0.01 * k)
        p = np.array([0.4 + 0.001 * k, 0.0, 0.3])
        rec.tick(k, 0.001 * k, 1.5e-4, q, np.zeros(7), p, p + 1e-4, True, 0.05)
    paths = write_plots(rec, tmp_path / "out")
    assert [p.name for p in paths] == ["joints.png", "tcp_path.png", "tick_times.png"]
    for p in paths:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
