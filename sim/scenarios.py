"""Scenario layouts S1-S4 from a name and a seed, and their feasibility rules.

* ``S1``: nine pawns on a 3 x 3 grid, 15 cm apart (the grid's centre jitters
  by up to 3 cm, its yaw by up to 10 deg, each pawn by up to 5 mm).
* ``S2``, ``S3``, ``S4``: two cups, two fruits, two plates placed at random
  (plates first, then cups, then fruits), one generator per scenario and seed.
  The three share the object set (the paper's S2-S4 differ in the command, not
  the table); their layouts differ because the scenario name seeds the draw.

Feasibility (:func:`problems` lists what breaks it, empty when feasible): every
centre within ``PLACE_X`` x ``PLACE_Y`` and at a horizontal distance from the
base axis within ``REACH``; footprints (discs of the bounding diameter) at
least ``MIN_GAP`` apart (so open fingers fit between), pawns exempt as the
grid's 15 cm pitch leaves 12 cm; every object's bounding cylinder inside the
robot image with a margin of ``IMAGE_MARGIN`` px; each plate's floor wide enough
for two fruits side by side.

Ids are ``<category>_<k>``, k from 1, in the robot-camera order of
:func:`image_order`. Labels drawn on the objects are the same number k.
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass

import numpy as np

from . import cameras
from .objects import FRUIT, KINDS, PLATE_FLOOR_RADIUS
from .table import PLACE_X, PLACE_Y, REACH, TABLE_HEIGHT

SCENARIOS: tuple[str, ...] = ("S1", "S2", "S3", "S4")
#: Minimum free distance (m) between the footprints of two objects.
MIN_GAP: float = 0.045
#: Grid pitch of S1 (m).
PAWN_PITCH: float = 0.15
#: Pixels an object's projected bounding cylinder must stay inside the image border.
IMAGE_MARGIN: float = 10.0
#: Gap in u (px) that starts a new column when ordering ids.
COLUMN_GAP_PX: float = 10.0


class LayoutError(RuntimeError):
    """No feasible layout could be drawn (should not happen for any seed)."""


@dataclass(frozen=True)
class Placement:
    """One object of a layout: base-frame centre (m), yaw (rad), id and label."""

    id: str
    category: str
    position: tuple[float, float, float]
    yaw: float

    @property
    def label(self) -> str:
        """The number printed on the object's stickers (the k of its id)."""
        return self.id.rsplit("_", 1)[1]


@dataclass(frozen=True)
class Layout:
    """A scenario instance: name, seed and the placed objects (in id order per category)."""

    scenario: str
    seed: int
    placements: tuple[Placement, ...]

    def of(self, category: str) -> list[Placement]:
        """Placements of one category, ``<category>_1`` first."""
        return [p for p in self.placements if p.category == category]


def image_order(uv: np.ndarray, gap: float = COLUMN_GAP_PX) -> list[int]:
    """Indices of image points ``uv`` (N, 2) in id order.

    Sort by u; a new column starts wherever u jumps by more than ``gap`` px from
    the previous point; columns left to right, within a column by v (top first).
    """
    uv = np.asarray(uv, dtype=float).reshape(-1, 2)
    by_u = sorted(range(len(uv)), key=lambda i: (uv[i, 0], uv[i, 1]))
    columns: list[list[int]] = []
    for k, i in enumerate(by_u):
        if k == 0 or uv[i, 0] - uv[by_u[k - 1], 0] > gap:
            columns.append([])
        columns[-1].append(i)
    return [i for col in columns for i in sorted(col, key=lambda j: (uv[j, 1], uv[j, 0]))]


def _rng(scenario: str, seed: int) -> np.random.Generator:
    return np.random.default_rng([zlib.crc32(scenario.encode()), int(seed) & 0xFFFFFFFF, int(seed) >> 32])


def _centre_z(category: str) -> float:
    return TABLE_HEIGHT + KINDS[category].height / 2.0


def _facing_camera_yaw(rng: np.random.Generator, x: float, y: float) -> float:
    """Yaw that turns the object's +x (a sticker) towards the robot camera, +-30 deg."""
    ex, ey = cameras.ROBOT_CAMERA_EYE[0], cameras.ROBOT_CAMERA_EYE[1]
    return math.atan2(ey - y, ex - x) + float(rng.uniform(-math.radians(30), math.radians(30)))


def _pawn_grid(rng: np.random.Generator) -> list[tuple[str, float, float, float]]:
    cx = 0.50 + float(rng.uniform(-0.03, 0.03))
    cy = float(rng.uniform(-0.03, 0.03))
    a = float(rng.uniform(-math.radians(10), math.radians(10)))
    ca, sa = math.cos(a), math.sin(a)
    out = []
    for i in (-1, 0, 1):
        for j in (-1, 0, 1):
            gx, gy = i * PAWN_PITCH, j * PAWN_PITCH
            x = cx + ca * gx - sa * gy + float(rng.uniform(-0.005, 0.005))
            y = cy + sa * gx + ca * gy + float(rng.uniform(-0.005, 0.005))
            out.append(("pawn", x, y, _facing_camera_yaw(rng, x, y)))
    return out


