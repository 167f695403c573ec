"""3D gaze points in the CPF from an eye-gaze table, with the depth of each row.

``p_cpf = D * normalize(tan(yaw), tan(pitch), 1)`` (metres), where the depth D is

- the file's ``depth_m`` when positive (Gen1 files; ``DepthSource.FILE``),
- for Gen2 files, the distance to the vergence point of the two eye rays when the
  vergence is valid (``DepthSource.VERGENCE``, :mod:`.vergence`),
- otherwise ``default_depth_m`` (1.0 m unless configured; ``DepthSource.DEFAULT``):
  an empty or 0 ``depth_m``, or a Gen2 row whose rays do not verge.

A row whose yaw or pitch is not finite or not forward (|angle| >= pi/2) gets a NaN
point and ``valid = False`` (reported as ``RowStatus.INVALID_GAZE``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .cpf import gaze_point
from .eyegaze_csv import EyeGazeTable, GazeSchema
from .status import DepthSource
from .vergence import vergence

FloatArray = NDArray[np.float64]

DEFAULT_DEPTH_M = 1.0


@dataclass(frozen=True)
class GazePoints:
    """N gaze points: ``points_cpf`` (N, 3) m, ``depth_m`` (N,), ``depth_source`` (N,) int8, ``valid`` (N,)."""

    t_us: NDArray[np.int64]
    points_cpf: FloatArray
    depth_m: FloatArray
    depth_source: NDArray[np.int8]
    valid: NDArray[np.bool_]


def gaze_points(gaze: EyeGazeTable, default_depth_m: float = DEFAULT_DEPTH_M) -> GazePoints:
    """The CPF gaze point of every row of ``gaze`` (see the module docstring)."""
    if not default_depth_m > 0:
        raise ValueError(f"default depth must be positive, got {default_depth_m}")
    n = len(gaze)
    depth = np.array(gaze.depth_m, dtype=float)
    source = np.full(n, DepthSource.FILE, dtype=np.int8)
    if gaze.schema is GazeSchema.GEN2:
        assert gaze.left_origin is not None and gaze.right_origin is not None
        v = vergence(gaze.left_origin, gaze.left_yaw, gaze.left_pitch, gaze.right_origin, gaze.right_yaw,
                     gaze.right_pitch)
        depth = v.depth_m
        source[:] = DepthSource.VERGENCE
    missing = ~(np.isfinite(depth) & (depth > 0))
    depth = np.where(missing, default_depth_m, depth)
    source[missing] = DepthSource.DEFAULT
    valid = np.isfinite(gaze.yaw) & np.isfinite(gaze.pitch) & (np.abs(gaze.yaw) < np.pi / 2) & (np.abs(gaze.pitch) < np.pi / 2)
    points = np.full((n, 3), np.nan)
    points[valid] = gaze_point(gaze.yaw[valid], gaze.pitch[valid], depth[valid])
    return GazePoints(t_us=gaze.t_us, points_cpf=points, depth_m=depth, depth_source=source, valid=valid)
