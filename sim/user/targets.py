"""What the synthetic user looks at: the scene on the gaze model's table frame, and each look's target.

Frames and units: the world (robot base frame, metres, z up) becomes the table frame
of :mod:`.gaze_patterns` by ``p_table = 100 (x, y, z - TABLE_HEIGHT)`` (cm); the table top
is ``TABLE_X x TABLE_Y`` of :mod:`famhri_rt.sim.table`. Each object is its bounding
upright cylinder (:class:`~.gaze_patterns.TableObject`: centre, radius, height; fruit
drawn as a sphere).

A look names what the user *means*: an object id or a table point (x, y) in metres.
Where the gaze goes (:func:`resolve_look`):

* normally the meant object (its middle) or the table point;
* C4 ("looks at a neighbour"): the object nearest the meant one (centre distance);
* C2 ("looks away"): the table point, on the table and in the glasses image when one
  exists, farthest from every object footprint (:func:`away_point`).

:func:`surface_height` gives the height (cm) a gaze aimed at a table point meets: the
object whose footprint holds it, at its middle (a plate at its top), else the table.
Bad looks raise ``ValueError`` naming the look.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..table import TABLE_HEIGHT, TABLE_X, TABLE_Y
from ..world import World
from .gaze_patterns import TableBounds, TableObject

CM_PER_M = 100.0
LookSpec = str | tuple[float, float]
Conflict = Literal["none", "C2", "C4"]
#: Table border (cm) kept free of away points, and the grid step (cm) they are searched on.
AWAY_BORDER_CM = 5.0
AWAY_GRID_CM = 2.0
#: An away point at least this clear (cm) of every footprint is good enough (drawn among those).
AWAY_CLEARANCE_CM = 10.0


@dataclass(frozen=True)
class Scene:
    """The world on the table frame: object ids, their :class:`TableObject` (cm) and the table bounds."""

    ids: tuple[str, ...]
    objects: tuple[TableObject, ...]
    table: TableBounds

    def index(self, object_id: str) -> int:
        """Position of ``object_id`` in :attr:`ids`."""
        return self.ids.index(object_id)


@dataclass(frozen=True)
class LookTarget:
    """One look: what is meant (object id or table point, m) and where the gaze goes (object index in the
    scene, or a table point in cm), with the conflict case it stages."""

    meant: LookSpec
    conflict: Conflict
    object_index: int | None
    point_cm: tuple[float, float] | None

    def gaze_label(self, scene: Scene) -> str:
        """Object id the gaze goes to, or ``"table"`` for a table point."""
        return scene.ids[self.object_index] if self.object_index is not None else "table"


def scene_of(world: World) -> Scene:
    """The world's objects where they stand now, on the table frame (cm)."""
    objs = []
    for oid in world.object_ids:
        pos, _ = world.object_pose(oid)
        kind = world.objects[oid].kind
        objs.append(TableObject(kind.category, np.array([pos[0], pos[1]]) * CM_PER_M, kind.diameter / 2 * CM_PER_M,
                                kind.height * CM_PER_M, sphere=kind.category == "fruit"))
    table = TableBounds(centre=(0.5 * (TABLE_X[0] + TABLE_X[1]) * CM_PER_M, 0.5 * (TABLE_Y[0] + TABLE_Y[1]) * CM_PER_M),
                        half=(0.5 * (TABLE_X[1] - TABLE_X[0]) * CM_PER_M, 0.5 * (TABLE_Y[1] - TABLE_Y[0]) * CM_PER_M))
    return Scene(tuple(world.object_ids), tuple(objs), table)


