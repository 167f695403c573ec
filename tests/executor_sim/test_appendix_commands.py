"""Each command of the paper's appendix table succeeds on the simulated Panda (the fast subset: 2 seeds).

Success means: the plan verifies (scene and kinematic passes), runs to the end
with no fault (so no commanded joint limit was broken, no unplanned contact
happened, no deadline was missed), every intended effect holds by the
simulation's predicates, and the RMS tracking error is under 3 mm. The 20-seed
campaign is ``benchmarks/eval_skills.py``.
"""

from __future__ import annotations

import pytest

from famhri_rt.appendix import COMMANDS
from famhri_rt.campaign import RMS_LIMIT_MM, run_trial

SEEDS = (1, 2)


@pytest.mark.slow
@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_command_succeeds(command: str, seed: int) -> None:
    trial = run_trial(command, seed)
    assert trial.verified, trial.diagnostics
    assert trial.completed and not trial.faults, trial.faults
    assert trial.effects and all(e["held"] for e in trial.effects), trial.effects
    assert trial.metrics["tracking_rms_mm"] < RMS_LIMIT_MM
    assert trial.metrics["missed_deadlines"] == 0


@pytest.mark.slow
def test_put_this_there_keeps_the_table_pixel_it_was_given() -> None:
    """Seed 29: once the fruit is lifted its image box covers the "there" pixel; the pixel was bound at the start."""
    trial = run_trial("put_this_there", 29)
    assert trial.completed and not trial.faults, trial.faults
    assert trial.effects and all(e["held"] for e in trial.effects), trial.effects
