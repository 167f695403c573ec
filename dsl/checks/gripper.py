"""The gripper-state automaton of the primitive table (codes FAM2xx).

Needs (the table's "needs" column): pick only with an open, empty gripper and
no earlier pick still waiting for its put (the paper's rule: no two picks
without a put between them); put and pour need a held object; swap needs an
open, empty gripper; opening while an object hangs in mid-air (after the lift
that follows a grasp, a move, a pour) drops it. Warnings: a plan that ends
holding, a put never followed by ``open_gripper``, a redundant gripper command
(a first ``open_gripper`` is never redundant), a pick whose grasp pose is
left (or the plan ends there) without ``close_gripper`` (a ``rotate`` to align
the fingers keeps the pose).
"""

from __future__ import annotations

from collections.abc import Iterable

from ..primitives import CloseGripper, OpenGripper, Pick, Plan, Pour, Put, Swap
from ..scene import Scene
from ..state import PlanState
from .base import Finding, StepContext


class GripperCheck:
    """FAM201-FAM211."""

    name = "gripper"
    scene_free = True

    def check_step(self, ctx: StepContext) -> Iterable[Finding]:
        s, i, step = ctx.before, ctx.index, ctx.step
        left = ctx.after.picked is None or ctx.after.picked_at != s.picked_at  # the grasp pose is given up
        if s.picked is not None and s.picked_at is not None and left and not isinstance(step, CloseGripper):
            yield Finding("FAM211", f"the pick at step {s.picked_at} is not followed by close_gripper; the object is never grasped", s.picked_at, hint="add close_gripper right after the pick")
        if isinstance(step, Pick):
            if s.pick_without_put is not None:
                yield Finding("FAM202", f"second pick before the object picked at step {s.pick_without_put} is put down", i, "target", "put the first object down (put, open_gripper) before the next pick")
            elif s.holding is not None:
                yield Finding("FAM203", f"pick while holding {s.holding}", i, "target", "put it down and open the gripper first")
            elif s.gripper != "open":
                why = "its state is unknown at the start" if s.gripper == "unknown" else "it is closed"
                yield Finding("FAM201", f"pick needs an open gripper, but {why}", i, None, "add open_gripper before the pick")
        elif isinstance(step, Put) and s.holding is None:
            yield Finding("FAM204", "put without a held object", i, None, "pick and close_gripper before the put")
        elif isinstance(step, Pour) and s.holding is None:
            yield Finding("FAM205", "pour without a held object", i, None, "pick the cup and close_gripper before pouring")
        elif isinstance(step, Swap) and (s.holding is not None or s.gripper != "open"):
            why = f"it holds {s.holding}" if s.holding else ("its state is unknown" if s.gripper == "unknown" else "it is closed")
            yield Finding("FAM206", f"swap needs an open, empty gripper, but {why}", i, None, "open the gripper (after putting down what it holds) first")
        elif isinstance(step, OpenGripper):
            if s.in_mid_air:
                yield Finding("FAM207", f"opening the gripper drops {s.holding} from mid-air", i, None, "put it down first")
            elif s.gripper == "open" and s.opened_once:
                yield Finding("FAM210", "the gripper is already open", i)
        elif isinstance(step, CloseGripper) and s.gripper == "closed":
            yield Finding("FAM210", "the gripper is already closed", i)

    def finish(self, final: PlanState, plan: Plan, scene: Scene | None) -> Iterable[Finding]:
        last = len(plan.steps) - 1 if plan.steps else None
        if final.picked is not None and final.picked_at is not None:
            yield Finding("FAM211", f"the plan ends at the grasp pose of step {final.picked_at} without close_gripper", final.picked_at)
        if final.unreleased_put is not None:
            yield Finding("FAM209", f"the put at step {final.unreleased_put} is never followed by open_gripper", final.unreleased_put, hint="add open_gripper after the put")
        if final.holding is not None:
            yield Finding("FAM208", f"the plan ends holding {final.holding}", last)
