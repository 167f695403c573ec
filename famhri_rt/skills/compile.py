"""Primitive -> motion segments, following ARCHITECTURE.md's primitive table.

- pick: rise to clearance, travel above the object, descend to the grasp pose
  (the object's shape centre), fingers open;
- close_gripper: close; right after a pick, grasp and lift to clearance;
- put: carry at clearance above the place point, lower the object until its
  bottom is ``place_gap`` above the support;
- open_gripper: open; after a put, release and retreat to clearance;
- pour: carry the cup (held near its rim) to where its stream lands on the
  target, low enough for a short fall and high enough for the tilted hand,
  tilt about the horizontal radial axis (from the base towards the target),
  slowly once the liquid nears the rim, hold, tilt back, and end above the
  target at clearance;
- swap(a, b): a to a free spot, b to a's place, a to b's place;
- move_to: hover above the target at clearance; move: a straight line by the
  offset; rotate: turn the gripper about the vertical by the angle.

Clearance is the verifier's (:func:`famhri_rt.dsl.state.clearance_tcp_z`):
the fingertips and any held object stay ``margin`` above the tallest other
object during horizontal travel.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from famhri_rt.dsl.primitives import CloseGripper, Move, MoveTo, OpenGripper, Pick, Plan, Pour, Put, Rotate, Swap
from famhri_rt.dsl.resolve import Resolved, resolve
from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.state import ObjectPose, PlanState, clearance_tcp_z, grasp_offset, half_height, hang, target_xy, top_of

from .config import SkillConfig
from .free_spot import free_spot
from .hand_profile import hand_drop
from .hand_yaw import clear_yaw, wrist_turn
from .pour_aim import landing_offset
from .pour_side import pour_sign
from .placement import place_xy
from .segment import Segment, down_with_yaw, rot_axis, rot_z, yaw_of

LIQUID, TABLE = "liquid", "table"
#: Height (m) of the hand's underside above the TCP (the fingers' base).
HAND_BOTTOM_ABOVE_TCP = 0.058
#: A turn about the vertical (rad) above which travel splits it in two.
SPLIT_TURN = 0.75 * np.pi


class SkillError(RuntimeError):
    """A step cannot be turned into motion (e.g. its target no longer resolves)."""


class _Builder:
    """Appends segments while tracking the commanded TCP pose."""

    def __init__(self, step: int, pos: np.ndarray, rot: np.ndarray) -> None:
        self.step, self.pos, self.rot = step, np.asarray(pos, float).copy(), np.asarray(rot, float).copy()
        self.out: list[Segment] = []

    def move(self, name: str, pos: np.ndarray, rot: np.ndarray | None = None, **kw: object) -> None:
        rot = self.rot if rot is None else rot
        self.out.append(Segment("move", name, self.step, position=np.asarray(pos, float), rotation=np.asarray(rot, float), **kw))  # type: ignore[arg-type]
        self.pos, self.rot = np.asarray(pos, float), np.asarray(rot, float)

    def gripper(self, name: str, width: float, force: float, **kw: object) -> None:
        self.out.append(Segment("gripper", name, self.step, width=width, force=force, **kw))  # type: ignore[arg-type]

    def wait(self, name: str, duration: float, **kw: object) -> None:
        self.out.append(Segment("wait", name, self.step, duration=duration, **kw))  # type: ignore[arg-type]

    def turn_to(self, yaw: float, xy: tuple[float, float]) -> tuple[np.ndarray, float]:
        """The down-pointing rotation at ``xy`` for a grasp of yaw ``yaw`` (modulo pi), and the turn (rad,
        unwrapped) from the current yaw that keeps the wrist in range (:func:`~.hand_yaw.wrist_turn`)."""
        now = yaw_of(self.rot)
        turn = wrist_turn(yaw, xy, now, (float(self.pos[0]), float(self.pos[1])))
        return down_with_yaw(now + turn), turn

    def travel(self, xy: tuple[float, float], z: float, rot: np.ndarray, holding: str | None, ok: frozenset[str], name: str,
               turn: float = 0.0) -> None:
        """Rise to ``z`` if below it, then go to ``(xy, z)`` turning to ``rot`` on the way. A turn about the
        vertical of more than ``SPLIT_TURN`` (``turn``, rad, unwrapped) is made half on the spot at ``z``
        first, so that each segment's shortest rotation turns the way intended."""
        if self.pos[2] < z - 1e-3:
            self.move("rise", np.array([self.pos[0], self.pos[1], z]), holding=holding, contact_ok=ok, transit=True)
        if abs(turn) > SPLIT_TURN:
            self.move("turn", self.pos, rot_z(turn / 2.0) @ self.rot, holding=holding, contact_ok=ok, transit=True)
        self.move(name, np.array([xy[0], xy[1], z]), rot, holding=holding, contact_ok=ok, transit=True)


