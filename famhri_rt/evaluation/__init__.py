"""``famhri eval``: the paper's evaluation on the simulated Panda with the synthetic user.

- :mod:`.templates`, :mod:`.rows`: what the user says, looks at and means (21 per-command rows, S1-S4);
- :mod:`.ablation`: the paper's command-processing baselines (keyword, fixed3, tree) beside the full method;
- :mod:`.run`: many trials over worker processes (or Ray), each reduced to a small dict;
- :mod:`.report`: the measured table beside the paper's, as text, Markdown and a PNG chart.

A composition root like :mod:`famhri_rt.trial`: the simulation is imported inside functions only.
"""

from .rows import ROWS, SCENARIOS, TEMPLATES
from .templates import Draw, Instance, Template, number_words, problems, rng_for, scene_for

__all__ = ["ROWS", "SCENARIOS", "TEMPLATES", "Draw", "Instance", "Template", "number_words", "problems", "rng_for",
           "scene_for"]
