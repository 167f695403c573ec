"""Good inputs to mutate: one small valid example of every format a reader accepts.

The plans are the hand-written appendix plans (:mod:`famhri_rt.appendix`) on
the example scene, the files of ``examples/plans/`` when the source tree is
there, and the paper's loose shapes. The other seeds are written here, small
and valid, so that a mutation lands near the paths a real file takes: whisper
JSON, the paper's word CSV, Aria's ``speech.csv``, the three MPS eye-gaze
schemas, a closed-loop trajectory, online calibration JSON lines (fisheye and
pinhole), ``famhri fuse`` cases, ``famhri command`` lines and command-agent
answers in both shapes.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path
from typing import Any

_ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = _ROOT / "examples"

#: A scene with the appendix's object ids when ``examples/scene.json`` is not there (no camera).
_FALLBACK_SCENE: dict[str, Any] = {
    "table_height": 0.0,
    "workspace": {"min": [0.2, -0.5, 0.0], "max": [0.8, 0.5, 0.6]},
    "objects": [
        {"id": i, "category": i.split("_")[0], "shape": s, "position": [x, y, h / 2], "yaw": 0.0, "size": [d, d, h],
         "image_box": [u, v, u + 60, v + 80], "graspable": i[0] != "p", "receptacle": i[0] == "p", "pourable": i[0] == "c"}
        for i, s, x, y, d, h, u, v in (
            ("cup_1", "cylinder", 0.45, 0.22, 0.06, 0.095, 795, 252), ("cup_2", "cylinder", 0.6, 0.25, 0.06, 0.095, 839, 342),
            ("fruit_1", "box", 0.42, -0.02, 0.055, 0.055, 599, 264), ("fruit_2", "box", 0.58, 0.05, 0.055, 0.055, 660, 358),
            ("plate_1", "cylinder", 0.45, -0.25, 0.16, 0.02, 380, 270), ("plate_2", "cylinder", 0.62, -0.22, 0.16, 0.02, 420, 380))
    ],
}


@functools.lru_cache(maxsize=1)
def scene_text() -> str:
    """The example scene as JSON text."""
    path = EXAMPLES / "scene.json"
    return path.read_text(encoding="utf-8") if path.is_file() else json.dumps(_FALLBACK_SCENE, indent=1)


@functools.lru_cache(maxsize=1)
def plans() -> tuple[str, ...]:
    """Plan texts: the appendix plans (canonical and indented), example files, loose shapes, an LLM answer."""
    from famhri_rt.appendix import COMMANDS
    from famhri_rt.dsl.scene_io import load_scene_text

    scene = load_scene_text(scene_text())
    out: list[str] = []
    for _, build in COMMANDS.values():
        try:
            steps = build(scene)
        except (AssertionError, AttributeError, ValueError):  # a builder that needs the camera the fallback lacks
            continue
        out.append(json.dumps({"steps": steps}))
        out.append(json.dumps(steps, indent=2))
    if (EXAMPLES / "plans").is_dir():
        out.extend(p.read_text(encoding="utf-8") for p in sorted((EXAMPLES / "plans").iterdir()) if p.is_file())
    out.extend((
        '[{"OpenGripper": []}, {"Pick": [[622, 296]]}, {"CloseGripper": []}, {"MoveZ": [[0.1]]}, {"Rotate": [[45]]}]',
        '{"plan": [["pick", [[600, 300]]], "CloseGripper", {"Put": {"table": [0.5, 0.1]}}, "open gripper"]}',
        '[{"action": "move", "offset": {"up": 0.1, "right": -0.05}}, {"Swap": [[[600, 290]], [[690, 390]]]}]',
        '{"actions": [{"action": "MoveXYZ", "offset": [0.1, 0, 0]}, {"action": "move_to", "target": {"id": "cup_2"}}]}',
        'Here is the plan:\n```json\n{"steps": [{"action": "open_gripper"}, {"action": "pick", "target": "cup_1"}]}\n```\nDone.',
    ))
    return tuple(out)


#: Keys and words of the plan language, for random documents that look like plans.
PLAN_VOCABULARY: tuple[str, ...] = (
    "steps", "plan", "actions", "action", "target", "a", "b", "offset", "degrees", "pixel", "table", "id", "object",
    "up", "right", "forward", "open_gripper", "close_gripper", "OpenGripper", "CloseGripper", "pick", "Pick", "put", "Put",
    "pour", "swap", "Swap", "move_to", "move", "MoveXYZ", "MoveX", "MoveZ", "rotate", "Rotate", "cup_1", "fruit_1",
    "plate_1", "comment",
)

SCENE_VOCABULARY: tuple[str, ...] = (
    "table_height", "workspace", "min", "max", "objects", "id", "category", "shape", "box", "cylinder", "position",
    "yaw", "size", "image_box", "graspable", "receptacle", "pourable", "camera", "tcp", "cup_1",
)

FUSE_CASES: tuple[str, ...] = (
    '{"gaze": [[610, 300], [612, 305], [615, 299], null, [null, null]], "objects": [{"id": "fruit_1", "box": [599, 264, '
    '646, 329]}, {"id": "cup_1", "box": [795, 252, 867, 348], "mask": [[800, 260], [860, 260], [860, 340], [800, 340]]}], '
    '"px_per_cm": 12.5, "case": "one"}',
    '{"gaze": [[700, 400], [705, 402]], "objects": [{"id": "a", "box": [690, 390, 720, 420]}, {"id": "b", "box": [700, 395, '
    '730, 430]}], "widened": true, "rejected": ["b"]}',
    '{"gaze": [], "objects": []}',
)
FUSE_VOCABULARY: tuple[str, ...] = ("gaze", "objects", "id", "box", "mask", "px_per_cm", "widened", "rejected", "case", "a")

WHISPER_JSON = json.dumps({"segments": [
    {"start": 0.0, "end": 2.1, "text": " Put this cup there.", "words": [
        {"start": 0.1, "end": 0.3, "word": " Put", "probability": 0.9}, {"start": 0.35, "end": 0.6, "word": " this", "probability": 0.95},
        {"start": 0.62, "end": 0.9, "word": " cup", "probability": 0.8}, {"start": 1.0, "end": 1.4, "word": " there.", "probability": 0.7}]},
    {"start": 2.5, "end": 3.0, "text": " Thanks", "words": [{"start": 2.5, "end": 3.0, "word": " Thanks", "probability": 0.99}]}]},
    indent=1)
WHISPER_LIST_JSON = json.dumps([{"words": [{"start": 0.1, "end": 0.3, "word": "pick"}, {"start": 0.4, "end": 0.6, "word": "it"}]}])
WORDS_CSV = "word,start,end\nput,0.10,0.30\nthis,0.35,0.60\ncup,0.62,0.90\nthere,1.00,1.40\n"
WORDS_CSV_NO_HEADER = "pick,0.1,0.3\nthat,0.4,0.6\n"
AEA_SPEECH = ('startTime_ns,endTime_ns,written,confidence\n1000000000,1300000000,"Put",0.91\n'
              '1350000000,1600000000,"this,",0.88\n1620000000,1900000000,cup,\n')
WORD_VOCABULARY: tuple[str, ...] = ("segments", "words", "word", "start", "end", "probability", "text", "put", "cup")

GAZE_SINGLE = ("tracking_timestamp_us,yaw_rads_cpf,pitch_rads_cpf,depth_m,session_uid\n"
               "1000,0.01,-0.30,0.8,abc\n2000,0.02,-0.31,0,abc\n3000,0.015,-0.29,,abc\n")
GAZE_GEN1_VERGENCE = ("tracking_timestamp_us,left_yaw_rads_cpf,right_yaw_rads_cpf,pitch_rads_cpf,depth_m,"
                      "tx_left_eye_cpf,ty_left_eye_cpf,tz_left_eye_cpf,tx_right_eye_cpf,ty_right_eye_cpf,tz_right_eye_cpf\n"
                      "1000,0.05,-0.03,-0.3,0.7,0.0315,0,0,-0.0315,0,0\n2000,0.06,-0.02,-0.31,0.72,0.0315,0,0,-0.0315,0,0\n")
GAZE_GEN2 = ("tracking_timestamp_us,yaw_rads_cpf,pitch_rads_cpf,left_yaw_rads_cpf,left_pitch_rads_cpf,right_yaw_rads_cpf,"
             "right_pitch_rads_cpf,tx_left_eye_cpf,ty_left_eye_cpf,tz_left_eye_cpf,tx_right_eye_cpf,ty_right_eye_cpf,tz_right_eye_cpf\n"
             "1000,0.01,-0.3,0.04,-0.3,-0.02,-0.3,0.03,0,0,-0.03,0,0\n2000,0.02,-0.31,0.05,-0.31,-0.01,-0.31,0.03,0,0,-0.03,0,0\n")
TRAJECTORY = ("graph_uid,tracking_timestamp_us,utc_timestamp_ns,tx_world_device,ty_world_device,tz_world_device,"
              "qx_world_device,qy_world_device,qz_world_device,qw_world_device,quality_score\n"
              "g,1000,0,0.1,0.2,1.5,0,0,0,1,1\ng,2000,0,0.11,0.2,1.5,0,0,0.0499792,0.9987503,1\n"
              "g,3000,0,0.12,0.21,1.49,0,0,0.0998334,0.9950042,1\n")
_CAM_FISHEYE = {"Label": "camera-rgb", "SerialNumber": "x", "Projection": {"Name": "FisheyeRadTanThinPrism", "Params": [
    1220.0, 1440.0, 1440.0, 0.4, -0.4, 0.1, 0.8, -1.5, 0.9, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]},
    "T_Device_Camera": {"Translation": [-0.004, -0.012, -0.005], "UnitQuaternion": [0.94, [0.33, 0.01, 0.02]]}}
_CAM_PINHOLE = {"Label": "camera-rgb", "Projection": {"Name": "Pinhole", "Params": [600.0, 600.0, 703.5, 703.5]},
                "T_Device_Camera": {"Translation": [0.0, 0.0, 0.0], "UnitQuaternion": [1.0, [0.0, 0.0, 0.0]]}}
_CAM_SLAM = {"Label": "camera-slam-left", "Projection": {"Name": "FisheyeRadTanThinPrism", "Params": [150.0] + [0.1] * 14},
             "T_Device_Camera": {"Translation": [0.1, 0.0, 0.0], "UnitQuaternion": [1.0, [0.0, 0.0, 0.0]]}}
CALIBRATION = "\n".join((
    json.dumps({"tracking_timestamp_us": 1000, "CameraCalibrations": [_CAM_FISHEYE, _CAM_SLAM]}),
    json.dumps({"tracking_timestamp_us": 2000, "CameraCalibrations": [_CAM_PINHOLE, _CAM_SLAM], "ImageSizes": [[1408, 1408], [640, 480]]}),
)) + "\n"
CALIBRATION_VOCABULARY: tuple[str, ...] = (
    "tracking_timestamp_us", "CameraCalibrations", "ImageSizes", "Label", "Projection", "Name", "Params", "T_Device_Camera",
    "Translation", "UnitQuaternion", "camera-rgb", "Pinhole", "FisheyeRadTanThinPrism", "SerialNumber",
)

COMMAND_LINES: tuple[str, ...] = (
    '{"text": "put this cup on that plate"}',
    '{"words": [{"word": "pick", "start": 0.1, "end": 0.3}, {"word": "that", "start": 0.4, "end": 0.6}, '
    '{"word": "fruit", "start": 0.65, "end": 0.9}]}',
    '{"text": "swap the apple and the cup", "words": null}',
    '{"words": [{"word": "pour", "start": 0.0, "end": 0.2}, {"word": "it", "start": 0.3, "end": 0.4}, {"word": "here", '
    '"start": 0.5, "end": 0.7}]}',
)
COMMAND_TEXTS: tuple[str, ...] = (
    "put this cup on that plate", "pick up the fruit over there", "pour the cup onto the apple",
    "swap these two", "move it 10 cm to the left and rotate it by 90 degrees", "show me the other one",
)
COMMAND_VOCABULARY: tuple[str, ...] = ("text", "words", "word", "start", "end", "categories", "cup", "this", "put", "plate")

COMMAND_ANSWERS: tuple[str, ...] = (
    '{"targets": [{"word": "cup", "index": 2, "start": 1.0, "end": 1.25, "noun": "cup", "category": "cup", "kind": "object", '
    '"same_as": null}, {"word": "plate", "index": 5, "noun": "plate", "category": "plate", "kind": "object", "same_as": null}]}',
    '{"words": ["cup", "plate"], "object_name": ["cup", "plate"], "lexeme": ["object", "object"]}',
    'Sure:\n```json\n{"targets": []}\n```',
)
ANSWER_VOCABULARY: tuple[str, ...] = (
    "targets", "word", "index", "start", "end", "noun", "category", "kind", "same_as", "object", "position", "words",
    "object_name", "lexeme", "other object", "cup", "plate", "stuff", "table",
)