def check_look(scene: Scene, look: object, k: int) -> LookSpec:
    """``look`` as an object id or a table point (m); ValueError for an unknown id or a point off the table."""
    if isinstance(look, str):
        if look not in scene.ids:
            raise ValueError(f"looks[{k}]: unknown object id {look!r}; the scene has {', '.join(scene.ids)}")
        return look
    try:
        x, y = (float(v) for v in look)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise ValueError(f"looks[{k}]: expected an object id or a table point (x, y) in metres, got {look!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)) or not scene.table.contains(np.array([x, y]) * CM_PER_M):
        raise ValueError(f"looks[{k}]: table point ({x}, {y}) m is not on the table {TABLE_X} x {TABLE_Y} m")
    return (x, y)


def neighbour(scene: Scene, xy_cm: np.ndarray, exclude: int | None) -> int:
    """Index of the object whose centre is nearest ``xy_cm`` (other than ``exclude``)."""
    d = [np.inf if i == exclude else float(np.linalg.norm(o.xy - xy_cm)) for i, o in enumerate(scene.objects)]
    if not np.isfinite(min(d, default=np.inf)):
        raise ValueError("C4 needs a neighbour: the scene has no other object")
    return int(np.argmin(d))


def clearance_cm(scene: Scene, xy_cm: np.ndarray) -> np.ndarray:
    """(N,) distance (cm) of table points (N, 2) from the nearest object footprint (negative inside one)."""
    p = np.atleast_2d(xy_cm)
    if not scene.objects:
        return np.full(p.shape[0], np.inf)
    c = np.array([o.xy for o in scene.objects])
    r = np.array([o.radius for o in scene.objects])
    return np.min(np.linalg.norm(p[:, None, :] - c[None], axis=2) - r[None], axis=1)


def away_point(scene: Scene, rng: np.random.Generator, visible: Sequence[bool] | None = None,
               grid: np.ndarray | None = None) -> np.ndarray:
    """A table point (cm) clear of every object: drawn among the grid points at least
    ``AWAY_CLEARANCE_CM`` clear (and ``visible``, when given per grid point), else the clearest."""
    g = away_grid(scene) if grid is None else grid
    clear = clearance_cm(scene, g)
    ok = np.ones(len(g), bool) if visible is None else np.asarray(visible, bool)
    if not ok.any():
        ok[:] = True
    good = np.flatnonzero(ok & (clear >= AWAY_CLEARANCE_CM))
    if good.size:
        return g[good[int(rng.integers(good.size))]].copy()
    cand = np.flatnonzero(ok)
    return g[cand[int(np.argmax(clear[cand]))]].copy()


def away_grid(scene: Scene) -> np.ndarray:
    """(G, 2) table points (cm) every ``AWAY_GRID_CM``, ``AWAY_BORDER_CM`` inside the table edge."""
    (cx, cy), (hx, hy) = scene.table.centre, scene.table.half
    xs = np.arange(cx - hx + AWAY_BORDER_CM, cx + hx - AWAY_BORDER_CM + 1e-9, AWAY_GRID_CM)
    ys = np.arange(cy - hy + AWAY_BORDER_CM, cy + hy - AWAY_BORDER_CM + 1e-9, AWAY_GRID_CM)
    return np.array([(x, y) for x in xs for y in ys])


def resolve_look(scene: Scene, meant: LookSpec, conflict: Conflict, away_cm: np.ndarray | None = None) -> LookTarget:
    """Where the gaze of one look goes (see the module docstring); ``away_cm`` is the C2 point."""
    if conflict == "C2":
        if away_cm is None:
            raise ValueError("a C2 look needs its away point")
        return LookTarget(meant, "C2", None, (float(away_cm[0]), float(away_cm[1])))
    if isinstance(meant, str):
        i = scene.index(meant)
        if conflict == "C4":
            i = neighbour(scene, scene.objects[i].xy, exclude=i)
        return LookTarget(meant, conflict, i, None)
    xy = np.array(meant) * CM_PER_M
    if conflict == "C4":
        return LookTarget(meant, "C4", neighbour(scene, xy, exclude=None), None)
    return LookTarget(meant, "none", None, (float(xy[0]), float(xy[1])))


def gaze_height_cm(obj: TableObject) -> float:
    """Height (cm) of an object's middle as a gaze meets it: a plate's top, else half its height."""
    return obj.height if obj.category == "plate" else 0.5 * obj.height


def surface_height(scene: Scene, xy_cm: np.ndarray) -> np.ndarray:
    """(N,) height (cm) of the gaze aimed at table points (N, 2): the middle of the object whose footprint
    holds the point (the nearest centre if several), else 0 (the table)."""
    p = np.atleast_2d(xy_cm)
    z = np.zeros(p.shape[0])
    if not scene.objects:
        return z
    c = np.array([o.xy for o in scene.objects])
    d = np.linalg.norm(p[:, None, :] - c[None], axis=2)
    inside = d <= np.array([o.radius for o in scene.objects])[None]
    nearest = np.argmin(np.where(inside, d, np.inf), axis=1)
    hit = inside.any(axis=1)
    heights = np.array([gaze_height_cm(o) for o in scene.objects])
    z[hit] = heights[nearest[hit]]
    return z


def object_at(scene: Scene, xy_cm: np.ndarray) -> list[str]:
    """Per table point (N, 2): the id of the object whose footprint holds it, ``""`` for the table."""
    p = np.atleast_2d(xy_cm)
    if not scene.objects:
        return [""] * p.shape[0]
    c = np.array([o.xy for o in scene.objects])
    d = np.linalg.norm(p[:, None, :] - c[None], axis=2) - np.array([o.radius for o in scene.objects])[None]
    i = np.argmin(d, axis=1)
    return [scene.ids[j] if d[n, j] <= 0 else "" for n, j in enumerate(i)]


def to_world(xy_cm: np.ndarray, z_cm: np.ndarray) -> np.ndarray:
    """(N, 3) base-frame points (m) of table-frame points (cm)."""
    p = np.atleast_2d(xy_cm) / CM_PER_M
    return np.column_stack([p, np.asarray(z_cm, dtype=float) / CM_PER_M + TABLE_HEIGHT])
