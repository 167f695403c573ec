"""The human side of one interaction, as an Aria recording gives it (or the synthetic user writes it).

A :class:`Recording` holds the words with timestamps (s), the MPS eye gaze
(CPF angles, us), its gaze points (CPF, m), the closed-loop head trajectory
(``T_world_device``, us), the online calibration records and ``T_device_cpf``;
frames come separately, through a :class:`~.interfaces.FrameSource`.
:func:`load_recording` reads a folder in the file names MPS and the paper's
logs use; every reader error (:class:`~famhri_rt.gaze.errors.GazeError`) says
which file and line.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from famhri_rt.gaze import (CalibrationRecord, EyeGazeTable, GazePoints, Trajectory, Word, gaze_points, read_eyegaze,
                            read_online_calibration, read_trajectory, read_words, t_device_cpf)

#: File names inside a recording folder (the MPS names, and the paper's words CSV).
WORDS_FILE = "words.csv"
GAZE_FILE = "eye_gaze.csv"
TRAJECTORY_FILE = "closed_loop_trajectory.csv"
CALIBRATION_FILE = "online_calibration.jsonl"


@dataclass(frozen=True)
class Recording:
    """Words, gaze, head poses and calibration of one interaction (see the module docstring)."""

    words: list[Word]
    gaze: EyeGazeTable
    trajectory: Trajectory
    calibration: list[CalibrationRecord]
    T_device_cpf: NDArray[np.float64] = field(default_factory=t_device_cpf, repr=False)
    points: GazePoints | None = field(default=None, repr=False)

    def gaze_points(self) -> GazePoints:
        """CPF gaze points of every row (depth from the file, else the default)."""
        if self.points is None:
            object.__setattr__(self, "points", gaze_points(self.gaze))
        assert self.points is not None
        return self.points

    @property
    def speech_span_s(self) -> tuple[float, float]:
        """Start of the first word and end of the last (s)."""
        return (self.words[0].start_s, self.words[-1].end_s) if self.words else (0.0, 0.0)


def _rows(table: object, keep: np.ndarray) -> object:
    """A copy of a table dataclass with only the rows ``keep`` of every per-row array or tuple field."""
    n = keep.shape[0]
    out = {}
    for f in dataclasses.fields(table):  # type: ignore[arg-type]
        v = getattr(table, f.name)
        if isinstance(v, np.ndarray) and v.shape[:1] == (n,):
            out[f.name] = v[keep]
        elif isinstance(v, tuple) and len(v) == n:
            out[f.name] = tuple(x for x, k in zip(v, keep) if k)
    return dataclasses.replace(table, **out)  # type: ignore[type-var]


def recording_until(rec: Recording, t_us: int) -> Recording:
    """What of ``rec`` had arrived at ``t_us`` (us): the words ended by then (final), gaze rows, head poses and
    calibration records up to it. A streaming source's view of a complete recording."""
    words = [w for w in rec.words if w.end_s * 1e6 <= t_us]
    gaze = _rows(rec.gaze, rec.gaze.t_us <= t_us)
    trajectory = _rows(rec.trajectory, rec.trajectory.t_us <= t_us)
    calibration = [c for c in rec.calibration if c.t_us <= t_us]
    points = None if rec.points is None else _rows(rec.points, rec.gaze.t_us <= t_us)
    return Recording(words, gaze, trajectory, calibration, rec.T_device_cpf, points)  # type: ignore[arg-type]


def _find(folder: Path, names: tuple[str, ...]) -> Path:
    for n in names:
        if (folder / n).is_file():
            return folder / n
    raise FileNotFoundError(f"{folder}: none of {', '.join(names)} found")


def load_recording(folder: str | Path) -> Recording:
    """The recording in ``folder``: words (any of the three formats), MPS eye gaze, trajectory, calibration."""
    f = Path(folder)
    words = read_words(_find(f, (WORDS_FILE, "speech.csv", "words.json")))
    gaze = read_eyegaze(_find(f, (GAZE_FILE, "general_eye_gaze.csv", "generalized_eye_gaze.csv")))
    trajectory = read_trajectory(_find(f, (TRAJECTORY_FILE,)))
    calibration = read_online_calibration(_find(f, (CALIBRATION_FILE, "online_calibration_v1_1_0.jsonl")))
    return Recording(words=words, gaze=gaze, trajectory=trajectory, calibration=calibration)
