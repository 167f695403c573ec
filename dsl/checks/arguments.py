"""Arguments that exist and can take the action (codes FAM1xx).

Target resolution problems (unknown ids, pixels on nothing, table positions
where an object is needed) are found while resolving and reported by the
verifier; this pass checks what the resolved objects can do: put onto the held
object itself, pick or swap of a non-graspable object, pour from something not
pourable or onto something that is neither a receptacle nor resting on one
(the plan's own puts count), swap of an object with itself, put onto an object
that is not a receptacle, and a table position already taken by an object.
"""

from __future__ import annotations

from collections.abc import Iterable

from ..primitives import Pick, Plan, Pour, Put, Swap
from ..scene import Scene
from ..state import PlanState, held_name
from ..targets import describe, fmt_m
from .base import Finding, StepContext


class ArgumentCheck:
    """FAM104-FAM112 (FAM101-FAM103, FAM109, FAM110 come from resolution)."""

    name = "arguments"
    scene_free = True

    def check_step(self, ctx: StepContext) -> Iterable[Finding]:
        step, s, scene, i = ctx.step, ctx.before, ctx.scene, ctx.index
        r = ctx.targets.get("target")
        oid = held_name(step.target, r) if isinstance(step, (Pick, Put, Pour)) else None  # what the target names
        if isinstance(step, (Put, Pour)) and s.holding is not None and oid == s.holding:
            yield Finding("FAM104", f"{step.action} onto {oid}, the object being held", i, "target", "name the object or place it should go onto")
            return
        if scene is None:  # only the same id, or the very same pixel, is surely the same object
            if isinstance(step, Swap) and step.a == step.b:
                yield Finding("FAM108", f"swap of {describe(step.a)} with itself", i, "b")
            return
        if isinstance(step, Pick) and oid is not None:
            obj = scene.object(oid)
            if obj is not None and not obj.graspable:
                yield Finding("FAM105", f"{oid} ({obj.category}) is not graspable", i, "target")
        elif isinstance(step, Pour):
            held = scene.object(s.holding) if s.holding else None
            if held is not None and not held.pourable:
                yield Finding("FAM106", f"pour from {held.id} ({held.category}), which is not pourable", i, None, "pick a pourable object such as a cup first")
            if oid is not None and not self._takes_pour(oid, s, scene):
                yield Finding("FAM107", f"pour onto {oid}, which is neither a receptacle nor resting on one", i, "target", "pour onto a plate, or onto something put on a plate")
        elif isinstance(step, Put) and oid is not None:
            obj = scene.object(oid)
            if obj is not None and not obj.receptacle:
                yield Finding("FAM111", f"put onto {oid} ({obj.category}), which is not a receptacle; the object would be stacked on it", i, "target")
        elif isinstance(step, Put) and r is not None and r.kind == "position" and r.xy is not None:
            for other_id, pose in s.objects.items():
                other = scene.object(other_id)
                if other_id != s.holding and other is not None and _over(other, pose.center, r.xy):
                    yield Finding("FAM112", f"the table position ({fmt_m(r.xy[0], 2)}, {fmt_m(r.xy[1], 2)}) m is taken by {other_id}", i, "target", "choose a free spot, or put it onto the object by id")
                    break
        elif isinstance(step, Swap):
            ra, rb = ctx.targets.get("a"), ctx.targets.get("b")
            if ra is not None and rb is not None and ra.object_id is not None and ra.object_id == rb.object_id:
                yield Finding("FAM108", f"swap of {ra.object_id} with itself", i, "b")
                return
            for name, rr in (("a", ra), ("b", rb)):
                obj = scene.object(rr.object_id) if rr is not None and rr.object_id else None
                if obj is not None and not obj.graspable:
                    yield Finding("FAM105", f"{obj.id} ({obj.category}) is not graspable, so it cannot be swapped", i, name)

    @staticmethod
    def _takes_pour(oid: str, s: PlanState, scene: Scene) -> bool:
        """A receptacle, or resting (now, after the plan's puts) on a receptacle."""
        seen: set[str] = set()
        cur: str | None = oid
        while cur is not None and cur != "table" and cur not in seen:
            seen.add(cur)
            obj = scene.object(cur)
            if obj is not None and obj.receptacle:
                return True
            pose = s.objects.get(cur)
            cur = pose.support if pose is not None and pose.support != "gripper" else None
        return False

    def finish(self, final: PlanState, plan: Plan, scene: Scene | None) -> Iterable[Finding]:
        return ()


def _over(obj, center: tuple[float, float, float], xy: tuple[float, float]) -> bool:  # type: ignore[no-untyped-def]
    """True when ``xy`` lies on the footprint of ``obj`` standing at ``center``."""
    moved = obj.model_copy(update={"position": center})
    return moved.footprint_contains(xy[0], xy[1])
