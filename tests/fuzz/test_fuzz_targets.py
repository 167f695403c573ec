"""Every reader of outside data on 2,000 generated inputs: no traceback, no memory blow-up, no runaway input.

The 1 s bound per input is a timing figure: ``benchmarks/fuzz.py`` measures it
(with the load average). Here only the guard timer's 10 s stop counts, which no
machine's noise reaches for a reader that terminates.
"""

from __future__ import annotations

import pytest

from famhri_rt.fuzz import all_targets, run_target

N = 2_000
#: Targets whose 2,000 inputs take over ~20 s on a loaded 2-core machine (a model call or a file of records per input).
SLOW = {"command", "fuse", "online_calibration", "recording"}


def _params() -> list[object]:
    return [pytest.param(name, marks=pytest.mark.slow) if name in SLOW else name for name in all_targets()]


@pytest.mark.parametrize("name", _params())
def test_no_traceback_in_2000_inputs(name: str, tmp_path) -> None:
    stats = run_target(all_targets()[name], N, seed=0, out=tmp_path, memory_every=50)
    assert stats.inputs == N
    assert stats.tracebacks == 0 and stats.blowups == 0 and stats.guard_stops == 0, (stats.first_failure, stats.saved[:3])
    assert stats.errors + stats.answers + stats.hangs == N
