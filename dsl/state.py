"""The primitive table as a symbolic state machine (ARCHITECTURE.md, "What each primitive means").

:class:`PlanState` is what the verifier knows before and after each step: the
gripper (``open``/``closed``/``unknown``), what it holds and whether that object
rests on a support (just put) or hangs in mid-air, where the TCP is (m, base
frame; ``None`` when unknown, e.g. without a scene) and where every object is.
:func:`apply` is the table's "ends with" column; the skills follow the same
table when they turn steps into motion.

Heights (m, base z): an object is grasped at the centre of its shape, except a
pourable one (a cup), grasped ``grasp_below_top`` below its rim so that it can
tilt; a held object's bottom hangs :func:`hang` below the TCP, and the
fingertips reach ``finger_below_tcp`` below it. Travel happens at the clearance height
:func:`clearance_tcp_z`: the lowest point of fingers and held object stays
``margin`` above the tallest other object.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from .primitives import CloseGripper, Move, MoveTo, OpenGripper, Pick, Pour, Put, Rotate, Swap
from .resolve import Resolved
from .scene import Scene, SceneObject
from .targets import Target, describe

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Geometry:
    """Height conventions shared by the verifier and the skills (m)."""

    margin: float = 0.05
    finger_below_tcp: float = 0.01
    grasp_below_top: float = 0.02


@dataclass(frozen=True)
class ObjectPose:
    """Where an object is: shape centre (m, base frame) and what it rests on."""

    center: Vec3
    support: str  # an object id, "table", or "gripper" while held


@dataclass(frozen=True)
class PlanState:
    """Symbolic state between two steps."""

    gripper: Literal["open", "closed", "unknown"]
    holding: str | None = None
    placed: bool = False  # the held object rests on its support (after a put)
    picked: str | None = None  # at this object's grasp pose, fingers open (after a pick)
    picked_at: int | None = None
    pick_without_put: int | None = None  # index of a pick not yet followed by a put
    unreleased_put: int | None = None  # index of a put not yet followed by open_gripper
    opened_once: bool = False
    tcp: Vec3 | None = None
    objects: dict[str, ObjectPose] = field(default_factory=dict)

    @property
    def in_mid_air(self) -> bool:
        """Holding an object that does not rest on anything."""
        return self.holding is not None and not self.placed


def replace(s: PlanState | ObjectPose, **changes: object):  # type: ignore[no-untyped-def]
    """``dataclasses.replace`` for these plain frozen records, without its per-call field introspection.

    The verifier updates the state about 30 times per 20-step plan; this keeps that cheap.
    """
    new = object.__new__(type(s))
    d = new.__dict__
    d.update(s.__dict__)
    for k, v in changes.items():
        if k not in d:
            raise TypeError(f"{type(s).__name__} has no field {k!r}")
        d[k] = v
    return new


def initial_state(scene: Scene | None) -> PlanState:
    """State before the first step: the scene's gripper (else unknown), TCP and objects."""
    if scene is None:
        return PlanState(gripper="unknown")
    poses = {o.id: ObjectPose(o.position, support_of(o, scene)) for o in scene.objects}
    g = scene.gripper
    holding = g.holding if g else None
    if holding is not None:
        poses[holding] = replace(poses[holding], support="gripper")
    return PlanState(gripper=g.state if g else "unknown", holding=holding, tcp=scene.start_tcp, objects=poses)


def support_of(obj: SceneObject, scene: Scene, tol: float = 0.02) -> str:
    """What ``obj`` rests on: the object whose top is at its bottom (within ``tol`` m) under its centre, else the table."""
    best = "table"
    best_top = scene.table_height - 1.0
    for o in scene.objects:
        if o.id == obj.id or abs(o.top_z - obj.bottom_z) > tol or not o.footprint_contains(obj.position[0], obj.position[1]):
            continue
        if o.top_z > best_top:
            best, best_top = o.id, o.top_z
    return best


def half_height(scene: Scene, object_id: str) -> float:
    """Half the height of an object (m): the drop from TCP to its bottom when held."""
    o = scene.object(object_id)
    return o.size[2] / 2.0 if o is not None else 0.0


def grasp_offset(scene: Scene, object_id: str, geo: Geometry) -> float:
    """Height (m) of the grasp point above the object's centre: 0, or for a pourable object ``size_z / 2 - grasp_below_top``."""
    o = scene.object(object_id)
    if o is None or not o.pourable:
        return 0.0
    return max(0.0, o.size[2] / 2.0 - geo.grasp_below_top)


