"""Geometry: workspace, clearance and the ``move`` rules (codes FAM3xx).

- every target (its current position) lies inside the workspace's x-y bounds;
- the clearance height of each travel (the TCP height at which fingertips and
  any held object clear the tallest other object by the margin) fits under the
  workspace's top;
- a ``move`` ends with fingers and held object above the table and the TCP
  inside the workspace; a ``move`` with a horizontal part may not start or end
  below clearance, since it would sweep through objects (a purely vertical move
  below clearance is fine).

Range errors (rotate beyond 180, NaN, absurd offsets) are caught when the step
is read (FAM305-FAM307). This pass needs the scene.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from ..primitives import CloseGripper, Move, MoveTo, Pick, Plan, Pour, Put, Swap
from ..scene import Scene
from ..state import PlanState, clearance_tcp_z, lowest_point, tallest_top, target_xy
from ..targets import fmt_m
from .base import Finding, StepContext

_TOL = 1e-6


class GeometryCheck:
    """FAM301-FAM304, FAM308."""

    name = "geometry"
    scene_free = False

    def check_step(self, ctx: StepContext) -> Iterable[Finding]:
        scene, s, i, step = ctx.scene, ctx.before, ctx.index, ctx.step
        if scene is None:
            return
        ws = scene.workspace
        for name, r in ctx.targets.items():
            xy = target_xy(s, r)
            if xy is None:
                continue
            if not (ws.min[0] - _TOL <= xy[0] <= ws.max[0] + _TOL and ws.min[1] - _TOL <= xy[1] <= ws.max[1] + _TOL):
                what = r.object_id or "the target"
                yield Finding("FAM301", f"{what} at ({fmt_m(xy[0])}, {fmt_m(xy[1])}) m is outside the workspace x {ws.min[0]:g}..{ws.max[0]:g}, y {ws.min[1]:g}..{ws.max[1]:g}", i, name)
        travel_holding = self._travel_holding(step, s)
        if travel_holding is not False:
            z = clearance_tcp_z(s, scene, ctx.geometry, travel_holding)  # type: ignore[arg-type]
            if z > ws.max[2] + _TOL:
                yield Finding("FAM308", f"travel at clearance needs the TCP at z = {z:.3f} m, above the workspace top {ws.max[2]:g} m", i, None, "raise the workspace top or lower the margin")
        if isinstance(step, Move) and s.tcp is not None and ctx.after.tcp is not None:
            yield from self._move(ctx, scene, s)

    @staticmethod
    def _travel_holding(step: object, s: PlanState) -> str | None | bool:
        """What is carried during this step's travel at clearance; ``False`` when it has none."""
        if isinstance(step, (Pick, Swap)):
            return None
        if isinstance(step, (Put, Pour, MoveTo)):
            return s.holding
        if isinstance(step, CloseGripper) and s.picked is not None:
            return s.picked
        return False

    def _move(self, ctx: StepContext, scene: Scene, s: PlanState) -> Iterable[Finding]:
        i, geo, end = ctx.index, ctx.geometry, ctx.after.tcp
        start = s.tcp
        assert start is not None and end is not None
        held = s.holding
        low_end = lowest_point(end[2], scene, geo, held)
        if low_end < scene.table_height - _TOL:
            what = f"{held} and the fingers" if held else "the fingers"
            yield Finding("FAM302", f"the move ends with {what} {scene.table_height - low_end:.3f} m below the table top", i, "offset", "a move must end above the table")
        ws = scene.workspace
        if not ws.contains(end, tol=_TOL):
            yield Finding("FAM303", f"the move ends at ({end[0]:.3f}, {end[1]:.3f}, {end[2]:.3f}) m, outside the workspace", i, "offset")
        if math.hypot(end[0] - start[0], end[1] - start[1]) > _TOL:
            level = tallest_top(s, scene, exclude=held) + geo.margin
            low_start = lowest_point(start[2], scene, geo, held)
            worst = min(low_start, low_end)
            if worst < level - _TOL:
                where = "starts" if low_start <= low_end else "ends"
                yield Finding(
                    "FAM304",
                    f"horizontal move {where} {level - worst:.3f} m below clearance (lowest point must stay above {level:.3f} m)",
                    i,
                    "offset",
                    "move up first, or split the move into a vertical and a horizontal part",
                )

    def finish(self, final: PlanState, plan: Plan, scene: Scene | None) -> Iterable[Finding]:
        return ()
