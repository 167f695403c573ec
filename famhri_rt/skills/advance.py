"""Step the symbolic state over a compiled step, with the places the skills chose.

:func:`famhri_rt.dsl.state.apply` puts an object at its target's centre;
the skills may choose another point (a side-by-side slot on a plate), so the
put object is moved to where its ``place`` segment left it. The executor
replaces these estimates with the perceived scene after every step.
"""

from __future__ import annotations

from dataclasses import replace

from famhri_rt.dsl.primitives import Plan, Put
from famhri_rt.dsl.resolve import resolve_step
from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.state import Geometry, ObjectPose, PlanState, apply

from .segment import Segment

def advance(plan: Plan, index: int, state: PlanState, scene: Scene, segments: list[Segment], geo: Geometry) -> PlanState:
    """State after step ``index``, with a put object where its place segment put it."""
    step = plan.steps[index]
    after = apply(step, index, state, resolve_step(step, scene)[0], scene, geo)
    if isinstance(step, Put) and state.holding is not None:
        place = next((s for s in reversed(segments) if s.name == "place" and s.position is not None), None)
        if place is not None:
            old = after.objects[state.holding]
            objects = dict(after.objects)
            objects[state.holding] = ObjectPose((float(place.position[0]), float(place.position[1]), old.center[2]), old.support)
            after = replace(after, objects=objects, tcp=tuple(float(x) for x in place.position))  # type: ignore[arg-type]
    return after
