"""The two cameras: the robot's fixed RGB-D camera and the user's glasses.

Poses are ``T_base_camera`` (4x4, base frame) in OpenCV axes: x right, y down,
z forward (the optical axis). A base point maps to pixels as
``p_c = R^T (p - t)``, ``u = fx x_c / z_c + cx``, ``v = fy y_c / z_c + cy``.
Pixel coordinates are continuous with the image spanning ``[0, W] x [0, H]``:
array element ``[r, c]`` covers ``[c, c+1] x [r, r+1]`` and its centre is
``(c + 0.5, r + 0.5)``; ``(cx, cy) = (W/2, H/2)``.

MuJoCo cameras look along their -z with y up, so ``R_mujoco = R_opencv
diag(1, -1, -1)``; MuJoCo renders square pixels, so ``fx = fy = (H/2) /
tan(fovy/2)``.

* Robot camera: like the Intel D435i colour stream, 1280 x 720 with 42 deg
  vertical (68.6 deg horizontal) field of view, fixed across the table from
  the robot, looking back at it and down, so that the whole table top is in
  view and the arm never stands between the camera and the objects in the
  ready pose.
* Glasses camera: Project Aria RGB, 1408 x 1408 pinhole with 110 deg field of
  view, at a head pose given by horizontal distance from the table centre
  (0.4-1.0 m), eye height above the table (0.3-0.7 m), pitch down (30-60 deg)
  and yaw about the table centre relative to the robot camera (any): yaw 0
  stands where the robot camera stands, +90 deg on the robot's left (+y).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from famhri_rt.dsl.scene import Camera

from .table import TABLE_HEIGHT, table_centre


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics: image size (px), focal lengths and principal point (px)."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @property
    def fovy_deg(self) -> float:
        """Vertical field of view (deg)."""
        return math.degrees(2.0 * math.atan(0.5 * self.height / self.fy))

    @property
    def fovx_deg(self) -> float:
        """Horizontal field of view (deg)."""
        return math.degrees(2.0 * math.atan(0.5 * self.width / self.fx))

    @property
    def K(self) -> np.ndarray:
        """3x3 camera matrix."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])


def square_pixel_intrinsics(width: int, height: int, fovy_deg: float) -> Intrinsics:
    """Intrinsics with ``fx = fy = (H/2) / tan(fovy/2)`` and the centre at ``(W/2, H/2)``."""
    f = 0.5 * height / math.tan(math.radians(fovy_deg) / 2.0)
    return Intrinsics(width, height, f, f, 0.5 * width, 0.5 * height)


ROBOT_INTRINSICS = square_pixel_intrinsics(1280, 720, 42.0)
GLASSES_INTRINSICS = square_pixel_intrinsics(1408, 1408, 110.0)

#: Robot camera: eye and aim point (m, base frame).
ROBOT_CAMERA_EYE: tuple[float, float, float] = (1.25, 0.0, 0.85)
ROBOT_CAMERA_TARGET: tuple[float, float, float] = (0.50, 0.0, 0.0)

#: Head-pose ranges of the glasses camera (m, m, deg).
GLASSES_DISTANCE = (0.4, 1.0)
GLASSES_HEIGHT = (0.3, 0.7)
GLASSES_PITCH = (30.0, 60.0)


def look_at(eye: np.ndarray | tuple[float, ...], target: np.ndarray | tuple[float, ...]) -> np.ndarray:
    """``T_base_camera`` (OpenCV axes) at ``eye`` with its optical axis through ``target``.

    ``z = (target - eye) / |.|``, ``x = z x e_z / |.|`` (horizontal, right),
    ``y = z x x`` (down in the image). Undefined for a vertical optical axis.
    """
    eye = np.asarray(eye, dtype=float)
    z = np.asarray(target, dtype=float) - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    if np.linalg.norm(x) < 1e-9:
        raise ValueError("look_at: the optical axis must not be vertical")
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, y, z, eye
    return T


def robot_camera_pose() -> np.ndarray:
    """``T_base_camera`` of the fixed robot camera (OpenCV axes)."""
    return look_at(ROBOT_CAMERA_EYE, ROBOT_CAMERA_TARGET)


