"""Reader of MPS eye-gaze CSV files, every schema Aria users have.

| schema | files | columns used |
|---|---|---|
| ``single`` | Gen1 ``eyegaze.csv`` (legacy), ``generalized_eye_gaze.csv``, ``general_eye_gaze.csv``, ``personalized_eye_gaze.csv`` | ``tracking_timestamp_us, yaw_rads_cpf, pitch_rads_cpf[, depth_m][, session_uid]`` |
| ``gen1_vergence`` | Gen1 ``eye_gaze_vergence/generalized_gaze.csv`` | ``left_yaw_rads_cpf, right_yaw_rads_cpf, pitch_rads_cpf, depth_m``, eye origins ``t[xyz]_{left,right}_eye_cpf`` |
| ``gen2`` | Gen2 ``general_eye_gaze.csv``, ``personalized_eye_gaze.csv`` | combined ``yaw_rads_cpf, pitch_rads_cpf``, per-eye ``{left,right}_{yaw,pitch}_rads_cpf``, eye origins; no depth |

The schema is told by the header (columns may come in any order; extra columns
are ignored). Angles are radians in the CPF, timestamps microseconds of device
time, depths and eye origins metres. A ``depth_m`` that is empty or 0 means "not
available" and is stored as NaN: the geometry then uses a default depth and says
so per row. A Gen1 vergence file's combined yaw is computed from the two eyes
(:func:`~famhri_rt.gaze.cpf.combined_yaw`). Malformed files raise
:class:`~famhri_rt.gaze.errors.GazeFormatError` naming the file and line.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .cpf import combined_yaw
from .csv_table import CsvTable, read_csv_table
from .errors import GazeFormatError

FloatArray = NDArray[np.float64]


class GazeSchema(str, Enum):
    """Which MPS eye-gaze layout a file has."""

    SINGLE = "single"
    GEN1_VERGENCE = "gen1_vergence"
    GEN2 = "gen2"


@dataclass(frozen=True)
class EyeGazeTable:
    """N gaze rows as arrays. Angles rad (CPF), times us, lengths m.

    ``depth_m`` is NaN where the file has no depth (empty, 0, or a Gen2 file).
    The per-eye fields are ``None`` for the ``single`` schema; ``left_pitch`` and
    ``right_pitch`` equal ``pitch`` for Gen1 vergence (one shared pitch).
    ``lines`` are the 1-based file lines of the rows, for messages.
    """

    path: str
    schema: GazeSchema
    lines: NDArray[np.int64]
    t_us: NDArray[np.int64]
    yaw: FloatArray
    pitch: FloatArray
    depth_m: FloatArray
    session_uid: tuple[str, ...] | None = None
    left_yaw: FloatArray | None = None
    right_yaw: FloatArray | None = None
    left_pitch: FloatArray | None = None
    right_pitch: FloatArray | None = None
    left_origin: FloatArray | None = None
    right_origin: FloatArray | None = None

    def __len__(self) -> int:
        return int(self.t_us.shape[0])


_TIME = "tracking_timestamp_us"
_EYES = ("left", "right")


def detect_schema(table: CsvTable) -> GazeSchema:
    """The schema of a parsed CSV, from its header (a :class:`GazeFormatError` if none fits)."""
    h = set(table.header)
    if _TIME not in h:
        raise GazeFormatError(table.path, 1, f"not an MPS eye-gaze file: no {_TIME!r} column")
    if {"yaw_rads_cpf", "left_pitch_rads_cpf", "right_pitch_rads_cpf", "left_yaw_rads_cpf"} <= h:
        return GazeSchema.GEN2
    if {"left_yaw_rads_cpf", "right_yaw_rads_cpf", "pitch_rads_cpf"} <= h:
        return GazeSchema.GEN1_VERGENCE
    if {"yaw_rads_cpf", "pitch_rads_cpf"} <= h:
        return GazeSchema.SINGLE
    raise GazeFormatError(table.path, 1, "not an MPS eye-gaze file: need yaw_rads_cpf/pitch_rads_cpf "
                                         "or left_yaw_rads_cpf/right_yaw_rads_cpf columns")


def read_eyegaze(path: str | Path) -> EyeGazeTable:
    """Read any MPS eye-gaze CSV (see the module table) into an :class:`EyeGazeTable`."""
    table = read_csv_table(path, (_TIME,), what="MPS eye-gaze CSV")
    schema = detect_schema(table)
    t_us = np.array(table.ints(_TIME), dtype=np.int64)
    lines = np.array(table.lines, dtype=np.int64)
    uid = tuple(table.strings("session_uid")) if table.has("session_uid") else None
    depth = np.full(len(t_us), np.nan)
    if table.has("depth_m"):
        depth = np.array(table.floats("depth_m", allow_empty=True))
        _check_depth(table, depth)
        depth[depth == 0.0] = np.nan
    if schema is GazeSchema.SINGLE:
        return EyeGazeTable(path=table.path, schema=schema, lines=lines, t_us=t_us,
                            yaw=np.array(table.floats("yaw_rads_cpf")), pitch=np.array(table.floats("pitch_rads_cpf")),
                            depth_m=depth, session_uid=uid)
    left_yaw, right_yaw = (np.array(table.floats(f"{e}_yaw_rads_cpf")) for e in _EYES)
    origins = [_origin(table, e) for e in _EYES]
    if schema is GazeSchema.GEN1_VERGENCE:
        pitch = np.array(table.floats("pitch_rads_cpf"))
        return EyeGazeTable(path=table.path, schema=schema, lines=lines, t_us=t_us,
                            yaw=combined_yaw(left_yaw, right_yaw), pitch=pitch, depth_m=depth, session_uid=uid,
                            left_yaw=left_yaw, right_yaw=right_yaw, left_pitch=pitch, right_pitch=pitch,
                            left_origin=origins[0], right_origin=origins[1])
    left_pitch, right_pitch = (np.array(table.floats(f"{e}_pitch_rads_cpf")) for e in _EYES)
    return EyeGazeTable(path=table.path, schema=schema, lines=lines, t_us=t_us,
                        yaw=np.array(table.floats("yaw_rads_cpf")), pitch=np.array(table.floats("pitch_rads_cpf")),
                        depth_m=depth, session_uid=uid, left_yaw=left_yaw, right_yaw=right_yaw,
                        left_pitch=left_pitch, right_pitch=right_pitch,
                        left_origin=origins[0], right_origin=origins[1])


def _origin(table: CsvTable, eye: str) -> FloatArray:
    """(N, 3) eye origins in the CPF; a file without them gets the nominal +-31.5 mm on x."""
    cols = [f"t{a}_{eye}_eye_cpf" for a in "xyz"]
    if all(table.has(c) for c in cols):
        return np.column_stack([table.floats(c) for c in cols])
    x = 0.0315 if eye == "left" else -0.0315
    return np.tile([x, 0.0, 0.0], (len(table.rows), 1))


def _check_depth(table: CsvTable, depth: FloatArray) -> None:
    bad = np.flatnonzero(depth < 0)
    if bad.size:
        i = int(bad[0])
        raise GazeFormatError(table.path, table.lines[i], f"column 'depth_m' is negative: {depth[i]}")
