"""Scenes and plans shared by the DSL tests.

Scenes are built here, not read from files: a small builder places cups,
fruits and plates on the table and computes each object's robot-image box by
projecting its bounding box through a pinhole camera (written out below, not
taken from the code under test). The default scene has no ``gripper`` entry,
so the starting gripper state is unknown, as in the mutation tests of the DSL
issue.

Plans are lists of canonical step dictionaries; :func:`paper_shape` rewrites
one into the one-key shapes of the paper's prompt (``{"Pick": [[u, v]]}``).
"""

from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from famhri_rt.dsl.scene import Scene

_S = math.sqrt(0.5)

#: Robot camera 1.25 m in front of the base, 0.75 m up, looking back at the
#: table 45 degrees down (OpenCV axes: image right = base +y, image down =
#: forward-and-down, optical axis = backward-and-down).
CAMERA: dict[str, Any] = {
    "width": 1280,
    "height": 720,
    "fx": 915.0,
    "fy": 915.0,
    "cx": 640.0,
    "cy": 360.0,
    "T_base_camera": [
        [0.0, _S, -_S, 1.25],
        [1.0, 0.0, 0.0, 0.0],
        [0.0, -_S, -_S, 0.75],
        [0.0, 0.0, 0.0, 1.0],
    ],
}

WORKSPACE: dict[str, Any] = {"min": [0.20, -0.50, 0.0], "max": [0.80, 0.50, 0.60]}


def project(p: tuple[float, float, float], camera: dict[str, Any] = CAMERA) -> tuple[float, float]:
    """Pixel of base-frame point ``p`` (pinhole model, OpenCV axes)."""
    T = np.asarray(camera["T_base_camera"], dtype=float)
    x, y, z = T[:3, :3].T @ (np.asarray(p, dtype=float) - T[:3, 3])
    assert z > 0, "point behind the camera"
    return camera["fx"] * x / z + camera["cx"], camera["fy"] * y / z + camera["cy"]


@dataclass(frozen=True)
class Obj:
    """An object to place: id, category, table position (m), size (m), flags; ``on`` another object."""

    id: str
    category: str
    xy: tuple[float, float]
    size: tuple[float, float, float]
    shape: str = "box"
    graspable: bool = True
    receptacle: bool = False
    pourable: bool = False
    on: str | None = None
    yaw: float = 0.0


def cup(id: str, x: float, y: float) -> Obj:
    return Obj(id, "cup", (x, y), (0.06, 0.06, 0.095), "cylinder", pourable=True)


def fruit(id: str, x: float, y: float, on: str | None = None) -> Obj:
    return Obj(id, "fruit", (x, y), (0.055, 0.055, 0.055), on=on)


def plate(id: str, x: float, y: float) -> Obj:
    return Obj(id, "plate", (x, y), (0.21, 0.21, 0.02), "cylinder", graspable=False, receptacle=True)


#: The S3-like table of the examples: two cups, two fruits, two plates.
S3_OBJECTS: tuple[Obj, ...] = (
    cup("cup_1", 0.45, 0.22),
    cup("cup_2", 0.60, 0.25),
    fruit("apple_1", 0.42, -0.02),
    fruit("banana_1", 0.58, 0.05),
    plate("plate_1", 0.45, -0.28),
    plate("plate_2", 0.65, -0.22),
)


