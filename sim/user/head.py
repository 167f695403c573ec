"""The glasses on the synthetic user's head: device frame, head pose and a slow head motion at 1 kHz.

Frames (``T_a_b`` maps frame-b points into frame a, 4x4, metres):

* world = the robot base frame (x forward, y left, z up);
* device: the Aria Gen1 device frame (anchored at ``camera-slam-left``);
* rgb: the glasses' RGB camera, OpenCV axes (x right, y down, z forward), at the fixed
  CAD pose ``T_device_rgb = cad.t_device_sensor_cad("camera-rgb", "DVT-S")``;
* cpf: the central pupil frame, ``T_device_cpf = cad.t_device_cpf("DVT-S")``.

So the CPF looks about 7.5 degrees above the RGB camera's axis, as on the real
glasses. The start pose puts the RGB camera where :func:`~famhri_rt.sim.cameras.glasses_pose`
puts the simulated glasses camera:

    T_world_device(t0) = glasses_pose(head) @ T_device_rgb^-1,

and the head then moves slowly about that pose:

    T_world_device(t) = [Exp(w(t)) R0 | p0 + d(t)],   d(t0) = 0, w(t0) = 0,

each component of d (m) and w (rad, world frame, about the device origin) a sum of
three sines of 0.1-0.5 Hz (random phase), ``sin(2 pi f (t - t0) + phi) - sin(phi)``,
scaled so that ``max |d| = A_d`` and ``max |w| = A_w`` over the interaction, with
``A_d ~ U(0.3, 1) max_shift_m`` (default 2 cm) and ``A_w ~ U(0.3, 1) max_turn_deg``
(default 2 deg). Poses are sampled every millisecond (``rate_hz``, 1 kHz, as the MPS
closed-loop trajectory). :func:`draw_head_pose` draws a :class:`HeadPose` inside the
ranges of :mod:`famhri_rt.sim.cameras` that keeps given points in the glasses image.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from famhri_rt.gaze.cad import t_device_cpf, t_device_sensor_cad
from famhri_rt.gaze.se3 import inverse, so3_exp
from famhri_rt.gaze.trajectory import Trajectory

from ..cameras import GLASSES_DISTANCE, GLASSES_HEIGHT, GLASSES_INTRINSICS, GLASSES_PITCH, HeadPose, glasses_pose
from ..cameras import project as project_base

DEVICE_SUBTYPE = "DVT-S"
RATE_HZ = 1000.0
MAX_SHIFT_M = 0.02
MAX_TURN_DEG = 2.0
#: Yaw range drawn (deg): anywhere around the table but the robot's own side.
YAW_DEG = (-135.0, 135.0)
#: Frequencies (Hz) and count of the sines of the head motion.
MOTION_HZ = (0.1, 0.5)
MOTION_TERMS = 3


def t_device_rgb() -> np.ndarray:
    """``T_device_rgb`` (4x4) of the simulated glasses: the Gen1 DVT-S CAD pose of ``camera-rgb``."""
    return t_device_sensor_cad("camera-rgb", DEVICE_SUBTYPE)


def t_device_cpf_sim() -> np.ndarray:
    """``T_device_cpf`` (4x4) of the simulated glasses: ``famhri_rt.gaze.cad.t_device_cpf("DVT-S")``."""
    return t_device_cpf(DEVICE_SUBTYPE)


@dataclass(frozen=True)
class HeadTrajectory:
    """Head poses of one interaction: ``t_us`` (M,) int64 device time, ``T_world_device`` (M, 4, 4) m."""

    head: HeadPose
    t_us: np.ndarray
    T_world_device: np.ndarray
    T_device_rgb: np.ndarray
    T_device_cpf: np.ndarray

    def trajectory(self) -> Trajectory:
        """The poses as the gaze package's :class:`~famhri_rt.gaze.trajectory.Trajectory`."""
        return Trajectory(t_us=self.t_us, T_world_device=self.T_world_device)

    @property
    def T_world_rgb(self) -> np.ndarray:
        """(M, 4, 4) poses of the RGB camera (OpenCV axes) in the base frame."""
        return self.T_world_device @ self.T_device_rgb

    def shift_m(self) -> np.ndarray:
        """(M,) distance (m) of the device origin from its start."""
        p = self.T_world_device[:, :3, 3]
        return np.linalg.norm(p - p[0], axis=1)

    def turn_deg(self) -> np.ndarray:
        """(M,) rotation angle (deg) of the device from its start."""
        R0 = self.T_world_device[0, :3, :3]
        rel = self.T_world_device[:, :3, :3] @ R0.T
        c = np.clip((np.trace(rel, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
        return np.degrees(np.arccos(c))


def _smooth_path(rng: np.random.Generator, t: np.ndarray, amplitude: float) -> np.ndarray:
    """(M, 3) sums of sines, zero at t[0], scaled to ``max |.| = amplitude``."""
    s = t - t[0]
    out = np.zeros((t.size, 3))
    for axis in range(3):
        for _ in range(MOTION_TERMS):
            f, phi, c = rng.uniform(*MOTION_HZ), rng.uniform(0, 2 * np.pi), rng.normal()
            out[:, axis] += c * (np.sin(2 * np.pi * f * s + phi) - np.sin(phi))
    peak = float(np.max(np.linalg.norm(out, axis=1)))
    return out * (amplitude / peak) if peak > 0 else out


def head_trajectory(head: HeadPose, t0_s: float, t1_s: float, rng: np.random.Generator,
                    max_shift_m: float = MAX_SHIFT_M, max_turn_deg: float = MAX_TURN_DEG,
                    rate_hz: float = RATE_HZ) -> HeadTrajectory:
    """Poses from ``t0_s`` to ``t1_s`` (s, device time) every ``1/rate_hz`` s (see the module docstring).

    Raises ``ValueError`` for a head pose outside the ranges, ``t1_s <= t0_s`` or negative limits.
    """
    if t1_s <= t0_s:
        raise ValueError(f"head trajectory: end {t1_s} s must come after start {t0_s} s")
    if max_shift_m < 0 or max_turn_deg < 0:
        raise ValueError("head trajectory: motion limits must be >= 0")
    step_us = int(round(1e6 / rate_hz))
    t_us = np.arange(int(round(t0_s * 1e6)), int(round(t1_s * 1e6)) + step_us, step_us, dtype=np.int64)
    T_rgb = t_device_rgb()
    T0 = glasses_pose(head) @ inverse(T_rgb)
    t = t_us * 1e-6
    d = _smooth_path(rng, t, rng.uniform(0.3, 1.0) * max_shift_m)
    w = _smooth_path(rng, t, rng.uniform(0.3, 1.0) * math.radians(max_turn_deg))
    T = np.tile(T0, (t.size, 1, 1))
    T[:, :3, :3] = so3_exp(w) @ T0[:3, :3]
    T[:, :3, 3] = T0[:3, 3] + d
    return HeadTrajectory(head=head, t_us=t_us, T_world_device=T, T_device_rgb=T_rgb, T_device_cpf=t_device_cpf_sim())


def in_view(head: HeadPose, points: np.ndarray, margin_px: float = 40.0) -> bool:
    """Whether every base point (N, 3) projects into the glasses image at ``head``, ``margin_px`` inside."""
    K = GLASSES_INTRINSICS
    uv, z = project_base(K, glasses_pose(head, strict=False), np.atleast_2d(points))
    return bool(np.all(z > 0) and np.all(uv >= margin_px) and np.all(uv[:, 0] <= K.width - margin_px)
                and np.all(uv[:, 1] <= K.height - margin_px))


def draw_head_pose(rng: np.random.Generator, points: np.ndarray | None = None, margin_px: float = 40.0,
                   tries: int = 400) -> HeadPose:
    """A :class:`HeadPose` uniform in the ranges of :mod:`famhri_rt.sim.cameras` (yaw in ``YAW_DEG``)
    whose image holds every base point (N, 3) of ``points`` ``margin_px`` inside the border; the first of
    ``tries`` draws that does, else the draw with the points nearest the image centre."""
    best: tuple[float, HeadPose] | None = None
    for _ in range(tries):
        head = HeadPose(distance=float(rng.uniform(*GLASSES_DISTANCE)), height=float(rng.uniform(*GLASSES_HEIGHT)),
                        pitch_deg=float(rng.uniform(*GLASSES_PITCH)), yaw_deg=float(rng.uniform(*YAW_DEG)))
        if points is None or in_view(head, points, margin_px):
            return head
        uv, z = project_base(GLASSES_INTRINSICS, glasses_pose(head), np.atleast_2d(points))
        worst = float(np.max(np.abs(uv - [GLASSES_INTRINSICS.cx, GLASSES_INTRINSICS.cy]))) if np.all(z > 0) else np.inf
        if best is None or worst < best[0]:
            best = (worst, head)
    assert best is not None
    return best[1]
