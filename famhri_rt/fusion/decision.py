"""Typed decisions of conflict resolution (what the robot does next about one target).

| decision   | meaning (paper, "Deterministic Conflict Resolution Strategy")                       |
|------------|-------------------------------------------------------------------------------------|
| `select`   | C1: the fused gaze point is within the threshold of the chosen object's mask         |
|            | boundary; hover above it and ask yes/no before executing (catches C4)               |
| `widen`    | C2: no usable gaze on a candidate in this word window; the caller widens the window |
|            | by one word on each side and asks again (with ``widened=True``)                      |
| `ask_each` | C3: still ambiguous after widening; hover above each candidate in ``candidates``     |
|            | order, asking yes/no                                                                 |
| `give_up`  | nothing executable (no detection of the category, every candidate rejected): tell   |
|            | the user and wait for a new command                                                  |

Each decision is a frozen dataclass with ``to_dict()`` giving the JSON shape of
``famhri fuse``: always ``id`` (``None`` unless ``select``) and ``decision``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

__all__ = ["Select", "Widen", "AskEach", "GiveUp", "Decision", "GiveUpReason", "WidenReason"]

#: Why the window should be widened.
WidenReason = Literal["no_gaze", "no_fixation", "gaze_off_objects"]
#: Why nothing can be done with this command.
GiveUpReason = Literal["no_candidates", "all_rejected"]


@dataclass(frozen=True)
class Select:
    """C1: ``id`` chosen; confirm with the user (hover + yes/no) before executing.

    ``candidates`` lists every candidate, chosen first, then by the filter's cost, so
    a caller whose confirmation is refused can go on with the next ones.
    ``distance_px`` is the fused gaze point's distance from the chosen object's mask
    boundary (0 inside), ``threshold_px`` the C1 threshold, ``rule`` how the filter
    chose ("fixation" or "weighted").
    """

    id: str
    candidates: tuple[str, ...]
    point: tuple[float, float]
    distance_px: float
    threshold_px: float
    rule: str
    confirm: bool = True
    decision: Literal["select"] = field(default="select", init=False)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "id": self.id,
            "decision": self.decision,
            "confirm": self.confirm,
            "candidates": list(self.candidates),
            "rule": self.rule,
            "point": [round(self.point[0], 3), round(self.point[1], 3)],
            "distance_px": round(self.distance_px, 3),
            "threshold_px": round(self.threshold_px, 3),
        }


@dataclass(frozen=True)
class Widen:
    """C2: widen the word window by one word on each side and resolve again."""

    reason: WidenReason
    message: str
    decision: Literal["widen"] = field(default="widen", init=False)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"id": None, "decision": self.decision, "reason": self.reason, "message": self.message}


@dataclass(frozen=True)
class AskEach:
    """C3: hover above each candidate in turn (``candidates`` order) and ask yes/no."""

    candidates: tuple[str, ...]
    reason: str
    message: str
    decision: Literal["ask_each"] = field(default="ask_each", init=False)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "id": None,
            "decision": self.decision,
            "candidates": list(self.candidates),
            "reason": self.reason,
            "message": self.message,
        }


@dataclass(frozen=True)
class GiveUp:
    """Nothing executable: tell the user why and wait for a new command."""

    reason: GiveUpReason
    message: str
    decision: Literal["give_up"] = field(default="give_up", init=False)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"id": None, "decision": self.decision, "reason": self.reason, "message": self.message}


Decision = Select | Widen | AskEach | GiveUp
