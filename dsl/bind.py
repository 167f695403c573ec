"""Bind a plan's pixel targets to what they name in one scene.

A pixel names what the robot camera saw when the plan was made: the smallest
object whose image box contains it, else the table point under it
(:func:`.resolve.resolve`). Resolved again later, against a scene in which the
arm holds an object up in front of the camera, the same pixel can land in the
held object's box and name something else. :func:`bind_pixels` therefore
replaces every pixel target that resolves in ``scene`` by the object's id or
by a :class:`~.targets.TableTarget` at the table point, once, before the plan
runs; ids and table positions are left as they are, and so is a pixel that
does not resolve (the verifier has reported it).
"""

from __future__ import annotations

from .primitives import Plan
from .resolve import TARGET_FIELDS, Resolved, resolve
from .scene import Scene
from .targets import PixelTarget, TableTarget


def bind_pixels(plan: Plan, scene: Scene) -> Plan:
    """``plan`` with its pixel targets replaced by the ids or table positions they name in ``scene``."""
    steps = []
    for step in plan.steps:
        update = {}
        for name, need_object in TARGET_FIELDS.get(getattr(step, "action", ""), ()):
            target = getattr(step, name)
            if not isinstance(target, PixelTarget):
                continue
            r = resolve(target, scene, need_object)
            if isinstance(r, Resolved) and r.kind == "object" and r.object_id is not None:
                update[name] = r.object_id
            elif isinstance(r, Resolved) and r.kind == "position" and r.xy is not None:
                update[name] = TableTarget(table=(float(r.xy[0]), float(r.xy[1])))
        steps.append(step.model_copy(update=update) if update else step)
    return Plan(steps=steps)
