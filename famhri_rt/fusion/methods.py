"""The trajectory filter and the paper's ablation baselines, selectable by name.

| name        | rule                                                                     |
|-------------|--------------------------------------------------------------------------|
| `full`      | valid fixation's MEC centre, else recency-weighted distance (default)    |
| `no_optics` | recency-weighted distance, w_n = exp(alpha (n - N)), always              |
| `optics`    | valid fixation's MEC centre only; no answer when there is none           |
| `uniform`   | weighted distance with w_n = 1                                           |
| `linear`    | weighted distance, w from 0.1 (first) to 0.49 (last), normalised         |
| `last`      | the centre closest to the last gaze point                                |

Every method takes the gaze points (N, 2) px in time order, the candidates and
the parameters, and returns a :class:`~famhri_rt.fusion.result.FilterResult`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from famhri_rt.fusion.candidate import Candidate
from famhri_rt.fusion.errors import UnknownMethodError
from famhri_rt.fusion.params import FusionParams
from famhri_rt.fusion.result import FilterResult
from famhri_rt.fusion.trajectory_filter import fixation_choice, trajectory_filter, weighted_choice
from famhri_rt.fusion.weights import exponential_weights, last_weights, linear_weights, uniform_weights

__all__ = ["Method", "METHODS", "DEFAULT_METHOD", "method_names", "run_method"]

Method = Callable[[np.ndarray, Sequence[Candidate], FusionParams], FilterResult]


def _no_optics(g: np.ndarray, c: Sequence[Candidate], p: FusionParams) -> FilterResult:
    return weighted_choice(g, c, exponential_weights(len(g), p.alpha_cap, p.alpha_slope, p.short_alpha))


def _uniform(g: np.ndarray, c: Sequence[Candidate], p: FusionParams) -> FilterResult:
    return weighted_choice(g, c, uniform_weights(len(g)))


def _linear(g: np.ndarray, c: Sequence[Candidate], p: FusionParams) -> FilterResult:
    return weighted_choice(g, c, linear_weights(len(g)))


def _last(g: np.ndarray, c: Sequence[Candidate], p: FusionParams) -> FilterResult:
    return weighted_choice(g, c, last_weights(len(g)))


#: Method name -> filter, in the order of the paper's ablation table.
METHODS: dict[str, Method] = {
    "uniform": _uniform,
    "linear": _linear,
    "optics": fixation_choice,
    "last": _last,
    "no_optics": _no_optics,
    "full": trajectory_filter,
}

DEFAULT_METHOD = "full"


def method_names() -> list[str]:
    """Registered method names, in the paper's table order."""
    return list(METHODS)


def run_method(
    name: str, gaze: np.ndarray, candidates: Sequence[Candidate], params: FusionParams | None = None
) -> FilterResult:
    """Run the filter called ``name`` on one word window; ``UnknownMethodError`` for other names."""
    try:
        method = METHODS[name]
    except KeyError:
        raise UnknownMethodError(f"unknown method {name!r}; choose one of {', '.join(METHODS)}") from None
    g = np.asarray(gaze, dtype=float).reshape(-1, 2)
    return method(g, candidates, params or FusionParams())