def hang(scene: Scene, object_id: str, geo: Geometry) -> float:
    """Drop (m) from the TCP to the bottom of the held object."""
    return half_height(scene, object_id) + grasp_offset(scene, object_id, geo)


def top_of(state: PlanState, scene: Scene, object_id: str) -> float:
    """Current top height (m) of an object (it may have been moved by the plan)."""
    return state.objects[object_id].center[2] + half_height(scene, object_id)


def tallest_top(state: PlanState, scene: Scene, exclude: str | None = None) -> float:
    """Highest current object top (m), ignoring ``exclude`` (the held object); the table height without objects.

    Same as ``max(top_of(state, scene, i) for i in state.objects if i != exclude)``, written out:
    the verifier asks this at every travel.
    """
    best: float | None = None
    find = scene.object
    for i, pose in state.objects.items():
        if i == exclude:
            continue
        o = find(i)
        top = pose.center[2] + (o.size[2] / 2.0 if o is not None else 0.0)
        if best is None or top > best:
            best = top
    return scene.table_height if best is None else best


def clearance_tcp_z(state: PlanState, scene: Scene, geo: Geometry, holding: str | None) -> float:
    """TCP height (m) at which fingers and the held object clear the tallest other object by ``margin``."""
    drop = max(geo.finger_below_tcp, hang(scene, holding, geo) if holding else 0.0)
    return tallest_top(state, scene, exclude=holding) + geo.margin + drop


def lowest_point(tcp_z: float, scene: Scene, geo: Geometry, holding: str | None) -> float:
    """Lowest point (m) of fingers and held object with the TCP at ``tcp_z``."""
    drop = max(geo.finger_below_tcp, hang(scene, holding, geo) if holding else 0.0)
    return tcp_z - drop


def unseen_object(target: Target) -> str:
    """Name of the object a target points at when there is no scene to look it up in (a pixel)."""
    return f"the object at {describe(target)}"


def held_name(target: Target, r: Resolved | None) -> str | None:
    """What a pick of ``target`` grasps: the resolved object id; without a scene, a pixel's :func:`unseen_object`."""
    if r is None:
        return None
    if r.kind == "object":
        return r.object_id
    return unseen_object(target) if r.kind == "unknown" else None


def target_xy(state: PlanState, r: Resolved | None) -> tuple[float, float] | None:
    """Current table-plane position (m) of a resolved target."""
    if r is None:
        return None
    if r.kind == "object" and r.object_id in state.objects:
        c = state.objects[r.object_id].center
        return (c[0], c[1])
    return r.xy


def _carry(state: PlanState, objects: dict[str, ObjectPose], tcp: Vec3 | None, scene: Scene | None, geo: Geometry) -> dict[str, ObjectPose]:
    """Move the held object with the TCP (its grasp point at the TCP)."""
    if state.holding is not None and tcp is not None and state.holding in objects and scene is not None:
        objects = dict(objects)
        objects[state.holding] = ObjectPose((tcp[0], tcp[1], tcp[2] - grasp_offset(scene, state.holding, geo)), "gripper")
    return objects


