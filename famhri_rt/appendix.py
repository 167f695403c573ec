"""Hand-written plans for the commands of the paper's appendix table, for any scene.

Each command names its scenario and builds its plan from the scene's objects
(ids ordered in the robot image, as the simulation names them), in the
paper's shapes where the command uses "this"/"there" (robot-image pixels):

===================  ========  ===================================================
command              scenario  plan
===================  ========  ===================================================
pick                 S2        open, pick fruit_1, close (ends holding, lifted)
put_on_plate         S3        open, pick fruit_1, close, put plate_1, open
put_then_pour        S4        ... fruit_1 onto plate_1, then pick cup_1, pour onto fruit_1
put_this_there       S3        pixel of fruit_1, put at the pixel of a free table spot
two_on_one_plate     S3        fruit_1 and fruit_2 onto plate_1
one_on_each_plate    S3        fruit_1 onto plate_1, fruit_2 onto plate_2
lift_and_turn        S2        grab cup_1, MoveXYZ up 0.10 m, rotate 90 degrees
swap                 S3        swap fruit_1 and fruit_2
===================  ========  ===================================================
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.state import initial_state
from famhri_rt.skills.free_spot import free_spot

Step = dict[str, Any]


def _pick_put(obj: Any, target: Any) -> list[Step]:
    return [{"action": "pick", "target": obj}, {"action": "close_gripper"}, {"action": "put", "target": target},
            {"action": "open_gripper"}]


def _pixel(scene: Scene, object_id: str) -> list[list[float]]:
    o = scene.object(object_id)
    assert o is not None and o.image_box is not None
    x0, y0, x1, y1 = o.image_box
    return [[round((x0 + x1) / 2, 1), round((y0 + y1) / 2, 1)]]


def _free_table_pixel(scene: Scene, object_id: str) -> list[list[float]]:
    """Pixel of a free table spot for ``object_id`` (robot camera), as "there" in the paper's form."""
    xy = free_spot(initial_state(scene), scene, object_id, gap=0.05)
    assert scene.camera is not None
    uv = scene.camera.project((xy[0], xy[1], scene.table_height))
    assert uv is not None
    return [[round(uv[0], 1), round(uv[1], 1)]]


def pick(scene: Scene) -> list[Step]:
    return [{"action": "open_gripper"}, {"action": "pick", "target": "fruit_1"}, {"action": "close_gripper"}]


def put_on_plate(scene: Scene) -> list[Step]:
    return [{"action": "open_gripper"}, *_pick_put("fruit_1", "plate_1")]


def put_then_pour(scene: Scene) -> list[Step]:
    return [{"action": "open_gripper"}, *_pick_put("fruit_1", "plate_1"), {"action": "pick", "target": "cup_1"},
            {"action": "close_gripper"}, {"action": "pour", "target": "fruit_1"}]


def put_this_there(scene: Scene) -> list[Step]:
    return [{"OpenGripper": []}, {"Pick": _pixel(scene, "fruit_1")}, {"CloseGripper": []},
            {"Put": _free_table_pixel(scene, "fruit_1")}, {"OpenGripper": []}]


def two_on_one_plate(scene: Scene) -> list[Step]:
    return [{"action": "open_gripper"}, *_pick_put("fruit_1", "plate_1"), *_pick_put("fruit_2", "plate_1")]


def one_on_each_plate(scene: Scene) -> list[Step]:
    return [{"action": "open_gripper"}, *_pick_put("fruit_1", "plate_1"), *_pick_put("fruit_2", "plate_2")]


def lift_and_turn(scene: Scene) -> list[Step]:
    return [{"OpenGripper": []}, {"Pick": _pixel(scene, "cup_1")}, {"CloseGripper": []}, {"MoveXYZ": [[0.10, 0.0, 0.0]]},
            {"Rotate": [[90]]}]


def swap(scene: Scene) -> list[Step]:
    return [{"action": "open_gripper"}, {"action": "swap", "a": "fruit_1", "b": "fruit_2"}]


#: command -> (scenario, plan builder)
COMMANDS: dict[str, tuple[str, Callable[[Scene], list[Step]]]] = {
    "pick": ("S2", pick),
    "put_on_plate": ("S3", put_on_plate),
    "put_then_pour": ("S4", put_then_pour),
    "put_this_there": ("S3", put_this_there),
    "two_on_one_plate": ("S3", two_on_one_plate),
    "one_on_each_plate": ("S3", one_on_each_plate),
    "lift_and_turn": ("S2", lift_and_turn),
    "swap": ("S3", swap),
}
