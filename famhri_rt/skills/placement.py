"""Where a put leaves the object: side-by-side slots on a plate, stacking, table spots.

On a receptacle of radius ``R`` expecting ``n`` objects in all: ``n = 1`` uses
the centre; more use slots on a circle of radius
``rho = min(slot_radius, R - r_obj - 0.005)`` around it, along the line
perpendicular to the direction from the robot base (both stay within reach).
The chosen slot is the one farthest from the objects already there.
"""

from __future__ import annotations

import numpy as np

from famhri_rt.dsl.primitives import Plan, Put
from famhri_rt.dsl.resolve import Resolved, resolve
from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.state import PlanState

from .config import SkillConfig


def footprint_radius(scene: Scene, object_id: str) -> float:
    """Half the larger horizontal extent of an object (m)."""
    o = scene.object(object_id)
    return 0.5 * max(o.size[0], o.size[1]) if o is not None else 0.0


def occupants(state: PlanState, support: str, exclude: str | None) -> list[str]:
    """Objects now resting on ``support`` (ids), other than ``exclude``."""
    return [i for i, p in state.objects.items() if p.support == support and i != exclude]


def puts_onto(plan: Plan, start: int, receptacle: str, scene: Scene) -> int:
    """How many puts from step ``start`` on target ``receptacle``."""
    n = 0
    for step in plan.steps[start:]:
        if isinstance(step, Put):
            r = resolve(step.target, scene, need_object=False)
            n += isinstance(r, Resolved) and r.object_id == receptacle
    return n


def place_xy(plan: Plan, index: int, state: PlanState, scene: Scene, target: Resolved, cfg: SkillConfig) -> tuple[float, float]:
    """Table-plane point (m) where the held object is put by step ``index``."""
    if target.kind == "position" and target.xy is not None:
        return target.xy
    rid = target.object_id
    assert rid is not None
    c = np.asarray(state.objects[rid].center[:2])
    obj = scene.object(rid)
    if obj is None or not obj.receptacle:
        return (float(c[0]), float(c[1]))
    here = occupants(state, rid, state.holding)
    expected = len(here) + puts_onto(plan, index, rid, scene)
    if expected <= 1:
        return (float(c[0]), float(c[1]))
    r_obj = footprint_radius(scene, state.holding) if state.holding else 0.03
    rho = max(0.0, min(cfg.slot_radius, footprint_radius(scene, rid) - r_obj - 0.005))
    radial = c / max(np.linalg.norm(c), 1e-9)
    side = np.array([-radial[1], radial[0]])
    slots = [c + rho * side, c - rho * side]
    taken = [np.asarray(state.objects[i].center[:2]) for i in here]
    best = max(slots, key=lambda s: min((np.linalg.norm(s - t) for t in taken), default=np.inf) - 1e-6 * abs(s[1]))
    return (float(best[0]), float(best[1]))
