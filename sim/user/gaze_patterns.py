"""The paper's gaze patterns G1-G4 over one word window, on a plane of gaze.

Table frame: centimetres, z up from the table top, objects as upright cylinders
(:class:`TableObject`: centre (x, y), radius, height). The patterns are planned on a
2D plane of gaze through a :class:`Projector` (table cm -> plane units): the
benchmark's fisheye image (px), or the table itself (:class:`TablePlane`: (x, y) cm),
with the local scale :class:`~.gaze_noise.PlaneScale`. Eye movements are those of
:mod:`.saccades`, the tracker error that of :mod:`.gaze_noise`.

Window [0, T) s; switch times are fractions of T; the point looked at on an object is
its middle (cylinder axis at mid height, plate top) plus a uniform offset within 30 %
of its radius (35 % for plates), +-25 % of its height (:func:`look_point`).

* G1 fixed on the target through the window.
* G2 "sweep, then fixed gaze": a sweep from the far end whose primary saccade lands at
  U(0.25, 0.6) T, with undershoot and corrective saccade, then the fixation.
* G3 "fixed gaze, then sweep": fixating until U(0.4, 0.75) T, then a sweep at its own
  pace towards the far end, resting there.
* G4 "sweep until near the target, then drift": the gaze searches over a look-alike
  (another candidate of the target's category), coming from beyond it from U(0, 0.1) T,
  steps off it towards the target (U(5, 15) cm, at most 0.4 of the way) from
  U(0.2, 0.45) T, and reaches the target with one saccade at U(0.65, 0.95) T,
  overshooting by U(-0.5, 2.5) cm (scatter sd 0.5 cm), no corrective saccade, then
  drifts on at U(0, 15) cm/s (:class:`~.saccades.Drift`).

The far end of a G2/G3 sweep (:func:`far_point`): half of the time a look-alike, a
quarter another object, a quarter a table point 20-45 cm away; objects nearer than
15 cm to the target are not far ends. ``benchmarks/bench_gaze_filter.py`` documents
why (the paper's ablation numbers); ``docs/fusion.md`` its results.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from .gaze_noise import PlaneScale
from .saccades import (SCAN_LATERAL_CM, SCAN_STEP_CM, SMOOTH_SPEED_CM_S, Drift, Leg, arrive_legs,
                       saccade_duration, sweep_from, sweep_through, sweep_to)

PATTERNS: tuple[str, ...] = ("G1", "G2", "G3", "G4")
#: The far end of a sweep: a table point this far from the target (cm), or another object at
#: least ``FAR_OBJECT_MIN_CM`` away; shares of look-alikes and other objects.
FAR_TABLE_CM = (20.0, 45.0)
FAR_OBJECT_MIN_CM = 15.0
FAR_ALIKE, FAR_OBJECT = 0.5, 0.25
#: When the pattern switches, as a fraction of the window T: G2 arrival, G3 departure, G4 arrival.
G2_ARRIVAL = (0.25, 0.60)
G3_DEPARTURE = (0.40, 0.75)
G4_ARRIVAL = (0.65, 0.95)
#: G4, the search over a look-alike (see the module docstring).
G4_START = (0.0, 0.10)
G4_BEYOND_DEG = 45.0
G4_COME_MIN_CM = 10.0
G4_LEAVE = (0.20, 0.45)
G4_STEP_MAX_SHARE = 0.4
#: G4, the arrival: overshoot along its direction (cm), landing scatter (sd, cm), drift on (cm/s).
G4_OVERSHOOT_CM = (-0.5, 2.5)
G4_LANDING_SD_CM = 0.5
G4_DRIFT_CM_S = (0.0, 15.0)


@dataclass
class TableObject:
    """An object on the table: category, centre (x, y) cm, radius cm, height cm, shape."""

    category: str
    xy: np.ndarray
    radius: float
    height: float
    sphere: bool = False


@dataclass(frozen=True)
class TableBounds:
    """The table top (cm): centre (x, y) and half extents; the benchmark's is 110 x 70 cm at the origin."""

    centre: tuple[float, float] = (0.0, 0.0)
    half: tuple[float, float] = (55.0, 35.0)

    def contains(self, xy: np.ndarray) -> bool:
        """Whether the table point ``xy`` (cm) is on the table."""
        return bool(abs(xy[0] - self.centre[0]) <= self.half[0] and abs(xy[1] - self.centre[1]) <= self.half[1])


