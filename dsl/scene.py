"""Scene model: the world a plan is checked against.

Frame: the robot base (x forward, y left, z up), metres and radians. An object
is a box or an upright cylinder; ``position`` is the centre of its shape and
``size`` its full extents ``(sx, sy, sz)`` before the yaw rotation about +z
(a cylinder's diameter is ``sx``; ``sy`` is kept equal to it). The top of an
object is ``position.z + size.z / 2``; the tallest top is derived, never stored.

The optional robot camera uses OpenCV axes (x right, y down, z forward) and
``T_base_camera`` is the camera's pose in the base frame, so a point maps as
``p_base = R p_cam + t`` with ``[R | t]`` the top rows of ``T_base_camera``.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

Finite = Annotated[float, Field(allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
Vec3 = tuple[Finite, Finite, Finite]

#: TCP position (m, base frame) of the Franka "ready" pose
#: q = (0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4); used when a scene gives no ``tcp``.
READY_TCP: tuple[float, float, float] = (0.307, 0.0, 0.487)


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Workspace(_Model):
    """Axis-aligned box (m, base frame) that every target and TCP must stay in."""

    min: Vec3
    max: Vec3

    @model_validator(mode="after")
    def _ordered(self) -> Workspace:
        if any(lo >= hi for lo, hi in zip(self.min, self.max)):
            raise ValueError(f"workspace min {list(self.min)} must be below max {list(self.max)} on every axis")
        return self

    def contains(self, p: tuple[float, float, float] | np.ndarray, tol: float = 1e-9) -> bool:
        """True when ``min - tol <= p <= max + tol`` on every axis."""
        return all(lo - tol <= x <= hi + tol for x, lo, hi in zip(p, self.min, self.max))


class SceneObject(_Model):
    """One object on the table (see the module docstring for frames and units)."""

    id: Annotated[str, Field(min_length=1, max_length=64, pattern=r"^[A-Za-z0-9_.\-]+$")]
    category: Annotated[str, Field(min_length=1)]
    shape: Literal["box", "cylinder"] = "box"
    position: Vec3
    yaw: Finite = 0.0
    size: tuple[Positive, Positive, Positive]
    image_box: tuple[Finite, Finite, Finite, Finite] | None = Field(
        default=None, description="robot-camera pixels: xmin, ymin, xmax, ymax"
    )
    graspable: bool = True
    receptacle: bool = False
    pourable: bool = False

    @field_validator("image_box")
    @classmethod
    def _box_ordered(cls, box: tuple[float, float, float, float] | None) -> tuple[float, float, float, float] | None:
        if box is not None and (box[0] > box[2] or box[1] > box[3]):
            raise ValueError(f"image_box {list(box)} must be xmin, ymin, xmax, ymax with min <= max")
        return box

    @property
    def top_z(self) -> float:
        """Height (m, base z) of the object's top face."""
        return self.position[2] + self.size[2] / 2.0

    @property
    def bottom_z(self) -> float:
        """Height (m, base z) of the object's bottom face."""
        return self.position[2] - self.size[2] / 2.0

    @property
    def horizontal_extent(self) -> float:
        """Widest horizontal extent (m): the diameter of a cylinder, the diagonal of a box's footprint."""
        return self.size[0] if self.shape == "cylinder" else math.hypot(self.size[0], self.size[1])

    @property
    def image_box_area(self) -> float:
        """Area (px^2) of the robot-image box, ``inf`` without one."""
        if self.image_box is None:
            return math.inf
        x0, y0, x1, y1 = self.image_box
        return (x1 - x0) * (y1 - y0)

    def box_contains_pixel(self, u: float, v: float) -> bool:
        """True when pixel ``(u, v)`` lies inside the (closed) robot-image box."""
        if self.image_box is None:
            return False
        x0, y0, x1, y1 = self.image_box
        return x0 <= u <= x1 and y0 <= v <= y1

    def footprint_contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """True when base-frame point ``(x, y)`` (m) lies over the object's footprint.

        ``margin`` (m) shrinks (> 0) or grows (< 0) the footprint.
        """
        dx, dy = x - self.position[0], y - self.position[1]
        if self.shape == "cylinder":
            return math.hypot(dx, dy) <= self.size[0] / 2.0 - margin
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        return abs(lx) <= self.size[0] / 2.0 - margin and abs(ly) <= self.size[1] / 2.0 - margin


