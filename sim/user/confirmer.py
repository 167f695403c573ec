"""The simulation's Confirmer: the synthetic user answers yes/no about the candidate the hand hovers above.

Truth: the answer is yes when the candidate is the object meant for the
target the question is about (``target``, an index into ``meant``, which is
in the order of the looks), or, for a question about no target in particular,
one of the ``meant`` targets. A target is an object id (``"plate_1"``) or a table point ``(x, y)`` or
``(x, y, z)`` in the robot base frame (m). A question names an object
(``object_id``) or, with ``object_id=None``, a table position: then the user
looks at where the hand is. With a ``hover`` callback (returning the TCP
position, base frame, m) the answer is yes when the hand is within
``point_tolerance_m`` horizontally of a meant table point (the paper's 5 cm
desk tolerance); without one, yes when any table point is meant.

Time is simulated, never slept: an answer takes ``answer_delay_s``; the time
spent is added to :attr:`SimConfirmer.waited_s`. No answer comes when
``never_answer`` is set or the delay exceeds ``timeout_s``: ``ask`` returns
``None`` (counts as no) after ``timeout_s``. With ``lie_prob`` the answer is
flipped with that probability (rule C4's tests: a user who says yes to the
wrong object); draws come from one seeded generator, one per answered question.
Every exchange is kept in :attr:`SimConfirmer.log`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["ConfirmerOptions", "Exchange", "SimConfirmer"]

#: A meant target: an object id, or a table point (m, base frame).
Meant = str | tuple[float, float] | tuple[float, float, float]


@dataclass(frozen=True)
class ConfirmerOptions:
    """How the synthetic user answers (see the module docstring)."""

    never_answer: bool = False
    lie_prob: float = 0.0
    seed: int = 0
    point_tolerance_m: float = 0.05

    def __post_init__(self) -> None:
        if not 0.0 <= self.lie_prob <= 1.0:
            raise ValueError(f"lie_prob must be in [0, 1], got {self.lie_prob}")
        if self.point_tolerance_m < 0.0:
            raise ValueError(f"point_tolerance_m must be >= 0, got {self.point_tolerance_m}")


@dataclass(frozen=True)
class Exchange:
    """One question and its answer: ``truth`` is the honest answer, ``waited_s`` the simulated time it took."""

    question: str
    object_id: str | None
    answer: bool | None
    truth: bool
    lied: bool
    waited_s: float


class SimConfirmer:
    """:class:`~famhri_rt.interaction.interfaces.Confirmer` of the synthetic user (see the module docstring)."""

    def __init__(self, meant: Iterable[Meant], answer_delay_s: float = 0.8, options: ConfirmerOptions | None = None,
                 hover: Callable[[], Sequence[float]] | None = None) -> None:
        if answer_delay_s < 0.0:
            raise ValueError(f"answer_delay_s must be >= 0, got {answer_delay_s}")
        items = list(meant)
        self.meant = tuple(m if isinstance(m, str) else tuple(float(c) for c in m) for m in items)
        self.meant_ids = frozenset(m for m in items if isinstance(m, str))
        self.meant_points = tuple(tuple(float(c) for c in m) for m in items if not isinstance(m, str))
        if any(len(p) not in (2, 3) for p in self.meant_points):
            raise ValueError("a meant table point is (x, y) or (x, y, z) in metres")
        self.answer_delay_s = float(answer_delay_s)
        self.options = options or ConfirmerOptions()
        self.hover = hover
        self.waited_s = 0.0
        self.log: list[Exchange] = []
        self._rng = np.random.default_rng(self.options.seed)

    def honest(self, object_id: str | None, target: int | None = None) -> bool:
        """The true answer about ``object_id`` for target ``target`` (``None``: the table position under the hand)."""
        if object_id is not None:
            if target is not None and 0 <= target < len(self.meant):
                return self.meant[target] == object_id
            return object_id in self.meant_ids
        if not self.meant_points:
            return False
        if self.hover is None:
            return True
        x, y = (float(c) for c in list(self.hover())[:2])
        tol = self.options.point_tolerance_m
        return any(math.hypot(p[0] - x, p[1] - y) <= tol for p in self.meant_points)

    def ask(self, question: str, object_id: str | None, timeout_s: float, target: int | None = None) -> bool | None:
        """Yes/no about ``object_id`` (for ``target``) after the simulated delay; ``None`` when no answer comes
        within ``timeout_s``."""
        truth = self.honest(object_id, target)
        timeout = max(0.0, float(timeout_s))
        if self.options.never_answer or self.answer_delay_s > timeout:
            self._record(Exchange(question, object_id, None, truth, False, timeout))
            return None
        lied = self.options.lie_prob > 0.0 and bool(self._rng.random() < self.options.lie_prob)
        answer = truth != lied
        self._record(Exchange(question, object_id, answer, truth, lied, self.answer_delay_s))
        return answer

    def _record(self, exchange: Exchange) -> None:
        self.waited_s += exchange.waited_s
        self.log.append(exchange)

    @property
    def questions(self) -> int:
        """Questions asked so far."""
        return len(self.log)
