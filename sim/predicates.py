"""Success predicates of the scenarios, on the simulator's ground truth.

Touching is geometric, not read from the contact list (objects resting
untouched may be asleep, and sleeping contacts are not listed): two things
touch when the signed distance between any of their collision geoms is at most
``TOUCH_TOL``. Thresholds (m, m/s, rad/s):

==================  ======  ================================================
``TOUCH_TOL``        0.002  surfaces this close count as in contact
``LIFT_MIN``         0.05   held and lifted: centre this far above its rest
``REST_SPEED``       0.01   at rest: linear speed below this ...
``REST_SPIN``        0.1    ... and angular speed below this
``PLACE_TOL``        0.02   put at a table position: horizontal distance
``SWAP_TOL``         0.02   swapped: each within this of the other's place
``TCP_TOL``          0.01   end effector at a position: 3D distance
``POUR_LEFT_MIN``    0.5    poured: at least half the cup's spheres left it
``POUR_ON_MIN``      0.7    ... and this fraction of those rest on target
``POUR_RADIUS``      0.05   footprint radius of a table-position pour target
==================  ======  ================================================

"Rest height" is an object's centre height when the world was built (every
object starts on the table).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import mujoco
import numpy as np

from .liquid import RADIUS as SPHERE_RADIUS
from .objects import CUP_BOTTOM, CUP_WALL
from .world import World

TOUCH_TOL = 0.002
LIFT_MIN = 0.05
REST_SPEED = 0.01
REST_SPIN = 0.1
PLACE_TOL = 0.02
SWAP_TOL = 0.02
TCP_TOL = 0.01
#: "Hovering above": horizontal distance to the object's centre at most this (m), and this high above it (m).
HOVER_XY_TOL = 0.03
HOVER_MIN = 0.05
POUR_LEFT_MIN = 0.5
POUR_ON_MIN = 0.7
POUR_RADIUS = 0.05


def _geoms(world: World, thing: str) -> np.ndarray:
    """Collision geoms of an object id, a finger body name or ``"table"``."""
    if thing in world.objects:
        return world.objects[thing].collision_geoms
    return np.array([g for g, t in enumerate(world.geom_thing) if t == thing and world.model.geom_contype[g]])


def distance(world: World, a: Iterable[int], b: Iterable[int], cap: float = 0.05) -> float:
    """Smallest signed distance (m) between two sets of geoms, at most ``cap``."""
    m, d = world.model, world.data
    best = cap
    for g1 in a:
        for g2 in b:
            best = min(best, mujoco.mj_geomDistance(m, d, int(g1), int(g2), cap, None))
    return float(best)


def touching(world: World, a: str, b: str, tol: float = TOUCH_TOL) -> bool:
    """True when things ``a`` and ``b`` (object ids, ``panda_leftfinger``, ``table`` ...) touch."""
    return distance(world, _geoms(world, a), _geoms(world, b), cap=tol + 0.01) <= tol


def at_rest(world: World, object_id: str) -> bool:
    """Object speed below ``REST_SPEED`` and spin below ``REST_SPIN``."""
    v, w = world.object_velocity(object_id)
    return bool(np.linalg.norm(v) < REST_SPEED and np.linalg.norm(w) < REST_SPIN)


def held(world: World, object_id: str) -> bool:
    """Both fingers touch the object."""
    return touching(world, object_id, "panda_leftfinger") and touching(world, object_id, "panda_rightfinger")


def holding(world: World) -> str | None:
    """The object both fingers touch, if any (the first in id order)."""
    for oid in world.object_ids:
        if held(world, oid):
            return oid
    return None


def held_and_lifted(world: World, object_id: str, lift: float = LIFT_MIN) -> bool:
    """In the fingers and its centre at least ``lift`` above its rest height."""
    z = world.object_pose(object_id)[0][2]
    return held(world, object_id) and z >= world.rest_positions[object_id][2] + lift


def footprint_contains(world: World, object_id: str, xy: np.ndarray, margin: float = 0.0) -> bool:
    """True when ``xy`` (m) lies over the object's bounding disc shrunk by ``margin``."""
    c = world.object_pose(object_id)[0]
    r = world.objects[object_id].kind.diameter / 2.0 - margin
    return bool(math.hypot(xy[0] - c[0], xy[1] - c[1]) <= r)


def on_plate(world: World, object_id: str, plate_id: str) -> bool:
    """Resting on the plate: touching it, centre over its footprint, at rest."""
    c = world.object_pose(object_id)[0]
    return touching(world, object_id, plate_id) and footprint_contains(world, plate_id, c[:2]) \
        and at_rest(world, object_id)


def at_table_position(world: World, object_id: str, xy: tuple[float, float], tol: float = PLACE_TOL) -> bool:
    """On the table, at rest, centre within ``tol`` (horizontal) of ``xy``."""
    c = world.object_pose(object_id)[0]
    return math.hypot(c[0] - xy[0], c[1] - xy[1]) <= tol and touching(world, object_id, "table") \
        and at_rest(world, object_id)


