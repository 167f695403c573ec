"""Judge a plan's intended effects on the simulation's ground truth (see :mod:`.predicates`).

``on`` -> :func:`.predicates.on_plate` (contact, centre over the footprint, at
rest; for a non-plate target the same test against that object); ``at`` ->
:func:`.predicates.at_table_position`; ``poured`` -> at least 70 % of the
spheres that left the cup rest on the target or its support
(:func:`.predicates.pour_result`); ``swapped`` -> each within 2 cm of the
other's starting place; ``held`` -> held and lifted; ``tcp_at`` -> the TCP
within 1 cm of the hover point; ``moved`` and ``turned`` -> the run completed
and the object carried by the step (if any) is still in the fingers at the
end (:func:`.predicates.held`). An empty-gripper motion, or one whose object
the plan puts down later (no ``held`` effect of it in the list given to
:meth:`Judge.judge`), needs the completed run only: where that object ends is
its own ``on``/``at`` effect. How well the TCP tracked the motion is judged
by the executor's metrics (tracking RMS), not here. Starting places are recorded by
:class:`Judge` before the run; whether the run completed is given to
:meth:`Judge.judge` (default: it did, as for a caller that judges only
completed runs).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.effects import Effect

from . import predicates
from .world import World

#: The executor's success rule for pouring (issue: 70 % of what left the cup).
POUR_ON_TARGET = 0.7


@dataclass(frozen=True)
class Verdict:
    """An effect and whether it holds."""

    effect: Effect
    held: bool

    def to_json(self) -> dict[str, object]:
        """``{"effect": "...", "held": true|false}``."""
        return {"effect": self.effect.describe(), "held": self.held}


class Judge:
    """Remembers where objects started; :meth:`judge` evaluates effects at the end."""

    def __init__(self, world: World) -> None:
        self.world = world
        self.start = {oid: world.object_pose(oid)[0].copy() for oid in world.object_ids}

    def holds(self, e: Effect, completed: bool = True, kept: frozenset[str] | None = None) -> bool:
        """Whether one effect holds now.

        For ``moved``/``turned`` only: ``completed`` says the run reached its end, and ``kept`` names the
        objects the plan still holds at its end (default: the effect's own objects).
        """
        w = self.world
        if e.kind in ("moved", "turned"):
            must_hold = [o for o in e.objects if kept is None or o in kept]
            return completed and all(predicates.held(w, o) for o in must_hold)
        if e.kind == "on":
            return predicates.on_plate(w, e.objects[0], e.objects[1])
        if e.kind == "at":
            tol = predicates.PLACE_TOL if e.tol is None else e.tol
            return predicates.at_table_position(w, e.objects[0], e.point[:2], tol)  # type: ignore[index]
        if e.kind == "poured":
            r = predicates.pour_result(w, e.objects[0], e.objects[1])
            return r.left > 0 and r.fraction_on_target >= POUR_ON_TARGET
        if e.kind == "swapped":
            a, b = e.objects
            return predicates.swapped(w, a, b, self.start[a], self.start[b])
        if e.kind == "held":
            return predicates.held_and_lifted(w, e.objects[0])
        if e.kind == "tcp_at":
            if e.point is not None:
                return predicates.tcp_at(w, tuple(np.asarray(e.point, dtype=float)))  # type: ignore[arg-type]
            return bool(e.objects) and (predicates.tcp_above(w, e.objects[0]) or predicates.held_and_lifted(w, e.objects[0]))
        raise ValueError(f"the judge does not know the effect kind {e.kind!r}")

    def judge(self, effects: list[Effect], completed: bool = True) -> list[Verdict]:
        """A verdict per effect; ``completed`` says whether the run reached its end (see :meth:`holds`)."""
        kept = frozenset(e.objects[0] for e in effects if e.kind == "held")
        return [Verdict(e, bool(self.holds(e, completed, kept))) for e in effects]
