"""A plan split into the parts franka-sim can run: one grasped object each, and the part of each moment.

franka-sim's gripper is kinematic, with *one* object width set when it starts (the grasped object's
``horizontal_extent``, m), so a plan that grasps two different objects runs as separate motion runs with
franka-sim restarted in between (``benchmarks/bench_franka.py`` uses it too). :func:`plan_parts` splits the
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

A ``Swap`` grasps two objects within one step, so it cannot be split there: :func:`expand_swaps` first
writes it as the three pick-and-place moves it stands for (``a`` to a free table spot, ``b`` to where ``a``
was, ``a`` to where ``b`` was), each place a table pixel of the robot camera, as ``put_this_there`` gives
it. The parts of a plan that has no ``Swap`` are unchanged.

Never raises, but :func:`expand_swaps` needs a scene with a robot camera.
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


def expand_swaps(steps: list[dict[str, Any]], scene: Any) -> list[dict[str, Any]]:
    """``steps`` (JSON) with every ``swap`` (``{"action": "swap", "a": ..., "b": ...}``) written as its three
    pick-and-place moves (see the module docstring); the spots from ``scene`` as it is at the start."""
    from famhri_rt.dsl.state import initial_state
    from famhri_rt.skills.free_spot import free_spot

    def pixel(x: float, y: float) -> list[list[float]]:
        uv = scene.camera.project((x, y, scene.table_height))
        return [[round(float(uv[0]), 1), round(float(uv[1]), 1)]]

    def move(obj: str, to: list[list[float]]) -> list[dict[str, Any]]:
        return [{"action": "pick", "target": obj}, {"action": "close_gripper"}, {"Put": to}, {"action": "open_gripper"}]

    out: list[dict[str, Any]] = []
    for step in steps:
        if step.get("action") != "swap":
            out.append(step)
            continue
        a, b = step["a"], step["b"]
        pa, pb = scene.object(a).position, scene.object(b).position
        spot = free_spot(initial_state(scene), scene, a, gap=0.05, avoid=((pb[0], pb[1]),))
        out += move(a, pixel(*spot)) + move(b, pixel(pa[0], pa[1])) + move(a, pixel(pb[0], pb[1]))
    return out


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