class Projector(Protocol):
    """Table points (K, 3) cm -> plane of gaze (K, 2) plane units."""

    def project(self, pts: np.ndarray) -> np.ndarray: ...


class TablePlane:
    """The table itself as the plane of gaze: (x, y, z) cm -> (x, y) cm."""

    def project(self, pts: np.ndarray) -> np.ndarray:
        return np.atleast_2d(np.asarray(pts, dtype=float))[:, :2].copy()


def look_point(obj: TableObject, rng: np.random.Generator) -> np.ndarray:
    """Where on the object a fixation lands (table cm, (3,))."""
    frac = 0.35 if obj.category == "plate" else 0.30
    r = obj.radius * frac * np.sqrt(rng.uniform())
    b = rng.uniform(0, 2 * np.pi)
    z = obj.height if obj.category == "plate" else obj.height * (0.5 + rng.uniform(-0.25, 0.25))
    return np.array([obj.xy[0] + r * np.cos(b), obj.xy[1] + r * np.sin(b), z])


def far_point(rng: np.random.Generator, objs: list[TableObject], target: int, cands: list[int], cam: Projector,
              table: TableBounds = TableBounds()) -> np.ndarray:
    """The far end of a sweep (plane units): half of the time a look-alike (another candidate of the
    target's category), a quarter another object (or a look-alike when there is no other kind), a
    quarter a table point 20-45 cm from the target (on the table)."""
    far_enough = [i for i, o in enumerate(objs)
                  if i != target and np.linalg.norm(o.xy - objs[target].xy) >= FAR_OBJECT_MIN_CM]
    alike = [i for i in far_enough if i in cands]
    other = [i for i in far_enough if i not in cands] or alike
    u = rng.uniform()
    pool = alike if u < FAR_ALIKE else other if u < FAR_ALIKE + FAR_OBJECT else []
    if pool:
        return cam.project(look_point(objs[pool[rng.integers(len(pool))]], rng))[0]
    for _ in range(100):
        ang = rng.uniform(0, 2 * np.pi)
        xy = objs[target].xy + rng.uniform(*FAR_TABLE_CM) * np.array([np.cos(ang), np.sin(ang)])
        if table.contains(xy):
            break
    return cam.project(np.array([xy[0], xy[1], 0.0]))[0]


@dataclass
class SearchPath:
    """The look-alike a G4 sweep passes over: the point looked at on it (plane units), the unit direction
    (plane) from it towards where the sweep comes from, and the room (cm on the table) in that direction."""

    alike: np.ndarray
    away: np.ndarray
    room_cm: float


def table_room(xy: np.ndarray, direction: np.ndarray, table: TableBounds = TableBounds()) -> float:
    """Distance (cm) from xy along the unit ``direction`` to the edge of the table."""
    out = []
    for c, dc, m, h in zip(xy, direction, table.centre, table.half):
        if abs(dc) > 1e-12:
            out.append(((m + h if dc > 0 else m - h) - c) / dc)
    return max(0.0, min(out)) if out else float("inf")


def search_path(rng: np.random.Generator, objs: list[TableObject], target: int, cands: list[int], cam: Projector,
                table: TableBounds = TableBounds()) -> SearchPath:
    """The look-alike a G4 sweep passes over: another candidate (at least 15 cm from the target when
    there is one; ``cands`` must hold one besides the target), looked at as in a fixation; and the side
    the sweep comes from: a direction within 45 degrees of target -> look-alike, the first of up to 20
    draws with 15 cm of table beyond the look-alike, else the draw with the most. The direction is
    carried into the plane at the look-alike; lengths use the scale at the target."""
    others = [i for i in cands if i != target]
    far = [i for i in others if np.linalg.norm(objs[i].xy - objs[target].xy) >= FAR_OBJECT_MIN_CM]
    pool = far or others
    alike = objs[pool[rng.integers(len(pool))]]
    away = (alike.xy - objs[target].xy) / max(float(np.linalg.norm(alike.xy - objs[target].xy)), 1e-9)
    best = (-1.0, away)
    for _ in range(20):
        ang = np.deg2rad(rng.uniform(-G4_BEYOND_DEG, G4_BEYOND_DEG))
        w = np.array([[np.cos(ang), -np.sin(ang)], [np.sin(ang), np.cos(ang)]]) @ away
        room = table_room(alike.xy, w, table)
        if room > best[0]:
            best = (room, w)
        if room >= 15.0:
            break
    room, w = best
    look = look_point(alike, rng)
    a_px = cam.project(look)[0]
    w_px = cam.project(look + np.array([w[0], w[1], 0.0]))[0] - a_px
    return SearchPath(a_px, w_px / max(float(np.linalg.norm(w_px)), 1e-9), room)


