"""A motion segment: one straight TCP motion, one gripper event, or a wait.

Poses are in the robot base frame: ``position`` (m) of the TCP and
``rotation`` (3x3) of the TCP frame. The gripper points down
(``R_DOWN``: TCP x along base +x, z along base -z) turned by a yaw about the
vertical; pouring adds a tilt about a horizontal axis.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

#: TCP orientation pointing straight down with zero yaw (the ready pose's).
R_DOWN: np.ndarray = np.diag([1.0, -1.0, -1.0])

SegmentKind = Literal["move", "gripper", "wait"]


def rot_z(angle: float) -> np.ndarray:
    """Rotation (3x3) by ``angle`` (rad) about the base z axis."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_axis(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation (3x3) by ``angle`` (rad) about the unit ``axis`` (Rodrigues)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    K = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)


def down_with_yaw(yaw: float) -> np.ndarray:
    """TCP rotation pointing down, turned by ``yaw`` (rad, + = counter-clockwise from above)."""
    return rot_z(yaw) @ R_DOWN


def yaw_of(rotation: np.ndarray) -> float:
    """Yaw (rad) of a TCP rotation about the vertical: the heading of its x axis."""
    return float(np.arctan2(rotation[1, 0], rotation[0, 0]))


@dataclass(frozen=True)
class Segment:
    """One thing the loop does.

    ``move``: go in a straight line to ``position``/``rotation`` at most
    ``speed`` (m/s) and turning at most ``turn_speed`` (rad/s; ``None`` = the
    plan's default). ``gripper``: drive the
    fingers to ``width`` (m) with ``force`` (N), done when they stop.
    ``wait``: hold still ``duration`` (s).

    ``holding`` is the object carried (it moves with the TCP and is left out of
    collision distances); ``approach`` names an object the fingers may come
    close to and touch (the target of a final approach); ``contact_ok`` lists
    what may be touched during the segment; ``transit`` marks contact-free
    travel, over which tracking error is measured.
    """

    kind: SegmentKind
    name: str
    step: int
    position: np.ndarray | None = None
    rotation: np.ndarray | None = None
    speed: float | None = None
    turn_speed: float | None = None
    width: float | None = None
    force: float | None = None
    duration: float = 0.0
    holding: str | None = None
    approach: frozenset[str] = field(default_factory=frozenset)
    contact_ok: frozenset[str] = field(default_factory=frozenset)
    transit: bool = False

    def describe(self) -> str:
        """One line: ``step 3 carry: move to (0.450, -0.280, 0.250) m``."""
        if self.kind == "move" and self.position is not None:
            p = self.position
            return f"step {self.step} {self.name}: move to ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) m"
        if self.kind == "gripper":
            return f"step {self.step} {self.name}: gripper to {self.width:.3f} m, {self.force:.0f} N"
        return f"step {self.step} {self.name}: wait {self.duration:.2f} s"
