"""Every reader of outside data on 2,000 generated inputs: no traceback, no memory blow-up.

The 1 s bound per input is a timing figure: ``benchmarks/fuzz.py`` measures it
(with the load average), these tests do not assert it (a loaded machine is
noisy). An input stopped by the guard timer still ends as a hang, not a
traceback, so the run always completes.
"""

from __future__ import annotations

import pytest

from famhri_rt.fuzz import all_targets, run_target

N = 2_000
#: Targets whose 2,000 inputs take over ~20 s on 2 cores (files of up to 1 MB of records per input).
SLOW = {"online_calibration", "recording"}


def _params() -> list[object]:
    return [pytest.param(name, marks=pytest.mark.slow) if name in SLOW else name for name in all_targets()]


@pytest.mark.parametrize("name", _params())
def test_no_traceback_in_2000_inputs(name: str, tmp_path) -> None:
    stats = run_target(all_targets()[name], N, seed=0, out=tmp_path, memory_every=50)
    assert stats.inputs == N
    assert stats.tracebacks == 0 and stats.blowups == 0, (stats.first_failure, stats.saved[:3])
    assert stats.errors + stats.answers + stats.hangs == N