def plan(rng: np.random.Generator, pattern: str, T: float, tgt: np.ndarray, far: np.ndarray | SearchPath,
         sc: PlaneScale, smooth: bool) -> tuple[list[Leg], Drift | None, float | None]:
    """Gaze legs of one pattern over the window [0, T) s (legs span -10..10 s); ``tgt`` the point looked at
    and ``far`` the sweep's far end (plane units), for G4 the search path. Returns the legs, G4's drift
    after the arrival (else None) and the time of the pattern's switch (arrival at or departure from the
    target; None for G1). ``smooth``: gliding sweeps, else scanning."""
    if pattern == "G1":
        return [Leg("fix", -10.0, 10.0, tgt)], None, None
    if pattern == "G2":
        t_a = rng.uniform(*G2_ARRIVAL) * T
        sweep = sweep_to(rng, far, tgt, t_a, sc, smooth)
        if smooth:
            return sweep + [Leg("fix", t_a, 10.0, tgt)], None, t_a
        last = sweep[-1]  # the last step becomes a primary saccade with undershoot (+ corrective)
        arr, _ = arrive_legs(rng, last.p0, tgt, last.t0, (0.93, 0.05), True, sc)
        return sweep[:-1] + arr, None, arr[0].t1
    if pattern == "G3":
        t_l = rng.uniform(*G3_DEPARTURE) * T
        return [Leg("fix", -10.0, t_l, tgt)] + sweep_from(rng, tgt, far, t_l, sc, smooth), None, t_l + 0.02
    if pattern != "G4":
        raise ValueError(f"unknown gaze pattern {pattern!r}; expected one of {', '.join(PATTERNS)}")
    return g4_legs(rng, T, tgt, far, sc, smooth)


def g4_legs(rng: np.random.Generator, T: float, tgt: np.ndarray, search: SearchPath, sc: PlaneScale, smooth: bool
            ) -> tuple[list[Leg], Drift, float]:
    """G4 over the window [0, T) (s; plane units), built back from the arrival (see the module docstring):
    when a short word leaves too little time for the search, its earlier parts start before the window.
    Returns the legs, the drift after the arrival and the arrival time."""
    k = sc.per_cm
    t_a = rng.uniform(*G4_ARRIVAL) * T
    way = tgt - search.alike
    way_cm = float(np.linalg.norm(way)) / k
    along = way / max(way_cm * k, 1e-9)
    step_cm = min(rng.uniform(*SCAN_STEP_CM), G4_STEP_MAX_SHARE * way_cm)
    lateral = rng.normal(0.0, SCAN_LATERAL_CM * k) * np.array([-along[1], along[0]])
    p = search.alike + step_cm * k * along + lateral
    direction = (tgt - p) / max(float(np.linalg.norm(tgt - p)), 1e-9)
    land = tgt + direction * rng.uniform(*G4_OVERSHOOT_CM) * k + rng.normal(0.0, G4_LANDING_SD_CM * k, 2)
    drift = direction * rng.uniform(*G4_DRIFT_CM_S) * k
    t_f = t_a - saccade_duration(p, land, sc)
    step = sweep_through(rng, search.alike, p, rng.uniform(*G4_LEAVE) * T, t_f, sc, smooth)[1:]
    t_go = step[0].t0
    t_s = rng.uniform(*G4_START) * T
    e_cm = min(max(rng.uniform(*SMOOTH_SPEED_CM_S) * (t_go - t_s), G4_COME_MIN_CM), search.room_cm)
    come = sweep_through(rng, search.alike + search.away * e_cm * k, search.alike, t_s, t_go, sc, smooth)
    final = [Leg("sac", t_f, t_a, p, land), Leg("fix", t_a, 10.0, land)]
    return come + step + final, Drift(t_a, drift), t_a
