"""A free spot on the table for swap: clear of every object, inside the workspace and reach.

Candidates lie on rings around the object to move (radii 0.12-0.30 m, 24
headings). A spot is free when its distance to every other object's centre
exceeds the two footprint radii plus ``gap``; it must lie ``r_obj + 0.02`` m
inside the workspace's x-y bounds and 0.35-0.70 m from the base axis (the
Panda's comfortable reach). The nearest free candidate wins.
"""

from __future__ import annotations

import numpy as np

from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.state import PlanState

from .placement import footprint_radius

REACH_MIN, REACH_MAX = 0.35, 0.70


class NoFreeSpot(RuntimeError):
    """The table has no free spot for the object within reach."""


def free_spot(state: PlanState, scene: Scene, object_id: str, gap: float, avoid: tuple[tuple[float, float], ...] = ()) -> tuple[float, float]:
    """The nearest free table point (m) for ``object_id``; ``avoid`` adds points to keep clear of."""
    r = footprint_radius(scene, object_id)
    c0 = np.asarray(state.objects[object_id].center[:2])
    others = [(np.asarray(p.center[:2]), footprint_radius(scene, i)) for i, p in state.objects.items() if i != object_id]
    others += [(np.asarray(a), r) for a in avoid]
    lo = np.asarray(scene.workspace.min[:2]) + r + 0.02
    hi = np.asarray(scene.workspace.max[:2]) - r - 0.02
    for radius in np.arange(0.12, 0.301, 0.03):
        best: tuple[float, np.ndarray] | None = None
        for ang in np.linspace(0.0, 2 * np.pi, 24, endpoint=False):
            p = c0 + radius * np.array([np.cos(ang), np.sin(ang)])
            if np.any(p < lo) or np.any(p > hi) or not REACH_MIN <= np.linalg.norm(p) <= REACH_MAX:
                continue
            clear = min((np.linalg.norm(p - q) - rq - r for q, rq in others), default=np.inf)
            if clear > gap and (best is None or clear > best[0]):
                best = (clear, p)
        if best is not None:
            return (float(best[1][0]), float(best[1][1]))
    raise NoFreeSpot(f"no free table spot for {object_id} within reach")
