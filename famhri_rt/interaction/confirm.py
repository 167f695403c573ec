"""Confirmation (the paper's C1/C3/C4): the hand hovers above a candidate and asks yes or no.

:func:`confirm` verifies and runs a one-step ``move_to`` plan above the robot-view
object (at clearance, the gripper as it is), then asks through the
:class:`~.interfaces.Confirmer`. A question left unanswered for
:data:`ANSWER_TIMEOUT_S` counts as "no". The hover's simulated or real duration
(s) and the answer are returned for the interaction's time budget.
"""

from __future__ import annotations

from dataclasses import dataclass

from famhri_rt.dsl.analysis import analyse

from .cell import ExecutorCell
from .interfaces import Confirmer

#: Seconds a question waits for its answer before it counts as "no".
ANSWER_TIMEOUT_S = 30.0


@dataclass(frozen=True)
class Confirmation:
    """One question: which object, the answer (None: none came), the hover time (s), and a problem if any."""

    object_id: str
    question: str
    answer: bool | None
    hover_s: float
    problem: str = ""

    @property
    def yes(self) -> bool:
        """True only for an explicit yes."""
        return self.answer is True

    def to_json(self) -> dict[str, object]:
        """For the outcome and the episode."""
        return {"object": self.object_id, "question": self.question, "answer": self.answer,
                "hover_s": round(self.hover_s, 3), **({"problem": self.problem} if self.problem else {})}


def confirm(cell: ExecutorCell, confirmer: Confirmer, object_id: str, category: str, target: int | None = None,
            noun: str = "") -> Confirmation:
    """Hover above ``object_id`` and ask whether it is the one meant for target ``target`` (its ``noun`` as said)."""
    question = f"Do you mean this {noun or (category if category != 'stuff' else 'one')}?"
    check = analyse(f'{{"steps": [{{"action": "move_to", "target": "{object_id}"}}]}}', cell.scene())
    hover_s, problem = 0.0, ""
    if check.ok and check.plan is not None:
        run = cell.execute(check.plan)
        hover_s = run.duration_s
        if not run.completed:
            problem = "the hover stopped: " + "; ".join(f.code for f in run.faults)
    else:
        problem = "cannot hover there: " + "; ".join(f"{d.code} {d.message}" for d in check.diagnostics if d.is_error)
    answer = confirmer.ask(question, object_id, ANSWER_TIMEOUT_S, target)
    return Confirmation(object_id, question, answer, hover_s, problem)
