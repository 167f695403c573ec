"""One target's gaze: the samples inside its word window, re-expressed into one glasses frame.

The window of words ``[first, last]`` spans ``[start_s(first), end_s(last)]``
on the glasses' clock. Its gaze rows (times in us) are moved into the RGB
camera at the time ``T`` of the window's first sample with the head poses
(:func:`famhri_rt.gaze.reconstruct_window`), so they are pixels of the frame
nearest ``T``. Rule C2 widens the window by one word on each side
(:func:`widened`). The image scale at the table, ``px_per_cm = f / (100 d)``
with ``f`` the focal length (px) and ``d`` the median gaze depth (m), sets the
fusion thresholds (5 cm of rule C1).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

from famhri_rt.gaze import CameraCalibration, Word, closest_record, reconstruct_window, rgb_camera

from .interfaces import Frame, FrameSource
from .recording import Recording

R = TypeVar("R")


@dataclass(frozen=True)
class GazeWindow:
    """Words ``[first, last]``, times (us), the reference time, pixels (N, 2) in its frame, depths (m)."""

    first: int
    last: int
    t0_us: int
    t1_us: int
    ref_us: int
    uv: NDArray[np.float64] = field(repr=False)
    depth_m: NDArray[np.float64] = field(repr=False)
    frame: Frame = field(repr=False)
    camera: CameraCalibration = field(repr=False)
    frame_ms: float = 0.0  # fetching the frame (a camera's work on a real system), kept out of the fusion time

    @property
    def n_samples(self) -> int:
        """Gaze samples that landed in the image."""
        return int(np.isfinite(self.uv).all(axis=1).sum())

    @property
    def px_per_cm(self) -> float | None:
        """Image scale at the table (px/cm) from the median gaze depth, ``None`` without samples."""
        d = self.depth_m[np.isfinite(self.depth_m)]
        if d.size == 0:
            return None
        fx = float(self.camera.params[0])
        return fx * 0.01 / float(np.median(d))

    def as_list(self) -> list[list[float]]:
        """The finite gaze pixels, for the episode (the paper's list of 2D points)."""
        return [[round(float(u), 2), round(float(v), 2)] for u, v in self.uv if np.isfinite(u) and np.isfinite(v)]


def widened(first: int, last: int, n_words: int) -> tuple[int, int]:
    """The window one word wider on each side (rule C2), inside the command."""
    return max(0, first - 1), min(n_words - 1, last + 1)


def widen_once(rec: Recording, frames: FrameSource, first: int, last: int,
               attempt: Callable[[GazeWindow, bool], tuple[R, bool]]) -> tuple[R, GazeWindow, bool, float]:
    """Rule C2's loop: ``attempt(window, widened)`` on words ``[first, last]`` gives a result and whether it wants
    more gaze; if so, it runs once more on the window one word wider on each side (:func:`widened`).

    Returns the last result, the window it was made on, whether the window was widened, and the ms spent
    fetching frames over every try.
    """
    was_widened, frame_ms = False, 0.0
    while True:
        win = window_gaze(rec, frames, first, last)
        frame_ms += win.frame_ms
        result, wants_more = attempt(win, was_widened)
        if not wants_more or was_widened:
            return result, win, was_widened, frame_ms
        first, last = widened(first, last, len(rec.words))
        was_widened = True


def mention_words(words: Sequence[Word], index: int, start_s: float, end_s: float) -> tuple[int, int]:
    """The words ``[first, last]`` of a mention's window ``[start_s, end_s]`` (s): its own word when the window
    is that word's (as the agents write it), else the words overlapping the window (an ablation's fixed window)."""
    w = words[index]
    if abs(w.start_s - start_s) < 1e-6 and abs(w.end_s - end_s) < 1e-6:
        return index, index
    inside = [k for k, x in enumerate(words) if x.start_s < end_s - 1e-6 and x.end_s > start_s + 1e-6]
    return (inside[0], inside[-1]) if inside else (index, index)


def window_gaze(rec: Recording, frames: FrameSource, first: int, last: int) -> GazeWindow:
    """The gaze of words ``[first, last]`` as pixels of the glasses frame at the window's first sample."""
    t0 = int(round(rec.words[first].start_s * 1e6))
    t1 = int(round(rec.words[last].end_s * 1e6))
    pts = rec.gaze_points()
    rows = np.nonzero((rec.gaze.t_us >= t0) & (rec.gaze.t_us <= t1) & pts.valid)[0]
    ref = int(rec.gaze.t_us[rows[0]]) if rows.size else t0
    t_frame = time.perf_counter()
    frame = frames.frame_at(ref)
    frame_ms = (time.perf_counter() - t_frame) * 1e3
    h, w = frame.rgb.shape[:2]
    record = rec.calibration[int(closest_record(rec.calibration, [ref])[0])]
    camera = rgb_camera(record, (w, h))  # the calibration file's camera, for a recording as for the simulation
    if rows.size == 0:
        return GazeWindow(first, last, t0, t1, ref, np.zeros((0, 2)), np.zeros(0), frame, camera, frame_ms)
    proj = reconstruct_window(rec.gaze.t_us[rows], pts.points_cpf[rows], rec.trajectory, ref, camera, rec.T_device_cpf)
    return GazeWindow(first, last, t0, t1, ref, proj.uv, pts.depth_m[rows], frame, camera, frame_ms)
