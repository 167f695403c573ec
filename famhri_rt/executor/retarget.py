"""Moved targets: the objects a step aims at, and whether perception saw them move.

A step is compiled against the scene perceived when it starts. If the user
moves one of its target objects (``pick``, ``put``, ``pour`` or
``move_to`` naming an object) by more than ``tolerance`` (m, horizontal and
vertical together) before the step's last move segment begins, the
remaining segments aim at the old place. The executor then re-compiles the
step from where the arm is, against the newest scene (:mod:`.executor`):

- still reachable and clear: the new segments run, the plan completes;
- the new pose has no IK solution within the limits: the pre-segment check
  refuses it (FLT519);
- the skills cannot turn the step into motion any more (the object left the
  scene or the workspace, no free spot): FLT517;
- the exact-mesh sweep finds the new path blocked: FLT518.

A swap moves its own targets and is never re-targeted; the held object
moves with the hand and is never a moved target.
"""

from __future__ import annotations

import math

from famhri_rt.dsl.primitives import MoveTo, Pick, Pour, Put
from famhri_rt.dsl.resolve import Resolved, resolve
from famhri_rt.dsl.scene import Scene

#: How far (m) a target may have moved before the step is re-compiled.
RETARGET_TOLERANCE: float = 0.01


def step_targets(step: object, scene: Scene, held: str | None) -> dict[str, tuple[float, float, float]]:
    """Object ids the step aims at with their centres (m) in ``scene``; empty for steps that aim at none."""
    if not isinstance(step, (Pick, Put, Pour, MoveTo)):  # a swap moves its own targets; moves aim at none
        return {}
    r = resolve(step.target, scene, False)  # type: ignore[arg-type]
    if not isinstance(r, Resolved) or r.kind != "object" or r.object_id is None or r.object_id == held:
        return {}
    o = scene.object(r.object_id)
    return {} if o is None else {r.object_id: tuple(float(v) for v in o.position)}  # type: ignore[dict-item]


def moved(targets: dict[str, tuple[float, float, float]], scene: Scene, tolerance: float = RETARGET_TOLERANCE) -> list[str]:
    """The targets whose centre in ``scene`` is more than ``tolerance`` (m) from where they were (or gone)."""
    out = []
    for oid, p in targets.items():
        o = scene.object(oid)
        if o is None or math.dist(p, tuple(o.position)) > tolerance:
            out.append(oid)
    return out