@dataclass(frozen=True)
class HeadPose:
    """Where the glasses are: see the module docstring (m, m, deg, deg)."""

    distance: float = 0.45
    height: float = 0.45
    pitch_deg: float = 55.0
    yaw_deg: float = 30.0

    def check(self) -> None:
        """Raise ``ValueError`` when a value is outside the documented ranges."""
        for name, value, (lo, hi) in (
            ("distance", self.distance, GLASSES_DISTANCE),
            ("height", self.height, GLASSES_HEIGHT),
            ("pitch_deg", self.pitch_deg, GLASSES_PITCH),
        ):
            if not lo <= value <= hi:
                raise ValueError(f"glasses {name} {value} outside [{lo}, {hi}]")


def glasses_pose(head: HeadPose, strict: bool = True) -> np.ndarray:
    """``T_base_camera`` (OpenCV axes) of the glasses at ``head``.

    With ``c`` the table centre and ``h_0`` the horizontal unit vector from it
    towards the robot camera, ``h = Rz(yaw) h_0``; the eye is at
    ``c + distance h + (table height + height) e_z`` and looks along
    ``f = -cos(pitch) h - sin(pitch) e_z`` (level, no roll).
    """
    if strict:
        head.check()
    c = np.asarray(table_centre())
    h0 = np.asarray(ROBOT_CAMERA_EYE) - c
    h0[2] = 0.0
    h0 /= np.linalg.norm(h0)
    a = math.radians(head.yaw_deg)
    h = np.array([math.cos(a) * h0[0] - math.sin(a) * h0[1], math.sin(a) * h0[0] + math.cos(a) * h0[1], 0.0])
    eye = c + head.distance * h + np.array([0.0, 0.0, TABLE_HEIGHT + head.height - c[2]])
    p = math.radians(head.pitch_deg)
    forward = -math.cos(p) * h - math.sin(p) * np.array([0.0, 0.0, 1.0])
    return look_at(eye, eye + forward)


def project(K: Intrinsics, T_base_camera: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pixels ``(N, 2)`` and camera depths ``z_c`` ``(N,)`` of base points ``(N, 3)``."""
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    R, t = T_base_camera[:3, :3], T_base_camera[:3, 3]
    pc = (pts - t) @ R
    z = pc[:, 2]
    safe = np.where(np.abs(z) < 1e-12, 1e-12, z)
    uv = np.stack([K.fx * pc[:, 0] / safe + K.cx, K.fy * pc[:, 1] / safe + K.cy], axis=1)
    return uv, z


def pixel_ray(K: Intrinsics, T_base_camera: np.ndarray, u: float, v: float) -> tuple[np.ndarray, np.ndarray]:
    """Origin and unit direction (base frame) of the ray through pixel ``(u, v)``."""
    d = T_base_camera[:3, :3] @ np.array([(u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0])
    return T_base_camera[:3, 3].copy(), d / np.linalg.norm(d)


def mujoco_camera_quat(T_base_camera: np.ndarray) -> np.ndarray:
    """MuJoCo camera orientation (w, x, y, z) for an OpenCV-axes pose."""
    R = T_base_camera[:3, :3] @ np.diag([1.0, -1.0, -1.0])
    # rotation matrix -> quaternion (Shepperd's method)
    tr = np.trace(R)
    if tr > 0:
        s = 2.0 * math.sqrt(1.0 + tr)
        q = np.array([0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s])
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
        q = np.empty(4)
        q[0] = (R[k, j] - R[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (R[j, i] + R[i, j]) / s
        q[1 + k] = (R[k, i] + R[i, k]) / s
    return q / np.linalg.norm(q)


def scene_camera(K: Intrinsics, T_base_camera: np.ndarray) -> Camera:
    """The DSL scene's ``camera`` entry for these intrinsics and pose."""
    rows = tuple(tuple(float(x) for x in row) for row in T_base_camera)
    return Camera(width=K.width, height=K.height, fx=K.fx, fy=K.fy, cx=K.cx, cy=K.cy, T_base_camera=rows)
