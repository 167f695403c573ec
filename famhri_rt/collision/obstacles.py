"""Scene objects and the table as python-fcl collision objects.

A :class:`famhri_rt.dsl.scene.SceneObject` is a box of full extents
``(sx, sy, sz)`` or an upright cylinder of diameter ``sx`` and height ``sz``,
centred at ``position`` and turned by ``yaw`` (rad) about +z. FCL's box is
centred and its cylinder is centred with its axis along z, so both map directly.
The table is a thin box (``thickness`` m) whose top face is at
``table_height``, large enough to cover the workspace. Each obstacle carries a
bounding sphere (centre, radius in m) for the prefilter, and its shape, size
and yaw, so that a later scene can tell how far the same obstacle moved.

A new scene arrives every few ticks and most of its objects have not moved:
:func:`scene_obstacles` given the previous list reuses each obstacle whose
object is unchanged (same id, shape, size, centre and yaw; the FCL object
included), and returns the previous list itself when nothing changed, so that
the distance field keeps its pairs untouched.

Each obstacle also carries the same shape as a coal geometry and placement
(``shape``, ``placement``): the per-tick distances of
:mod:`famhri_rt.collision.distances` run on coal (Pinocchio's collision
library, installed with ``pin``), which computes a capsule-box distance in
about a microsecond where python-fcl takes several, and 75 us when they
overlap (its signed distance). The python-fcl object ``obj`` stays for the
plan-time checks (:mod:`famhri_rt.collision.swept`) and the tests.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import coal
import fcl
import numpy as np

from famhri_rt.dsl.scene import Scene, SceneObject

TABLE_ID = "__table__"


@dataclass(frozen=True)
class Obstacle:
    """An FCL object with its id, bounding sphere and whether it is the table.

    ``geometry`` (shape and size, m) and ``yaw`` (rad) describe its placement
    beyond the centre; ``()`` when unknown. ``shape`` and ``placement`` are the
    same object as a coal geometry and pose (module doc).
    """

    id: str
    obj: fcl.CollisionObject
    centre: np.ndarray
    radius: float
    is_table: bool = False
    geometry: tuple = ()
    yaw: float = 0.0
    shape: coal.ShapeBase | None = None
    placement: coal.Transform3s | None = None

    def displacement_to(self, other: Obstacle) -> float:
        """Largest distance (m) any point of this obstacle moves to become ``other``, or
        ``inf`` when they are not the same shape: ``|c' - c| + 2 |sin(dyaw / 2)| R``
        for a turn about the vertical through the centre (``R`` the bounding radius)."""
        if not self.geometry or self.geometry != other.geometry or self.is_table != other.is_table:
            return math.inf
        d = other.centre - self.centre
        return math.sqrt(d.dot(d)) + 2.0 * abs(math.sin(0.5 * (other.yaw - self.yaw))) * self.radius


def _yaw(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def object_obstacle(o: SceneObject) -> Obstacle:
    """FCL box or cylinder of a scene object."""
    sx, sy, sz = o.size
    if o.shape == "cylinder":
        geom, shape = fcl.Cylinder(sx / 2.0, sz), coal.Cylinder(sx / 2.0, sz)
        radius = math.hypot(sx / 2.0, sz / 2.0)
    else:
        geom, shape = fcl.Box(sx, sy, sz), coal.Box(sx, sy, sz)
        radius = 0.5 * math.sqrt(sx * sx + sy * sy + sz * sz)
    p = np.asarray(o.position, dtype=float)
    R = _yaw(o.yaw)
    return Obstacle(o.id, fcl.CollisionObject(geom, fcl.Transform(R, p)), p, radius,
                    geometry=(o.shape, *map(float, o.size)), yaw=float(o.yaw), shape=shape,
                    placement=coal.Transform3s(R, p.copy()))


def _table_centre(height: float, thickness: float) -> list[float]:
    """Centre (m) of the slab whose top is at ``height``."""
    return [0.0, 0.0, height - thickness / 2.0]


def table_obstacle(height: float, half_extent: float = 1.5, thickness: float = 0.02) -> Obstacle:
    """The table top as a ``2 half_extent`` square slab whose top is at ``height`` (m)."""
    p = np.array(_table_centre(height, thickness))
    geom = fcl.Box(2.0 * half_extent, 2.0 * half_extent, thickness)
    return Obstacle(TABLE_ID, fcl.CollisionObject(geom, fcl.Transform(np.eye(3), p)), p,
                    math.sqrt(2.0) * half_extent + thickness, is_table=True,
                    geometry=("table", float(half_extent), float(thickness)),
                    shape=coal.Box(2.0 * half_extent, 2.0 * half_extent, thickness),
                    placement=coal.Transform3s(np.eye(3), p.copy()))


def _unchanged(ob: Obstacle, o: SceneObject) -> bool:
    """True when ``ob`` is exactly the obstacle :func:`object_obstacle` would make of ``o``."""
    return (ob.id == o.id and not ob.is_table and ob.geometry == (o.shape, *map(float, o.size))
            and ob.yaw == float(o.yaw) and ob.centre.tolist() == [float(x) for x in o.position])


def scene_obstacles(scene: Scene, exclude: frozenset[str] = frozenset(),
                    previous: list[Obstacle] | None = None) -> list[Obstacle]:
    """The table and every scene object whose id is not in ``exclude``.

    With ``previous`` (the list of the last scene), unchanged obstacles are reused, and
    ``previous`` itself is returned when every obstacle is unchanged (module doc).
    """
    objects = [o for o in scene.objects if o.id not in exclude]
    if previous is None:
        return [table_obstacle(scene.table_height)] + [object_obstacle(o) for o in objects]
    old = {ob.id: ob for ob in previous}
    table = old.get(TABLE_ID)
    if table is None or table.centre.tolist() != _table_centre(scene.table_height, table.geometry[2]):
        table = table_obstacle(scene.table_height)
    obs = [table]
    for o in objects:
        ob = old.get(o.id)
        obs.append(ob if ob is not None and _unchanged(ob, o) else object_obstacle(o))
    if len(obs) == len(previous) and all(a is b for a, b in zip(obs, previous)):
        return previous
    return obs
