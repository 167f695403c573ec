"""Resolve a plan target against the scene: which object, or which table point.

Rules (the DSL issue): an id names a scene object; a pixel names the smallest
object whose robot-image box contains it, else, when the scene has a camera,
the table point under it (ray-plane intersection at ``table_height``); a table
position is ``(x, y)`` on the table. Without a scene nothing is looked up and
the target stays ``unknown``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Literal

from .scene import Scene, SceneObject
from .targets import PixelTarget, TableTarget, Target, describe


@dataclass(frozen=True)
class Resolved:
    """What a target names: an object, a table point ``xy`` (m), or unknown (no scene)."""

    kind: Literal["object", "position", "unknown"]
    object_id: str | None = None
    xy: tuple[float, float] | None = None
    via_pixel: bool = False


@dataclass(frozen=True)
class Unresolved:
    """Why a target names nothing usable: a code, a message and a hint."""

    code: str
    message: str
    hint: str | None = None


#: Target fields of each action and whether they must name an object (pick, pour, swap) or may be a table position.
TARGET_FIELDS: dict[str, tuple[tuple[str, bool], ...]] = {
    "pick": (("target", True),),
    "pour": (("target", True),),
    "swap": (("a", True), ("b", True)),
    "put": (("target", False),),
    "move_to": (("target", False),),
}


def resolve_step(step: object, scene: Scene | None) -> tuple[dict[str, Resolved], dict[str, Unresolved]]:
    """Resolve every target field of ``step``: what resolved, and what did not (by field)."""
    ok: dict[str, Resolved] = {}
    bad: dict[str, Unresolved] = {}
    for name, need_object in TARGET_FIELDS.get(getattr(step, "action", ""), ()):
        r = resolve(getattr(step, name), scene, need_object)
        if isinstance(r, Resolved):
            ok[name] = r
        else:
            bad[name] = r
    return ok, bad


def _id_list(scene: Scene) -> str:
    return ", ".join(scene.ids) if scene.objects else "no objects"


def resolve(target: Target, scene: Scene | None, need_object: bool) -> Resolved | Unresolved:
    """Resolve ``target``; ``need_object`` for pick, pour and swap (no table positions)."""
    if isinstance(target, str):
        if scene is None:
            return Resolved("object", object_id=target)
        if scene.object(target) is None:
            return Unresolved("FAM101", f"unknown object {json.dumps(target)}; the scene has {_id_list(scene)}", _closest_hint(target, scene))
        return Resolved("object", object_id=target)
    if isinstance(target, TableTarget):
        if need_object:
            return Unresolved("FAM109", f"{describe(target)} is a table position; this action needs an object", "name an object id or its pixel")
        return Resolved("position", xy=target.table)
    assert isinstance(target, PixelTarget)
    if scene is None:
        return Resolved("unknown", via_pixel=True)
    u, v = target.pixel
    cam = scene.camera
    if cam is not None and not cam.in_image(u, v):
        return Unresolved("FAM110", f"{describe(target)} is outside the {cam.width}x{cam.height} robot image")
    obj = scene.object_at_pixel(u, v)
    if obj is not None:
        return Resolved("object", object_id=obj.id, via_pixel=True)
    if need_object:
        return Unresolved("FAM102", f"{describe(target)} hits no object", _nearest_box_hint(u, v, scene))
    if cam is None:
        return Unresolved("FAM103", f"{describe(target)} hits no object, and without a camera in the scene it cannot be a table position", "give the scene's camera or use {\"table\": [x, y]}")
    xy = cam.pixel_to_plane(u, v, scene.table_height)
    if xy is None:
        return Unresolved("FAM103", f"the ray of {describe(target)} does not meet the table")
    return Resolved("position", xy=xy, via_pixel=True)


def _closest_hint(name: str, scene: Scene) -> str | None:
    import difflib

    m = difflib.get_close_matches(name, scene.ids, n=1, cutoff=0.5)
    return f"did you mean {m[0]}?" if m else None


def _nearest_box_hint(u: float, v: float, scene: Scene) -> str | None:
    best: tuple[float, SceneObject] | None = None
    for o in scene.objects:
        if o.image_box is None:
            continue
        x0, y0, x1, y1 = o.image_box
        d = ((max(x0 - u, 0, u - x1)) ** 2 + (max(y0 - v, 0, v - y1)) ** 2) ** 0.5
        if best is None or d < best[0]:
            best = (d, o)
    return f"nearest object box: {best[1].id}, {best[0]:.0f} px away" if best else None
