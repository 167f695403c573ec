"""A plan split into the parts franka-sim can run: one grasped object each, and the part of each moment.

franka-sim's gripper is kinematic, with *one* object width set when it starts (the grasped object's
``horizontal_extent``, m), so a plan that grasps two different objects runs as separate motion runs with
franka-sim restarted in between (as ``benchmarks/bench_franka.py`` does). :func:`plan_parts` splits the
plan's JSON steps: a new part starts at a ``Pick`` of an object other than the current part's; a part
that grasps nothing more than the one before stays with it.

A case injects at a moment (:mod:`.moments`); on the Franka it runs only the part in which that moment
first comes, which is where the MuJoCo case injects (the trigger counts ticks from the plan's start and
every offset falls inside the first occurrence). :func:`moment_part` finds that part from the step kinds
(the segments each step compiles to, :mod:`famhri_rt.skills.compile`):

=========  =====================================================================
moment     steps whose segments hold it
=========  =====================================================================
rest       ``OpenGripper`` as the plan's first step
approach   ``Pick``, ``MoveTo``, ``Swap``
grasp      ``CloseGripper``, ``Swap``
carry      ``Put``, ``Pour``, ``Move``, ``Rotate``, ``Swap``
place      ``Put``, ``Swap``, ``OpenGripper`` after the first step
pour       ``Pour``
=========  =====================================================================

Never raises.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

_KINDS: dict[str, tuple[str, ...]] = {
    "approach": ("Pick", "MoveTo", "Swap"), "grasp": ("CloseGripper", "Swap"),
    "carry": ("Put", "Pour", "Move", "Rotate", "Swap"), "place": ("Put", "Swap"), "pour": ("Pour",),
}


@dataclass(frozen=True)
class PlanPart:
    """Steps ``first .. first + len(steps) - 1`` of a plan (JSON), the object they grasp (or None) and the
    step kinds (class names of the analysed plan's steps)."""

    index: int
    first: int
    steps: tuple[dict[str, Any], ...]
    kinds: tuple[str, ...]
    grasped: str | None


def plan_parts(steps: list[dict[str, Any]], plan: Any) -> list[PlanPart]:
    """Split ``steps`` (JSON) by grasped object; ``plan`` is the analysed, pixel-bound plan of ``steps``."""
    groups: list[tuple[list[dict[str, Any]], list[str], str | None, int]] = [([], [], None, 0)]
    for i, (raw, step) in enumerate(zip(steps, plan.steps)):
        kind = type(step).__name__
        target = getattr(step, "target", None) if kind == "Pick" else None
        cur_steps, cur_kinds, cur_obj, first = groups[-1]
        if isinstance(target, str) and cur_obj not in (None, target):
            groups.append(([], [], target, i))
        elif isinstance(target, str):
            groups[-1] = (cur_steps, cur_kinds, target, first)
        groups[-1][0].append(raw)
        groups[-1][1].append(kind)
    return [PlanPart(n, first, tuple(s), tuple(k), obj) for n, (s, k, obj, first) in enumerate(groups)]


def moment_part(parts: list[PlanPart], moment: str) -> PlanPart | None:
    """The first part whose steps hold ``moment`` (see the module docstring), or None."""
    for part in parts:
        for i, kind in enumerate(part.kinds):
            step = part.first + i
            if moment == "rest" and kind == "OpenGripper" and step == 0:
                return part
            if moment == "place" and kind == "OpenGripper" and step > 0:
                return part
            if kind in _KINDS.get(moment, ()):
                return part
    return None