class Camera(_Model):
    """Pinhole robot camera: intrinsics (px) and pose ``T_base_camera`` (OpenCV axes)."""

    width: Annotated[int, Field(gt=0)]
    height: Annotated[int, Field(gt=0)]
    fx: Positive
    fy: Positive
    cx: Finite
    cy: Finite
    T_base_camera: tuple[tuple[Finite, Finite, Finite, Finite], ...]

    @field_validator("T_base_camera")
    @classmethod
    def _rigid(cls, T: tuple[tuple[float, ...], ...]) -> tuple[tuple[float, ...], ...]:
        m = np.asarray(T, dtype=float)
        if m.shape != (4, 4):
            raise ValueError(f"T_base_camera must be 4 rows of 4, got shape {list(m.shape)}")
        if not np.allclose(m[3], [0.0, 0.0, 0.0, 1.0], atol=1e-6):
            raise ValueError("T_base_camera's last row must be [0, 0, 0, 1]")
        R = m[:3, :3]
        if not np.allclose(R @ R.T, np.eye(3), atol=1e-4) or np.linalg.det(R) < 0.0:
            raise ValueError("T_base_camera's rotation block must be orthonormal with determinant +1")
        return T

    @property
    def matrix(self) -> np.ndarray:
        """``T_base_camera`` as a 4x4 array."""
        return np.asarray(self.T_base_camera, dtype=float)

    def ray(self, u: float, v: float) -> tuple[np.ndarray, np.ndarray]:
        """Origin and unit direction (base frame) of the ray through pixel ``(u, v)``."""
        T = self.matrix
        d_cam = np.array([(u - self.cx) / self.fx, (v - self.cy) / self.fy, 1.0])
        d = T[:3, :3] @ d_cam
        return T[:3, 3].copy(), d / np.linalg.norm(d)

    def pixel_to_plane(self, u: float, v: float, z: float) -> tuple[float, float] | None:
        """Where the pixel's ray meets the horizontal plane at height ``z`` (m).

        Solves ``o_z + s d_z = z`` for ``s > 0``; ``None`` when the ray is parallel
        to the plane or meets it behind the camera.
        """
        o, d = self.ray(u, v)
        if abs(d[2]) < 1e-12:
            return None
        s = (z - o[2]) / d[2]
        if s <= 0.0:
            return None
        p = o + s * d
        return float(p[0]), float(p[1])

    def project(self, p_base: np.ndarray | tuple[float, float, float]) -> tuple[float, float] | None:
        """Pixel ``(u, v)`` of a base-frame point, ``None`` behind the camera."""
        T = self.matrix
        p_cam = T[:3, :3].T @ (np.asarray(p_base, dtype=float) - T[:3, 3])
        if p_cam[2] <= 1e-9:
            return None
        return (float(self.fx * p_cam[0] / p_cam[2] + self.cx), float(self.fy * p_cam[1] / p_cam[2] + self.cy))

    def in_image(self, u: float, v: float) -> bool:
        """True when ``(u, v)`` lies on the image (pixel edges 0..width, 0..height)."""
        return 0.0 <= u <= self.width and 0.0 <= v <= self.height


class GripperState(_Model):
    """Gripper at the start of the plan: ``open`` or ``closed``, and what it holds."""

    state: Literal["open", "closed"]
    holding: str | None = None

    @model_validator(mode="after")
    def _closed_if_holding(self) -> GripperState:
        if self.holding is not None and self.state != "closed":
            raise ValueError("a gripper that holds an object must be 'closed'")
        return self


class Scene(_Model):
    """The world: table plane, workspace, objects and optional camera/gripper/TCP."""

    table_height: Finite = 0.0
    workspace: Workspace
    objects: list[SceneObject] = Field(default_factory=list)
    camera: Camera | None = None
    gripper: GripperState | None = None
    tcp: Vec3 | None = None

    @model_validator(mode="after")
    def _consistent(self) -> Scene:
        ids = [o.id for o in self.objects]
        dup = sorted({i for i in ids if ids.count(i) > 1})
        if dup:
            raise ValueError(f"object ids must be unique; repeated: {', '.join(dup)}")
        if self.gripper is not None and self.gripper.holding is not None and self.gripper.holding not in ids:
            raise ValueError(f"gripper holds {self.gripper.holding!r}, which is not a scene object")
        return self

    def object(self, object_id: str) -> SceneObject | None:
        """The object with this id, or ``None``."""
        for o in self.objects:
            if o.id == object_id:
                return o
        return None

    @property
    def ids(self) -> list[str]:
        """Object ids in scene order."""
        return [o.id for o in self.objects]

    @property
    def tallest_top(self) -> float:
        """Highest object top (m, base z); the table height when the table is empty."""
        return max((o.top_z for o in self.objects), default=self.table_height)

    @property
    def start_tcp(self) -> tuple[float, float, float]:
        """Where the TCP starts: the scene's ``tcp``, else the ready pose's."""
        return self.tcp if self.tcp is not None else READY_TCP

    def object_at_pixel(self, u: float, v: float) -> SceneObject | None:
        """Smallest object whose robot-image box contains pixel ``(u, v)``.

        A fruit lying on a plate has the smaller box and wins over the plate;
        ties keep scene order.
        """
        hits = [o for o in self.objects if o.box_contains_pixel(u, v)]
        return min(hits, key=lambda o: o.image_box_area) if hits else None
