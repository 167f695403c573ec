"""Targets of the gaze front end's readers: words (three formats), MPS eye gaze, trajectory, calibration, recordings.

Each feeds a file to the reader's public function and then uses what it read
the way the pipeline does (gaze points of every row, a pose at a time inside
the trajectory, the RGB camera of a record projecting a point), so that a value
the reader let through but nothing downstream can take shows up here. A
:class:`~famhri_rt.gaze.errors.GazeError` (file and line in its message) is a
clear error.
"""

from __future__ import annotations

import random

import numpy as np

from .. import corpus
from ..mixes import json_inputs, lines_inputs
from ..target import Target, mixture, register
from ..workspace import Workspace


def _errors() -> tuple[type[BaseException], ...]:
    from famhri_rt.gaze.errors import GazeError

    return (GazeError,)


def _words(name: str):  # type: ignore[no-untyped-def]
    def feed(data: bytes, ws: Workspace) -> str:
        from famhri_rt.gaze.words import read_words

        for w in read_words(ws.write(name, data)):
            assert w.start_s <= w.end_s, w
        return "answer"

    return feed


def _use_gaze(table) -> None:  # type: ignore[no-untyped-def]
    from famhri_rt.gaze.gaze_points import gaze_points

    gaze_points(table)


def _feed_eyegaze(data: bytes, ws: Workspace) -> str:
    from famhri_rt.gaze.eyegaze_csv import read_eyegaze

    _use_gaze(read_eyegaze(ws.write("eye_gaze.csv", data)))
    return "answer"


def _use_trajectory(traj, rng: random.Random) -> None:  # type: ignore[no-untyped-def]
    from famhri_rt.gaze.trajectory import poses_at

    t0, t1 = traj.time_range_us
    poses_at(traj, np.array([t0, t1, t0 + (t1 - t0) // 2, t0 - 1], dtype=np.int64))


def _feed_trajectory(data: bytes, ws: Workspace) -> str:
    from famhri_rt.gaze.trajectory import read_trajectory

    _use_trajectory(read_trajectory(ws.write("closed_loop_trajectory.csv", data)), random.Random(data[:32]))
    return "answer"


def _use_calibration(records) -> None:  # type: ignore[no-untyped-def]
    from famhri_rt.gaze.camera import project
    from famhri_rt.gaze.errors import CalibrationError
    from famhri_rt.gaze.online_calibration import RGB_LABEL, closest_record, rgb_camera

    closest_record(records, [records[0].t_us, records[-1].t_us + 1])
    for r in (records[0], records[-1]):
        if RGB_LABEL in r.cameras:
            try:
                cam = rgb_camera(r)
            except CalibrationError:
                continue
            project(cam, np.array([[0.0, 0.0, 1.0], [0.1, -0.1, 0.5]]))


def _feed_calibration(data: bytes, ws: Workspace) -> str:
    from famhri_rt.gaze.online_calibration import read_online_calibration

    _use_calibration(read_online_calibration(ws.write("online_calibration.jsonl", data)))
    return "answer"


_FILES = {"words.csv": corpus.WORDS_CSV, "eye_gaze.csv": corpus.GAZE_SINGLE,
          "closed_loop_trajectory.csv": corpus.TRAJECTORY, "online_calibration.jsonl": corpus.CALIBRATION}
_GENERATORS = {
    "words.csv": lines_inputs((corpus.WORDS_CSV, corpus.WORDS_CSV_NO_HEADER), corpus.WORD_VOCABULARY),
    "eye_gaze.csv": lines_inputs((corpus.GAZE_SINGLE, corpus.GAZE_GEN1_VERGENCE, corpus.GAZE_GEN2), ()),
    "closed_loop_trajectory.csv": lines_inputs((corpus.TRAJECTORY,), ()),
    "online_calibration.jsonl": lines_inputs((corpus.CALIBRATION,), corpus.CALIBRATION_VOCABULARY),
}
_SEP = b"\n--famhri-fuzz-file--\n"


def _gen_recording(rng: random.Random) -> bytes:
    """The four files of a recording folder, one or two of them mutated, joined by a separator line."""
    bad = set(rng.sample(sorted(_FILES), rng.choice((1, 1, 2))))
    parts = [name.encode() + b"\n" + (_GENERATORS[name](rng) if name in bad else _FILES[name].encode()) for name in sorted(_FILES)]
    return _SEP.join(parts)


def _feed_recording(data: bytes, ws: Workspace) -> str:
    from famhri_rt.interaction.recording import load_recording

    folder = ws.root / "recording"
    for part in data.split(_SEP):
        name, _, body = part.partition(b"\n")
        if name.decode("ascii", "replace") in _FILES:
            ws.write(f"recording/{name.decode()}", body)
    rec = load_recording(folder)
    rec.gaze_points()
    _ = rec.speech_span_s
    return "answer"


def _import_readers() -> None:
    """Import the readers and what they pull in before the first timed input."""
    import famhri_rt.gaze  # noqa: F401
    import famhri_rt.interaction.recording  # noqa: F401


_E = _errors()
register(Target("words_whisper", "faster-whisper JSON words (gaze.words.read_words on .json)",
                mixture((1.0, json_inputs((corpus.WHISPER_JSON, corpus.WHISPER_LIST_JSON), corpus.WORD_VOCABULARY))),
                _words("words.json"), errors=_E, suffix=".json", setup=_import_readers))
register(Target("words_csv", "the paper's word,start,end CSV", _GENERATORS["words.csv"], _words("words.csv"), errors=_E,
                suffix=".csv", setup=_import_readers))
register(Target("words_aea", "Aria Everyday Activities speech.csv", lines_inputs((corpus.AEA_SPEECH,), ()),
                _words("speech.csv"), errors=_E, suffix=".csv", setup=_import_readers))
register(Target("eye_gaze", "MPS eye-gaze CSV, all three schemas, then gaze points", _GENERATORS["eye_gaze.csv"],
                _feed_eyegaze, errors=_E, suffix=".csv", setup=_import_readers))
register(Target("trajectory", "MPS closed-loop trajectory CSV, then poses at times",
                _GENERATORS["closed_loop_trajectory.csv"], _feed_trajectory, errors=_E, suffix=".csv", setup=_import_readers))
register(Target("online_calibration", "MPS online calibration JSONL, then the RGB camera projecting",
                _GENERATORS["online_calibration.jsonl"], _feed_calibration, errors=_E, suffix=".jsonl", setup=_import_readers))
register(Target("recording", "interaction.recording.load_recording on a folder of the four files", _gen_recording,
                _feed_recording, errors=_E, suffix=".recording", setup=_import_readers))