def _table_objects(rng: np.random.Generator, tries: int = 400) -> list[tuple[str, float, float, float]] | None:
    out: list[tuple[str, float, float, float]] = []
    for category in ("plate", "plate", "cup", "cup", "fruit", "fruit"):
        for _ in range(tries):
            x, y = float(rng.uniform(*PLACE_X)), float(rng.uniform(*PLACE_Y))
            trial = out + [(category, x, y, 0.0)]
            if not _footprint_problems(trial) and not _single_problems(category, x, y):
                out.append((category, x, y, _facing_camera_yaw(rng, x, y)))
                break
        else:
            return None
    return out


def _single_problems(category: str, x: float, y: float) -> list[str]:
    r = math.hypot(x, y)
    bad = []
    if not (PLACE_X[0] <= x <= PLACE_X[1] and PLACE_Y[0] <= y <= PLACE_Y[1]):
        bad.append(f"{category} at ({x:.3f}, {y:.3f}) outside the placing area")
    if not REACH[0] <= r <= REACH[1]:
        bad.append(f"{category} at ({x:.3f}, {y:.3f}) is {r:.3f} m from the base axis, outside {REACH}")
    ring = bounding_points(category, (x, y, _centre_z(category)))
    uv, z = cameras.project(cameras.ROBOT_INTRINSICS, cameras.robot_camera_pose(), ring)
    K = cameras.ROBOT_INTRINSICS
    m = IMAGE_MARGIN
    if (z <= 0).any() or uv[:, 0].min() < m or uv[:, 1].min() < m or uv[:, 0].max() > K.width - m \
            or uv[:, 1].max() > K.height - m:
        bad.append(f"{category} at ({x:.3f}, {y:.3f}) not fully inside the robot image")
    return bad


def _footprint_problems(objs: list[tuple[str, float, float, float]]) -> list[str]:
    bad = []
    for i in range(len(objs)):
        for j in range(i):
            ci, xi, yi, _ = objs[i]
            cj, xj, yj, _ = objs[j]
            gap = MIN_GAP if not (ci == cj == "pawn") else 0.0
            need = KINDS[ci].diameter / 2.0 + KINDS[cj].diameter / 2.0 + gap
            if math.hypot(xi - xj, yi - yj) < need:
                bad.append(f"{ci} and {cj} closer than {need:.3f} m")
    return bad


def bounding_points(category: str, centre: tuple[float, float, float], n: int = 24) -> np.ndarray:
    """Points (2n, 3) on the rims of the bounding cylinder of an object centred at ``centre``."""
    kind = KINDS[category]
    a = 2.0 * np.pi * np.arange(n) / n
    r = kind.diameter / 2.0
    pts = []
    for dz in (-kind.height / 2.0, kind.height / 2.0):
        pts.append(np.stack([centre[0] + r * np.cos(a), centre[1] + r * np.sin(a), np.full(n, centre[2] + dz)], 1))
    return np.vstack(pts)


def _assign_ids(scenario: str, seed: int, objs: list[tuple[str, float, float, float]]) -> Layout:
    placements: list[Placement] = []
    K, T = cameras.ROBOT_INTRINSICS, cameras.robot_camera_pose()
    for category in ("pawn", "cup", "fruit", "plate"):
        group = [o for o in objs if o[0] == category]
        if not group:
            continue
        centres = np.array([(x, y, _centre_z(category)) for _, x, y, _ in group])
        uv, _ = cameras.project(K, T, centres)
        for k, i in enumerate(image_order(uv), start=1):
            _, x, y, yaw = group[i]
            placements.append(Placement(f"{category}_{k}", category, (x, y, _centre_z(category)), yaw))
    return Layout(scenario, seed, tuple(placements))


def layout(scenario: str, seed: int) -> Layout:
    """The feasible layout of ``scenario`` (``S1``-``S4``) for ``seed`` (any int >= 0)."""
    if scenario not in SCENARIOS:
        raise ValueError(f"unknown scenario {scenario!r}; choose one of {', '.join(SCENARIOS)}")
    rng = _rng(scenario, seed)
    for _ in range(200):
        objs = _pawn_grid(rng) if scenario == "S1" else _table_objects(rng)
        if objs is not None:
            out = _assign_ids(scenario, seed, objs)
            if not problems(out):
                return out
    raise LayoutError(f"no feasible layout for {scenario} seed {seed}")


def problems(lay: Layout) -> list[str]:
    """Every broken feasibility rule of ``lay`` (see the module docstring); empty when feasible."""
    objs = [(p.category, p.position[0], p.position[1], p.yaw) for p in lay.placements]
    bad = _footprint_problems(objs)
    for c, x, y, _ in objs:
        bad += _single_problems(c, x, y)
    if any(p.category == "plate" for p in lay.placements):
        if 2.0 * PLATE_FLOOR_RADIUS < 2.0 * FRUIT.diameter + 0.02:
            bad.append("plate floor too small for two fruits")
    ids = [p.id for p in lay.placements]
    if len(set(ids)) != len(ids):
        bad.append("repeated ids")
    return bad