def _any_yaw(scene: Scene, oid: str) -> bool:
    """True when every gripper yaw grips ``oid`` alike (a cylinder, a square box, an unknown object)."""
    o = scene.object(oid)
    return o is None or o.shape == "cylinder" or abs(o.size[0] - o.size[1]) < 1e-3


def _grasp_yaw(scene: Scene, oid: str, current: float) -> float:
    """Gripper yaw (rad) for a grasp: across a box's narrow side (the equivalent yaw nearest ``current``), else ``current``."""
    if _any_yaw(scene, oid):
        return current
    o = scene.object(oid)
    assert o is not None
    base = o.yaw + (np.pi / 2 if o.size[0] < o.size[1] else 0.0)
    return current + float((base - current + np.pi / 2) % np.pi - np.pi / 2)


def _resolve(step_target: object, scene: Scene, need_object: bool) -> Resolved:
    r = resolve(step_target, scene, need_object)  # type: ignore[arg-type]
    if not isinstance(r, Resolved):
        raise SkillError(f"{r.code}: {r.message}")
    return r


def _support_chain(state: PlanState, oid: str) -> frozenset[str]:
    """``oid`` and everything under it down to the table (a fruit, its plate, the table)."""
    out, cur = {oid, TABLE}, oid
    while cur in state.objects and state.objects[cur].support not in ("gripper", TABLE, *out):
        cur = state.objects[cur].support
        out.add(cur)
    return frozenset(out)


def compile_step(plan: Plan, index: int, state: PlanState, scene: Scene, tcp_pos: np.ndarray, tcp_rot: np.ndarray, cfg: SkillConfig = SkillConfig()) -> list[Segment]:
    """Segments for step ``index`` of a verified plan, from the state and TCP pose before it."""
    step = plan.steps[index]
    geo = cfg.geometry
    b = _Builder(index, tcp_pos, tcp_rot)
    held = state.holding
    if isinstance(step, Pick):
        oid = _resolve(step.target, scene, True).object_id
        assert oid is not None
        c = np.asarray(state.objects[oid].center) + np.array([0.0, 0.0, grasp_offset(scene, oid, geo)])
        yaw = _grasp_yaw(scene, oid, yaw_of(b.rot))
        if _any_yaw(scene, oid):  # turn the hand's long side away from the neighbours
            yaw = clear_yaw(state, scene, (c[0], c[1]), yaw, c[2] + HAND_BOTTOM_ABOVE_TCP, frozenset({oid}))
        rot, turn = b.turn_to(yaw, (c[0], c[1]))
        b.travel((c[0], c[1]), clearance_tcp_z(state, scene, geo, None), rot, None, frozenset({LIQUID}), "approach", turn)
        b.move("descend", c, speed=cfg.descend_speed, approach=frozenset({oid}), contact_ok=frozenset({oid, LIQUID}), transit=True)
    elif isinstance(step, CloseGripper):
        if state.picked is not None and held is None:
            oid = state.picked
            under = _support_chain(state, oid)
            b.gripper("grasp", 0.0, cfg.grasp_force, holding=oid, contact_ok=under | {LIQUID})
            lifted = replace(state, holding=oid)
            z = clearance_tcp_z(lifted, scene, geo, oid)
            b.move("lift", np.array([b.pos[0], b.pos[1], z]), speed=cfg.descend_speed, holding=oid, contact_ok=under | {LIQUID}, transit=False)
        else:
            b.gripper("close", 0.0, cfg.grasp_force, holding=held, contact_ok=frozenset({held, LIQUID} - {None}))  # type: ignore[arg-type]
    elif isinstance(step, OpenGripper):
        if held is not None and state.placed:
            under = _support_chain(state, held)
            b.gripper("release", cfg.open_width, 0.0, approach=frozenset({held}), contact_ok=under | {LIQUID})
            after = replace(state, holding=None, placed=False)
            z = clearance_tcp_z(after, scene, geo, None)
            b.move("retreat", np.array([b.pos[0], b.pos[1], z]), speed=cfg.descend_speed, approach=frozenset({held}), contact_ok=under | {LIQUID}, transit=True)
        else:
            b.gripper("open", cfg.open_width, 0.0, contact_ok=frozenset({LIQUID}))
    elif isinstance(step, Put):
        _put(b, plan, index, state, scene, _resolve(step.target, scene, False), cfg)
    elif isinstance(step, Pour):
        _pour(b, state, scene, _resolve(step.target, scene, True), cfg)
    elif isinstance(step, Swap):
        _swap(b, plan, index, state, scene, _resolve(step.a, scene, True), _resolve(step.b, scene, True), cfg)
    elif isinstance(step, MoveTo):
        xy = target_xy(state, _resolve(step.target, scene, False))
        assert xy is not None
        b.travel(xy, clearance_tcp_z(state, scene, geo, held), b.rot, held, frozenset({LIQUID} | ({held} if held else set())), "hover")
    elif isinstance(step, Move):
        d = np.asarray(step.offset.base_vector())
        ok = frozenset({LIQUID} | ({held} if held else set()))
        b.move("move", b.pos + d, holding=held, contact_ok=ok, transit=True)
    elif isinstance(step, Rotate):
        ok = frozenset({LIQUID} | ({held} if held else set()))
        b.move("rotate", b.pos, rot_z(np.deg2rad(step.degrees)) @ b.rot, holding=held, contact_ok=ok, transit=True)
    return b.out


