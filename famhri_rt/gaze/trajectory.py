"""MPS closed-loop trajectory: reading it and the head pose at any time.

The CSV (``closed_loop_trajectory.csv``; ADT's ``aria_trajectory.csv`` has the same
columns) gives ``T_world_device`` at about 1 kHz: ``tracking_timestamp_us`` (device
time, us), ``tx/ty/tz_world_device`` (m) and ``qx/qy/qz/qw_world_device`` (unit
quaternion, Hamilton, x y z w). Other columns (velocities, gravity, ECEF, quality)
are ignored.

Head pose at time t (:func:`poses_at`), as the official tools do:

    T_world_device(t) = T_prev @ exp(alpha * log(T_prev^-1 @ T_next)),
    alpha = (t - t_prev) / (t_next - t_prev),

with T_prev, T_next the samples just before and after t (t equal to a sample gives
that sample). There is no pose outside ``[t_first, t_last]``: such rows are reported
invalid, never extrapolated.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .csv_table import read_csv_table
from .errors import GazeFormatError
from .se3 import interpolate, make_pose, quat_to_rot

FloatArray = NDArray[np.float64]

_COLUMNS = ("tracking_timestamp_us", "tx_world_device", "ty_world_device", "tz_world_device",
            "qx_world_device", "qy_world_device", "qz_world_device", "qw_world_device")


@dataclass(frozen=True)
class Trajectory:
    """M head poses sorted by time: ``t_us`` (M,) int64, ``T_world_device`` (M, 4, 4)."""

    t_us: NDArray[np.int64]
    T_world_device: FloatArray

    def __len__(self) -> int:
        return int(self.t_us.shape[0])

    @property
    def time_range_us(self) -> tuple[int, int]:
        """First and last sample time (us)."""
        return int(self.t_us[0]), int(self.t_us[-1])


@dataclass(frozen=True)
class PoseQuery:
    """Poses at N query times: ``T_world_device`` (N, 4, 4), NaN where ``valid`` is False."""

    T_world_device: FloatArray
    valid: NDArray[np.bool_]


def read_trajectory(path: str | Path) -> Trajectory:
    """Read an MPS closed-loop (or ADT) trajectory CSV; times must strictly increase."""
    table = read_csv_table(path, _COLUMNS, what="MPS closed-loop trajectory CSV")
    if not table.rows:
        raise GazeFormatError(table.path, None, "trajectory has no poses")
    t = np.array(table.ints(_COLUMNS[0]), dtype=np.int64)
    xyz = np.column_stack([table.floats(c) for c in _COLUMNS[1:4]])
    q = np.column_stack([table.floats(c) for c in _COLUMNS[4:8]])
    norms = np.linalg.norm(q, axis=1)
    bad = np.flatnonzero(~np.isfinite(norms) | (np.abs(norms - 1.0) > 1e-3))
    if bad.size:
        i = int(bad[0])
        raise GazeFormatError(table.path, table.lines[i], f"quaternion is not unit (norm {norms[i]:.6f})")
    back = np.flatnonzero(np.diff(t) <= 0)
    if back.size:
        i = int(back[0]) + 1
        raise GazeFormatError(table.path, table.lines[i], f"timestamps must increase: {t[i]} after {t[i - 1]}")
    return Trajectory(t_us=t, T_world_device=make_pose(quat_to_rot(q), xyz))


def poses_at(trajectory: Trajectory, t_us: ArrayLike) -> PoseQuery:
    """``T_world_device`` interpolated on SE(3) at each query time (us), vectorised."""
    t = np.atleast_1d(np.asarray(t_us, dtype=np.int64))
    ts = trajectory.t_us
    valid = (t >= ts[0]) & (t <= ts[-1])
    nxt = np.clip(np.searchsorted(ts, t, side="left"), 1, len(ts) - 1) if len(ts) > 1 else np.zeros_like(t)
    prv = np.maximum(nxt - 1, 0)
    out = np.full((t.shape[0], 4, 4), np.nan)
    if len(ts) == 1:
        out[valid] = trajectory.T_world_device[0]
        return PoseQuery(T_world_device=out, valid=valid)
    span = (ts[nxt] - ts[prv]).astype(float)
    alpha = (t - ts[prv]).astype(float) / span
    sel = np.flatnonzero(valid)
    Tw = trajectory.T_world_device
    out[sel] = interpolate(Tw[prv[sel]], Tw[nxt[sel]], alpha[sel])
    return PoseQuery(T_world_device=out, valid=valid)


def pose_at(trajectory: Trajectory, t_us: int) -> FloatArray | None:
    """``T_world_device`` (4, 4) at one time, or ``None`` outside the trajectory's range."""
    q = poses_at(trajectory, [t_us])
    return q.T_world_device[0] if bool(q.valid[0]) else None