def swapped(world: World, a: str, b: str, place_a: np.ndarray | None = None, place_b: np.ndarray | None = None,
            tol: float = SWAP_TOL) -> bool:
    """``a`` rests within ``tol`` of ``b``'s former place and ``b`` of ``a``'s (horizontal; default: rest places)."""
    pa = world.rest_positions[a] if place_a is None else np.asarray(place_a)
    pb = world.rest_positions[b] if place_b is None else np.asarray(place_b)
    ca, cb = world.object_pose(a)[0], world.object_pose(b)[0]
    return math.hypot(*(ca[:2] - pb[:2])) <= tol and math.hypot(*(cb[:2] - pa[:2])) <= tol \
        and at_rest(world, a) and at_rest(world, b)


def tcp_at(world: World, p: tuple[float, float, float], tol: float = TCP_TOL) -> bool:
    """TCP within ``tol`` (3D) of ``p``."""
    return bool(np.linalg.norm(world.tcp_pose()[0] - np.asarray(p)) <= tol)


def tcp_above(world: World, object_id: str, tol_xy: float = HOVER_XY_TOL) -> bool:
    """TCP within ``tol_xy`` (m) of the object's centre horizontally and ``HOVER_MIN`` above it ("show me X")."""
    p = world.tcp_pose()[0]
    c = world.object_pose(object_id)[0]
    return bool(np.hypot(p[0] - c[0], p[1] - c[1]) <= tol_xy and p[2] > c[2] + HOVER_MIN)


@dataclass(frozen=True)
class PourResult:
    """Counts of a pour: the cup's spheres, how many left it, how many of those rest on the target."""

    total: int
    left: int
    on_target: int

    @property
    def fraction_left(self) -> float:
        """Share of the cup's spheres outside the cup."""
        return self.left / self.total if self.total else 0.0

    @property
    def fraction_on_target(self) -> float:
        """Share of the spheres that left which rest on the target or its support."""
        return self.on_target / self.left if self.left else 0.0


def inside_cup(world: World, cup_id: str, points: np.ndarray) -> np.ndarray:
    """Which sphere centres (N, 3) lie inside the cup's inner cylinder (cup frame)."""
    c, R = world.object_pose(cup_id)
    h = world.objects[cup_id].kind.height
    local = (points - c) @ R
    r_in = world.objects[cup_id].kind.diameter / 2.0 - CUP_WALL
    return (np.hypot(local[:, 0], local[:, 1]) < r_in) & (local[:, 2] > -h / 2 + CUP_BOTTOM) & (local[:, 2] < h / 2)


def support_of(world: World, object_id: str) -> str | None:
    """The receptacle the object rests on (touching it, centre over its footprint), if any."""
    c = world.object_pose(object_id)[0]
    for oid, h in world.objects.items():
        if oid != object_id and h.kind.receptacle and footprint_contains(world, oid, c[:2]) \
                and touching(world, object_id, oid):
            return oid
    return None


def pour_result(world: World, cup_id: str, target: str | tuple[float, float]) -> PourResult:
    """Count the cup's spheres that left it and came to rest on the target.

    ``target`` is an object id (a sphere counts when it touches the target or
    lies over the footprint of the target's support, or of the target itself
    when it is a receptacle) or a table position ``(x, y)`` (within
    ``POUR_RADIUS``). At rest: speed below ``REST_SPEED``.
    """
    bodies = world.liquid_home[cup_id]
    pts = world.data.xpos[bodies]
    out = ~inside_cup(world, cup_id, pts)
    regions: list[str] = []
    if isinstance(target, str):
        kind = world.objects[target].kind
        regions = [target] if kind.receptacle else [s for s in [support_of(world, target)] if s]
    on = 0
    m, d = world.model, world.data
    for b, p, is_out in zip(bodies, pts, out):
        if not is_out:
            continue
        adr = m.jnt_dofadr[m.body_jntadr[b]]
        if np.linalg.norm(d.qvel[adr:adr + 3]) >= REST_SPEED:
            continue
        if isinstance(target, str):
            g = m.body_geomadr[b]
            hit = distance(world, [g], world.objects[target].collision_geoms, cap=0.02) <= TOUCH_TOL
            hit = hit or any(footprint_contains(world, r, p[:2], margin=SPHERE_RADIUS) for r in regions)
        else:
            hit = math.hypot(p[0] - target[0], p[1] - target[1]) <= POUR_RADIUS
        on += int(hit)
    return PourResult(total=len(bodies), left=int(out.sum()), on_target=on)


def poured(world: World, cup_id: str, target: str | tuple[float, float]) -> bool:
    """At least ``POUR_LEFT_MIN`` of the spheres left and ``POUR_ON_MIN`` of those rest on the target."""
    r = pour_result(world, cup_id, target)
    return r.fraction_left >= POUR_LEFT_MIN and r.fraction_on_target >= POUR_ON_MIN