def _put(b: _Builder, plan: Plan, index: int, state: PlanState, scene: Scene, target: Resolved, cfg: SkillConfig) -> None:
    held = state.holding
    assert held is not None
    geo = cfg.geometry
    xy = place_xy(plan, index, state, scene, target, cfg)
    if target.kind == "object" and target.object_id != held:
        base, support = top_of(state, scene, target.object_id), _support_chain(state, target.object_id)  # type: ignore[arg-type]
    else:
        base, support = scene.table_height, frozenset({TABLE})
    z = base + hang(scene, held, geo) + cfg.place_gap
    yaw = yaw_of(b.rot)
    if _any_yaw(scene, held):  # the held object turns with the hand
        yaw = clear_yaw(state, scene, xy, yaw, z + HAND_BOTTOM_ABOVE_TCP, support | {held})
    rot, turn = b.turn_to(yaw, xy)
    b.travel(xy, clearance_tcp_z(state, scene, geo, held), rot, held, frozenset({held, LIQUID}), "carry", turn)
    b.move("place", np.array([xy[0], xy[1], z]), speed=cfg.descend_speed, holding=held, approach=support, contact_ok=support | {held, LIQUID})


def _pour(b: _Builder, state: PlanState, scene: Scene, target: Resolved, cfg: SkillConfig) -> None:
    """Pour the held cup onto the target.

    The tilt is ``pour_tilt`` about the horizontal radial axis r = (x, y, 0) / |(x, y)| of the target
    (the hand swings sideways and the wrist turns about an axis along the arm's reach, which keeps the
    Panda's wrist joints mid-range at every azimuth): right-handed, unless a neighbour stands in the
    swinging hand's way on that side and the other side is clearer (:func:`~.pour_side.pour_sign`). The
    TCP is placed so that the stream lands on the target (:func:`~famhri_rt.skills.pour_aim.landing_offset`) at a height where the upright cup clears the
    target (``max(pour_lift, hang + margin)`` above its top) and the tilted hand and wrist clear the table by
    ``pour_table_clearance`` (:func:`~famhri_rt.skills.hand_profile.hand_drop`). Carry there at clearance,
    lower, tilt quickly to ``pour_start`` (before the liquid reaches the rim), then at ``pour_turn_speed`` to
    the full tilt so it flows out gently, hold ``pour_hold``, tilt back, hover above the target at clearance.
    """
    held = state.holding
    assert held is not None and target.object_id is not None
    geo = cfg.geometry
    t = np.asarray(state.objects[target.object_id].center)
    radial = np.array([t[0], t[1], 0.0]) / max(float(np.hypot(t[0], t[1])), 1e-9)
    upright, turn = b.turn_to(yaw_of(b.rot), (t[0], t[1]))
    cup = scene.object(held)
    radius = min(cup.size[0], cup.size[1]) / 2.0 if cup is not None else 0.0
    z_clear = clearance_tcp_z(state, scene, geo, held)

    def pose_for(sign: float) -> tuple[np.ndarray, np.ndarray]:
        tilted = rot_axis(radial, sign * cfg.pour_tilt) @ upright
        spot = t[:2] - landing_offset(tilted, geo.grasp_below_top, radius, cfg.pour_throw)
        z = max(top_of(state, scene, target.object_id) + max(cfg.pour_lift, hang(scene, held, geo) + geo.margin),
                scene.table_height + hand_drop(tilted) + cfg.pour_table_clearance)
        return np.array([spot[0], spot[1], z]), tilted

    sign = pour_sign(pose_for, state, scene, {held} | _support_chain(state, target.object_id))
    p_pour, tilted = pose_for(sign)
    spot, z_pour = p_pour[:2], float(p_pour[2])
    ok = frozenset({held, LIQUID})
    b.travel((spot[0], spot[1]), z_clear, upright, held, ok, "carry", turn)
    if abs(z_pour - b.pos[2]) > 1e-4:
        b.move("pour-height", np.array([spot[0], spot[1], z_pour]), holding=held, contact_ok=ok, transit=True)
    b.move("tilt", b.pos, rot_axis(radial, sign * min(cfg.pour_start, cfg.pour_tilt)) @ upright, holding=held,
           contact_ok=ok)
    b.move("pour-tilt", b.pos, tilted, turn_speed=cfg.pour_turn_speed, holding=held, contact_ok=ok)
    b.wait("pour", cfg.pour_hold, holding=held, contact_ok=ok)
    b.move("tilt-back", b.pos, upright, holding=held, contact_ok=ok)
    b.move("hover", np.array([t[0], t[1], z_clear]), holding=held, contact_ok=ok, transit=True)