def apply(step: object, i: int, s: PlanState, targets: dict[str, Resolved], scene: Scene | None, geo: Geometry) -> PlanState:
    """State after step ``i`` (the "ends with" column), applied even to a faulty step so checking can go on."""
    known = scene is not None and s.tcp is not None  # relative motions need the current TCP
    absolute = scene is not None  # motions to a target need only the scene

    def hover(xy: tuple[float, float] | None, holding: str | None, st: PlanState) -> Vec3 | None:
        if not absolute or xy is None:
            return None
        return (xy[0], xy[1], clearance_tcp_z(st, scene, geo, holding))  # type: ignore[arg-type]

    if isinstance(step, OpenGripper):
        s2 = replace(s, gripper="open", holding=None, placed=False, unreleased_put=None, opened_once=True)
        if s.holding is not None and s.holding in s.objects:
            pose = s.objects[s.holding]
            objects = dict(s.objects)
            if s.placed:
                objects[s.holding] = pose
            elif known:  # dropped from mid-air: it lands under the TCP
                c = pose.center
                objects[s.holding] = ObjectPose((c[0], c[1], scene.table_height + half_height(scene, s.holding)), "table")  # type: ignore[union-attr]
            s2 = replace(s2, objects=objects)
            if s.placed and known:
                s2 = replace(s2, tcp=(s.tcp[0], s.tcp[1], clearance_tcp_z(s2, scene, geo, None)))  # type: ignore[index,arg-type]
        return s2
    if isinstance(step, CloseGripper):
        if s.picked is not None and s.holding is None:
            s2 = replace(s, gripper="closed", holding=s.picked, placed=False, picked=None, picked_at=None)
            if known and s.picked in s.objects:
                tcp = (s.tcp[0], s.tcp[1], clearance_tcp_z(s2, scene, geo, s.picked))  # type: ignore[index,arg-type]
                s2 = replace(s2, tcp=tcp, objects=_carry(s2, s.objects, tcp, scene, geo))
            return s2
        return replace(s, gripper="closed", picked=None, picked_at=None)
    if isinstance(step, Pick):
        oid = held_name(step.target, targets.get("target"))
        tcp = None
        if absolute and oid in s.objects:
            c = s.objects[oid].center
            tcp = (c[0], c[1], c[2] + grasp_offset(scene, oid, geo))  # type: ignore[arg-type]
        return replace(s, picked=oid, picked_at=i, pick_without_put=i, tcp=tcp)
    if isinstance(step, Put):
        xy = target_xy(s, targets.get("target"))
        s2 = replace(s, placed=s.holding is not None, pick_without_put=None, unreleased_put=i, picked=None)
        if not absolute or xy is None or s.holding is None:
            return replace(s2, tcp=None)
        r = targets["target"]
        if r.kind == "object" and r.object_id != s.holding and r.object_id in s.objects:
            base, support = top_of(s, scene, r.object_id), r.object_id  # type: ignore[arg-type]
        else:
            base, support = scene.table_height, "table"  # type: ignore[union-attr]
        center = (xy[0], xy[1], base + half_height(scene, s.holding))  # type: ignore[arg-type]
        objects = dict(s.objects)
        objects[s.holding] = ObjectPose(center, support)
        return replace(s2, tcp=(center[0], center[1], center[2] + grasp_offset(scene, s.holding, geo)), objects=objects)  # type: ignore[arg-type]
    if isinstance(step, Pour):
        tcp = hover(target_xy(s, targets.get("target")), s.holding, s)
        return replace(s, placed=False, tcp=tcp, objects=_carry(s, s.objects, tcp, scene, geo))
    if isinstance(step, Swap):
        ra, rb = targets.get("a"), targets.get("b")
        s2 = replace(s, gripper="open", holding=None, placed=False, picked=None, opened_once=True)
        if absolute and ra is not None and rb is not None and ra.object_id in s.objects and rb.object_id in s.objects:
            objects = dict(s.objects)
            pa, pb = s.objects[ra.object_id], s.objects[rb.object_id]  # type: ignore[index]
            ha, hb = half_height(scene, ra.object_id), half_height(scene, rb.object_id)  # type: ignore[arg-type]
            objects[ra.object_id] = ObjectPose((pb.center[0], pb.center[1], pb.center[2] - hb + ha), pb.support)  # type: ignore[index]
            objects[rb.object_id] = ObjectPose((pa.center[0], pa.center[1], pa.center[2] - ha + hb), pa.support)  # type: ignore[index]
            s2 = replace(s2, objects=objects)
            return replace(s2, tcp=hover((pb.center[0], pb.center[1]), None, s2))
        return replace(s2, tcp=None)
    if isinstance(step, MoveTo):
        tcp = hover(target_xy(s, targets.get("target")), s.holding, s)
        return replace(s, placed=False, picked=None, tcp=tcp, objects=_carry(s, s.objects, tcp, scene, geo))
    if isinstance(step, Move):
        d = step.offset.base_vector()
        moved = any(abs(x) > 1e-12 for x in d)
        if s.tcp is None:  # where the TCP is is unknown, but a zero offset still leaves everything as it was
            return replace(s, placed=s.placed and not moved, picked=s.picked if not moved else None)
        tcp = (s.tcp[0] + d[0], s.tcp[1] + d[1], s.tcp[2] + d[2])
        return replace(s, placed=s.placed and not moved, picked=s.picked if not moved else None, tcp=tcp, objects=_carry(s, s.objects, tcp, scene, geo))
    assert isinstance(step, Rotate)
    return s
