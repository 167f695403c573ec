"""The outcome of a trajectory filter: which candidate, by which rule, and the fused gaze point."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from famhri_rt.fusion.fixations import Fixation

__all__ = ["FilterResult", "Rule"]

#: How the answer was reached: a valid fixation's MEC centre, a weighted distance, or no answer.
Rule = Literal["fixation", "weighted", "none"]


@dataclass(frozen=True)
class FilterResult:
    """Result of one trajectory filter on one word window.

    Attributes:
        index: chosen candidate (index into the candidates given), ``None`` = no answer.
        rule: ``"fixation"`` (closest centre to a valid MEC centre), ``"weighted"``
            (argmin of a weighted distance sum) or ``"none"``.
        point: the fused gaze point (px): the MEC centre, or the weighted geometric
            median of the gaze points; ``None`` with no answer.
        costs: per-candidate cost (px) the choice minimised (distance to the MEC
            centre, or weighted mean distance); ``None`` with no answer. Ordering
            candidates by it gives the order of rule C3.
        fixation: the fixation used, if any.
        n_samples: number of usable gaze points N.
    """

    index: int | None
    rule: Rule
    point: np.ndarray | None = None
    costs: np.ndarray | None = None
    fixation: Fixation | None = None
    n_samples: int = 0

    @property
    def answered(self) -> bool:
        """True when a candidate was chosen."""
        return self.index is not None

    def ranking(self) -> list[int]:
        """Candidate indices from most to least likely (stable on ties); ``[]`` with no answer."""
        if self.costs is None:
            return []
        return [int(i) for i in np.argsort(self.costs, kind="stable")]