def _swap(b: _Builder, plan: Plan, index: int, state: PlanState, scene: Scene, ra: Resolved, rb: Resolved, cfg: SkillConfig) -> None:
    """a -> free spot, b -> a's place, a -> b's place, each a pick, grasp, put, release."""
    a, bb = ra.object_id, rb.object_id
    assert a is not None and bb is not None
    pa, pb = state.objects[a], state.objects[bb]
    spot = free_spot(state, scene, a, cfg.free_spot_gap, avoid=((pa.center[0], pa.center[1]), (pb.center[0], pb.center[1])))
    s = state
    for oid, xy in ((a, spot), (bb, (pa.center[0], pa.center[1])), (a, (pb.center[0], pb.center[1]))):
        s = _transfer(b, plan, index, s, scene, oid, xy, cfg)


def _transfer(b: _Builder, plan: Plan, index: int, s: PlanState, scene: Scene, oid: str, xy: tuple[float, float], cfg: SkillConfig) -> PlanState:
    """Pick ``oid``, grasp, put it on the table at ``xy``, release; returns the state after."""
    s = replace(s, gripper="open", holding=None, placed=False)
    _extend(b, compile_step(Plan(steps=[Pick(target=oid)]), 0, s, scene, b.pos, b.rot, cfg))
    s = replace(s, picked=oid)
    _extend(b, compile_step(Plan(steps=[CloseGripper()]), 0, s, scene, b.pos, b.rot, cfg))
    s = _with_pose(replace(s, gripper="closed", holding=oid, picked=None), oid, ObjectPose(tuple(b.pos), "gripper"))  # type: ignore[arg-type]
    _put(b, plan, index, s, scene, Resolved("position", xy=xy), cfg)
    s = _with_pose(replace(s, placed=True), oid, ObjectPose((xy[0], xy[1], scene.table_height + half_height(scene, oid)), TABLE))
    _extend(b, compile_step(Plan(steps=[OpenGripper()]), 0, s, scene, b.pos, b.rot, cfg))
    b.out = [replace(seg, step=index) for seg in b.out]
    return replace(s, holding=None, placed=False)


def _extend(b: _Builder, segments: list[Segment]) -> None:
    """Append ``segments`` and follow the TCP to where the last move leaves it."""
    b.out.extend(segments)
    for seg in reversed(segments):
        if seg.kind == "move":
            b.pos, b.rot = seg.position, seg.rotation  # type: ignore[assignment]
            break


def _with_pose(s: PlanState, oid: str, pose: ObjectPose) -> PlanState:
    objects = dict(s.objects)
    objects[oid] = pose
    return replace(s, objects=objects)