def scene_dict(
    objects: tuple[Obj, ...] | list[Obj] = S3_OBJECTS,
    *,
    camera: bool = True,
    image_boxes: bool = True,
    gripper: dict[str, Any] | None = None,
    tcp: list[float] | None = None,
    table_height: float = 0.0,
    workspace: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Scene JSON with positions stacked on supports and image boxes projected through :data:`CAMERA`."""
    tops: dict[str, float] = {}
    out_objects = []
    for o in objects:
        base = tops[o.on] if o.on else table_height
        z = base + o.size[2] / 2.0
        tops[o.id] = base + o.size[2]
        entry: dict[str, Any] = {
            "id": o.id,
            "category": o.category,
            "shape": o.shape,
            "position": [o.xy[0], o.xy[1], z],
            "yaw": o.yaw,
            "size": list(o.size),
            "graspable": o.graspable,
            "receptacle": o.receptacle,
            "pourable": o.pourable,
        }
        if image_boxes:
            hx, hy = o.size[0] / 2.0, o.size[1] / 2.0
            corners = [(o.xy[0] + sx * hx, o.xy[1] + sy * hy, zz) for sx in (-1, 1) for sy in (-1, 1) for zz in (base, base + o.size[2])]
            px = [project(c) for c in corners]
            entry["image_box"] = [min(p[0] for p in px), min(p[1] for p in px), max(p[0] for p in px), max(p[1] for p in px)]
        out_objects.append(entry)
    d: dict[str, Any] = {"table_height": table_height, "workspace": copy.deepcopy(workspace or WORKSPACE), "objects": out_objects}
    if camera:
        d["camera"] = copy.deepcopy(CAMERA)
    if gripper is not None:
        d["gripper"] = gripper
    if tcp is not None:
        d["tcp"] = tcp
    return d


def make_scene(objects: tuple[Obj, ...] | list[Obj] = S3_OBJECTS, **kw: Any) -> Scene:
    """:func:`scene_dict` validated into a :class:`Scene`."""
    return Scene.model_validate(scene_dict(objects, **kw))


def box_of(scene: Scene, object_id: str) -> tuple[float, float, float, float]:
    o = scene.object(object_id)
    assert o is not None and o.image_box is not None
    return o.image_box


def _smallest_box_at(scene: Scene, u: float, v: float) -> str | None:
    """Reference rule, written out: the id of the smallest image box containing ``(u, v)``."""
    best: tuple[float, str] | None = None
    for o in scene.objects:
        if o.image_box is None:
            continue
        x0, y0, x1, y1 = o.image_box
        if x0 <= u <= x1 and y0 <= v <= y1:
            area = (x1 - x0) * (y1 - y0)
            if best is None or area < best[0]:
                best = (area, o.id)
    return best[1] if best else None


def pixel_of(scene: Scene, object_id: str) -> list[float]:
    """A whole-number pixel that names ``object_id`` (the smallest box there), near its box centre."""
    x0, y0, x1, y1 = box_of(scene, object_id)
    cu, cv = (x0 + x1) / 2.0, (y0 + y1) / 2.0
    candidates = sorted(
        ((u, v) for u in range(math.ceil(x0), math.floor(x1) + 1, 2) for v in range(math.ceil(y0), math.floor(y1) + 1, 2)),
        key=lambda p: (p[0] - cu) ** 2 + (p[1] - cv) ** 2,
    )
    for u, v in candidates:
        if _smallest_box_at(scene, u, v) == object_id:
            return [float(u), float(v)]
    raise AssertionError(f"no pixel names {object_id}")


def table_pixel(scene: Scene, xy: tuple[float, float]) -> list[float]:
    """The whole-number pixel of table point ``xy``; it must hit no image box."""
    u, v = project((xy[0], xy[1], scene.table_height))
    px = [float(round(u)), float(round(v))]
    assert _smallest_box_at(scene, *px) is None, f"table point {xy} is covered by an object box"
    return px


# ---------------------------------------------------------------- plans

OPEN: dict[str, Any] = {"action": "open_gripper"}
CLOSE: dict[str, Any] = {"action": "close_gripper"}


def pick(t: Any) -> dict[str, Any]:
    return {"action": "pick", "target": t}


def put(t: Any) -> dict[str, Any]:
    return {"action": "put", "target": t}


def pour(t: Any) -> dict[str, Any]:
    return {"action": "pour", "target": t}


def swap(a: Any, b: Any) -> dict[str, Any]:
    return {"action": "swap", "a": a, "b": b}


def move_to(t: Any) -> dict[str, Any]:
    return {"action": "move_to", "target": t}


def move(up: float = 0.0, right: float = 0.0, forward: float = 0.0) -> dict[str, Any]:
    return {"action": "move", "offset": {"up": up, "right": right, "forward": forward}}


def rotate(deg: float) -> dict[str, Any]:
    return {"action": "rotate", "degrees": deg}


def table(x: float, y: float) -> dict[str, Any]:
    return {"table": [x, y]}


def pixel(p: list[float]) -> dict[str, Any]:
    return {"pixel": list(p)}


#: A free table spot in the S3 scene (the "there" of "put this there").
FREE_SPOT = (0.62, -0.02)
#: Free spots where a cup is set down after pouring (beside where it stood).
CUP_SPOTS = {"cup_1": (0.30, 0.25), "cup_2": (0.70, 0.40)}


@dataclass(frozen=True)
class PlanCase:
    """A plan for one command of the paper's appendix table."""

    name: str
    command: str
    steps: list[dict[str, Any]] = field(default_factory=list)


def appendix_plans(scene: Scene) -> list[PlanCase]:
    """Plans (object ids) for every command of the paper's appendix table, for the S3 scene."""
    return [
        PlanCase("pick_up", "Pick this up", [OPEN, pick("apple_1"), CLOSE]),
        PlanCase("put_on_plate", "Put this on the plate", [OPEN, pick("apple_1"), CLOSE, put("plate_1"), OPEN]),
        PlanCase(
            "put_then_pour",
            "Put this on the plate, then pour from this cup on it",
            [OPEN, pick("banana_1"), CLOSE, put("plate_1"), OPEN, pick("cup_1"), CLOSE, pour("banana_1"), put(table(*CUP_SPOTS["cup_1"])), OPEN],
        ),
        PlanCase("put_this_there", "Put this there", [OPEN, pick("apple_1"), CLOSE, put(table(*FREE_SPOT)), OPEN]),
        PlanCase(
            "two_on_one_plate",
            "Put this and this on the plate",
            [OPEN, pick("apple_1"), CLOSE, put("plate_1"), OPEN, pick("banana_1"), CLOSE, put("plate_1"), OPEN],
        ),
        PlanCase(
            "one_on_each_plate",
            "Put this on this plate, then this on that plate",
            [OPEN, pick("apple_1"), CLOSE, put("plate_1"), OPEN, pick("banana_1"), CLOSE, put("plate_2"), OPEN],
        ),
        PlanCase("lift_and_turn", "Grab this, lift it by 10 cm and turn it by 90 degrees", [OPEN, pick("apple_1"), CLOSE, move(up=0.10), rotate(90)]),
        PlanCase("swap", "Swap these two", [OPEN, swap("apple_1", "banana_1")]),
        PlanCase("show_me", "Show me the cup", [move_to("cup_2")]),
        PlanCase("hungry", "I'm hungry, I want to eat this with the plate", [OPEN, pick("apple_1"), CLOSE, put("plate_2"), OPEN]),
        PlanCase(
            "hungry_cream",
            "I want to eat this using the plate, with some cream from the cup on it",
            [OPEN, pick("apple_1"), CLOSE, put("plate_2"), OPEN, pick("cup_2"), CLOSE, pour("apple_1"), put(table(*CUP_SPOTS["cup_2"])), OPEN],
        ),
    ]


def with_pixels(steps: list[dict[str, Any]], scene: Scene) -> list[dict[str, Any]]:
    """The same plan with every object id replaced by a pixel that names it, and table spots by their pixel."""

    def conv(t: Any) -> Any:
        if isinstance(t, str):
            return pixel(pixel_of(scene, t))
        if isinstance(t, dict) and "table" in t:
            return pixel(table_pixel(scene, tuple(t["table"])))
        return t

    return [{k: (conv(v) if k in ("target", "a", "b") else v) for k, v in s.items()} for s in steps]


def paper_example(scene: Scene) -> PlanCase:
    """The paper's "please put the apple here on the table", in the prompt's shape."""
    steps = [OPEN, pick(pixel(pixel_of(scene, "apple_1"))), CLOSE, put(pixel(table_pixel(scene, FREE_SPOT))), OPEN]
    return PlanCase("paper_example", "Please put the apple here on the table", steps)


def all_plans(scene: Scene) -> list[PlanCase]:
    """Every appendix plan with ids, the same with pixels, and the paper's example."""
    named = appendix_plans(scene)
    pixels = [PlanCase(c.name + "_pixels", c.command, with_pixels(c.steps, scene)) for c in named]
    return [*named, *pixels, paper_example(scene)]


_PAPER_NAMES = {
    "open_gripper": "OpenGripper",
    "close_gripper": "CloseGripper",
    "pick": "Pick",
    "put": "Put",
    "pour": "Pour",
    "swap": "Swap",
    "move_to": "MoveTo",
    "move": "MoveXYZ",
    "rotate": "Rotate",
}


def _paper_target(t: Any) -> Any:
    if isinstance(t, dict) and "pixel" in t:
        return [list(t["pixel"])]
    return t  # ids and table positions keep their canonical form


def paper_step(s: dict[str, Any]) -> dict[str, Any]:
    """One canonical step in the paper's one-key shape (MoveXYZ: x up, y right, z forward)."""
    name = _PAPER_NAMES[s["action"]]
    a = s["action"]
    if a in ("open_gripper", "close_gripper"):
        return {name: []}
    if a == "swap":
        return {name: [_paper_target(s["a"]), _paper_target(s["b"])]}
    if a == "move":
        o = s["offset"]
        return {name: [[o.get("up", 0.0), o.get("right", 0.0), o.get("forward", 0.0)]]}
    if a == "rotate":
        return {name: [[s["degrees"]]]}
    return {name: _paper_target(s["target"])}


def paper_shape(steps: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """A plan as a bare list of one-key steps."""
    return [paper_step(s) for s in steps]


def doc(steps: list[dict[str, Any]], shape: str = "steps") -> str:
    """Plan text, one step per line: ``steps`` (canonical), ``plan`` (paper shape in a plan object) or ``list`` (bare paper list)."""
    if shape == "steps":
        body, head, tail = steps, '{"steps": [\n', "\n]}"
    elif shape == "plan":
        body, head, tail = paper_shape(steps), '{"plan": [\n', "\n]}"
    else:
        body, head, tail = paper_shape(steps), "[\n", "\n]"
    return head + ",\n".join("  " + json.dumps(s) for s in body) + tail


# ---------------------------------------------------------------- rule cases


@dataclass(frozen=True)
class RuleCase:
    """A rule with a plan that breaks it and a near-identical plan that keeps it.

    ``bad``/``good`` are canonical step lists (also run in the paper's shape)
    or raw text. ``step`` is where the finding must be (``None``: the whole
    document); ``field`` the step field it must point at (``None``: the step).
    ``scene`` names an entry of :func:`scene_named`.
    """

    code: str
    why: str
    bad: list[dict[str, Any]] | str
    good: list[dict[str, Any]] | str
    step: int | None
    field: str | None = None
    scene: str = "s3"

    @property
    def id(self) -> str:
        return f"{self.code}-{self.why}"


def _far_cup_objects() -> tuple[Obj, ...]:
    return (*S3_OBJECTS, cup("cup_far", 0.90, 0.30))


def _fruit_on_plate_objects() -> tuple[Obj, ...]:
    return (plate("plate_1", 0.45, -0.28), fruit("apple_1", 0.45, -0.28, on="plate_1"), cup("cup_1", 0.45, 0.22), fruit("banana_1", 0.58, 0.05))


_SCENE_FACTORIES = {
    "s3": lambda: make_scene(),
    "s3_open": lambda: make_scene(gripper={"state": "open", "holding": None}),
    "s3_closed": lambda: make_scene(gripper={"state": "closed", "holding": None}),
    "s3_holding_apple": lambda: make_scene(gripper={"state": "closed", "holding": "apple_1"}, tcp=[0.45, 0.0, 0.25]),
    "s3_no_camera": lambda: make_scene(camera=False),
    "far_cup": lambda: make_scene(_far_cup_objects()),
    "fruit_on_plate": lambda: make_scene(_fruit_on_plate_objects()),
    "low_ceiling": lambda: make_scene(workspace={"min": [0.2, -0.5, 0.0], "max": [0.8, 0.5, 0.15]}, tcp=[0.3, 0.0, 0.14]),
    "none": lambda: None,
}
_SCENE_CACHE: dict[str, Scene | None] = {}


def scene_named(name: str) -> Scene | None:
    """A scene of the rule tables by name (``none``: no scene)."""
    if name not in _SCENE_CACHE:
        _SCENE_CACHE[name] = _SCENE_FACTORIES[name]()
    return _SCENE_CACHE[name]


def resolve_pointer(value: Any, pointer: str) -> Any:
    """The value at JSON Pointer ``pointer`` (RFC 6901); ``KeyError`` when there is none."""
    if pointer == "":
        return value
    assert pointer.startswith("/"), pointer
    for token in pointer[1:].split("/"):
        token = token.replace("~1", "/").replace("~0", "~")
        if isinstance(value, list):
            if not token.isdigit() or int(token) >= len(value):
                raise KeyError(pointer)
            value = value[int(token)]
        elif isinstance(value, dict):
            if token not in value:
                raise KeyError(pointer)
            value = value[token]
        else:
            raise KeyError(pointer)
    return value


def check_rule_case(case: RuleCase) -> None:
    """The bad plan draws ``case.code`` at ``case.step`` (pointing at ``case.field``); the good one neither draws it nor has an error.

    Step lists are checked both as canonical ``{"steps": [...]}`` and as a bare list in the paper's shape.
    """
    from famhri_rt.dsl.analysis import analyse
    from famhri_rt.dsl.codes import CODES

    scene = scene_named(case.scene)
    shapes: tuple[str | None, ...] = (None,) if isinstance(case.bad, str) else ("steps", "list")
    for shape in shapes:
        text = case.bad if shape is None else doc(case.bad, shape)  # type: ignore[arg-type]
        a = analyse(text, scene)
        seen = [(d.code, d.step, d.pointer) for d in a.diagnostics]
        hits = [d for d in a.diagnostics if d.code == case.code and d.step == case.step]
        assert hits, f"[{shape}] expected {case.code} at step {case.step}, got {seen}\n{text}"
        d = hits[0]
        assert d.severity is CODES[case.code].severity
        assert d.line is not None and d.line >= 1 and d.column is not None and d.column >= 1
        if CODES[case.code].severity.value == "error":
            assert not a.ok
        if shape is not None and case.step is not None:
            base = f"/steps/{case.step}" if shape == "steps" else f"/{case.step}"
            if case.field is None:
                assert d.pointer == base, seen
            elif shape == "steps":
                assert d.pointer == f"{base}/{case.field}", seen
            else:
                assert d.pointer.startswith(base + "/"), seen
            resolve_pointer(json.loads(text), d.pointer)  # points at a value that is in the document
    for shape in shapes:
        text = case.good if shape is None else doc(case.good, shape)  # type: ignore[arg-type]
        a = analyse(text, scene)
        seen = [(d.code, d.step, d.message) for d in a.diagnostics]
        assert case.code not in [d.code for d in a.diagnostics], f"[{shape}] good plan draws {case.code}: {seen}"
        assert a.ok, f"[{shape}] good plan has errors: {seen}"
