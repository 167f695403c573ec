"""The synthetic user's gaze over a whole interaction, on the table frame (cm), at the tracker's rate.

Each look k has a word window ``W_k = [s_k, e_k)`` (s) and a pattern (G1-G4) planned by
:func:`~.gaze_patterns.plan` on the table plane (:class:`~.gaze_patterns.TablePlane`,
``PlaneScale(per_cm=1, per_rad=d_k)``, d_k the CPF's distance to the point looked at, cm),
shifted to start at ``s_k`` and redrawn (up to ``MAX_REDRAWS`` times) until its switch
falls between the window's first and last samples (:func:`plan_look`).

Between looks (:func:`build_timeline`) the gaze is ready to leave look k at
``r_k = max(e_k, start of its final fixation) + U(50, 150) ms`` and makes one
main-sequence saccade (minimum jerk) to where look k+1 starts (its target for G1/G3, the
sweep's far end for G2, the search's start for G4), starting at
``c_k = min(r_k, L - lead - dur)``, ``L`` = ``s_{k+1}`` or the pattern's first movement if
earlier, lead ``U(0.1, 0.3)`` s. Three cases keep each window's pattern whole:

* ``c_k >= e_k``: as planned; with at least ``DISTRACTOR_MIN_S`` of fixation to spare the
  gaze visits another object on the way (probability ``DISTRACTOR_P``);
* ``c_k < e_k`` because look k+1's lead-in (a G2/G4 sweep on its way) starts early: the
  saccade leaves at ``max(e_k, min(r_k, s_{k+1} - lead - dur))`` and joins the sweep where it
  is then;
* ``c_k < e_k`` because the words are too close (adjacent spans): the saccade starts as
  late as it can and still land by ``L``, but never before the middle of ``W_k`` (never before
  ``e_k`` when look k is a C2 look); it may then land after ``L``.

Before the first look the gaze rests on another object when there is time, else on the
first look's start. Each segment (the transition into look k and look k's pattern) gets one
tracker bias and per-sample noise (:func:`~.gaze_noise.tracker_error`); G4's drift lasts to
``e_k``. Positions are noise-free (:func:`~.saccades.position_at`) at the cuts.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .gaze_noise import NoiseModel, PlaneScale, tracker_error
from .gaze_patterns import SearchPath, TableObject, TablePlane, far_point, look_point, plan, search_path
from .saccades import Drift, Leg, position_at, saccade_duration, sample
from .targets import LookTarget, Scene, surface_height

MAX_REDRAWS = 20
LATENCY_S = (0.05, 0.15)
LEAD_S = (0.10, 0.30)
DISTRACTOR_P = 0.7
DISTRACTOR_MIN_S = 0.25


@dataclass
class PlannedLook:
    """One look's pattern in absolute time (s) on the table frame (cm): window, legs, drift, switch time,
    the point looked at (x, y, z cm) and the object index the gaze goes to (None: a table point)."""

    window: tuple[float, float]
    pattern: str
    smooth: bool
    look_cm: np.ndarray
    sc: PlaneScale
    legs: list[Leg]
    drift: Drift | None
    t_switch: float | None
    object_index: int | None
    c2: bool


@dataclass(frozen=True)
class Timeline:
    """Gaze samples: times (N,) s, eye (noise-free aim + fixational movements) and measured gaze (N, 2) cm,
    the look each sample's time falls in (-1: none) and its segment; per look the landing time (s)
    on its start and the departure time (s) to the next; per segment the object visited on the way."""

    t_s: np.ndarray
    eye_cm: np.ndarray
    gaze_cm: np.ndarray
    look_index: np.ndarray
    segment: np.ndarray
    landed_s: tuple[float, ...]
    left_s: tuple[float, ...]
    distractors: tuple[int | None, ...]


def plan_look(rng: np.random.Generator, scene: Scene, target: LookTarget, pattern: str, smooth: bool,
              window: tuple[float, float], times_s: np.ndarray, eye_cm: np.ndarray) -> PlannedLook:
    """Plan one look's pattern (see the module docstring); ``eye_cm`` is the CPF's position (table frame)."""
    objs: list[TableObject] = list(scene.objects)
    if target.object_index is None:
        objs.append(TableObject("table", np.array(target.point_cm, dtype=float), 0.0, 0.0))
        ti, cands = len(objs) - 1, [len(objs) - 1]
    else:
        ti = target.object_index
        cands = [i for i, o in enumerate(objs) if o.category == objs[ti].category]
    if pattern == "G4" and len(objs) < 2:
        pattern = "G2"  # nothing to search over
    look = look_point(objs[ti], rng)
    look[2] = surface_height(scene, look[None, :2])[0]
    sc = PlaneScale(per_cm=1.0, per_rad=float(np.linalg.norm(look - eye_cm)))
    plane = TablePlane()
    if pattern == "G4":
        pool = cands if len(cands) > 1 else list(range(len(objs)))
        far: np.ndarray | SearchPath = search_path(rng, objs, ti, pool, plane, scene.table)
    else:
        far = far_point(rng, objs, ti, cands, plane, scene.table)
    s, e = window
    rel = times_s[(times_s >= s) & (times_s < e)] - s
    for _ in range(MAX_REDRAWS):
        legs, drift, t_switch = plan(rng, pattern, e - s, look[:2], far, sc, smooth)
        if t_switch is None or rel.size == 0 or rel.min() < t_switch <= rel.max():
            break
    for leg in legs:
        leg.t0, leg.t1 = leg.t0 + s, leg.t1 + s
    legs[-1].t1 = float("inf")  # the final fixation holds until the gaze leaves for the next look
    if drift is not None:  # G4's drift lasts to the end of the window
        drift = Drift(drift.t0 + s, drift.velocity, e)
    return PlannedLook(window, pattern, smooth, look, sc, legs, drift, None if t_switch is None else t_switch + s,
                       target.object_index, target.conflict == "C2")


def _eye(rng: np.random.Generator, legs: list[Leg], t: np.ndarray, sc: PlaneScale, drift: Drift | None) -> np.ndarray:
    """:func:`~.saccades.sample`, with times no leg covers at the path's nearest end."""
    out = sample(rng, legs, t, sc, drift)
    covered = np.zeros(t.size, bool)
    for leg in legs:
        covered |= (t >= leg.t0) & (t < leg.t1)
    for i in np.flatnonzero(~covered):
        out[i] = position_at(legs, float(t[i]), drift)
    return out


@dataclass
class _Segment:
    """The transition into look k (legs, landing time, object visited) and the segment's time range (s)."""

    k: int
    t0: float
    trans: list[Leg]
    land: float
    distractor: int | None
    t1: float = float("inf")


def _distractor(rng: np.random.Generator, scene: Scene, exclude: set[int | None]) -> int | None:
    pool = [i for i in range(len(scene.objects)) if i not in exclude]
    return pool[int(rng.integers(len(pool)))] if pool else None


def _enter_first(rng: np.random.Generator, scene: Scene, p: PlannedLook, t_begin: float) -> _Segment:
    """Before the first look: on another object, then a saccade to the look's start, if there is time."""
    lead = rng.uniform(*LEAD_S)
    d_idx = _distractor(rng, scene, {p.object_index})
    if d_idx is not None:
        d_pt = look_point(scene.objects[d_idx], rng)[:2]
        dur = saccade_duration(d_pt, p.legs[0].p0, p.sc)
        c = min(p.window[0], p.legs[0].t1) - lead - dur
        if c - t_begin >= LATENCY_S[1]:
            trans = [Leg("fix", t_begin - 1.0, c, d_pt), Leg("sac", c, c + dur, d_pt, p.legs[0].p0)]
            return _Segment(0, t_begin, trans, c + dur, d_idx)
    return _Segment(0, t_begin, [], t_begin - 1.0, None)


def _enter_next(rng: np.random.Generator, scene: Scene, prev: PlannedLook, p: PlannedLook, k: int) -> _Segment:
    """From look k-1 to look k: leave, maybe visit another object, land before the window (module docstring)."""
    s_next, moves_at = p.window[0], p.legs[0].t1
    p_to = p.legs[0].p0
    latest = min(s_next, moves_at)
    lead = rng.uniform(*LEAD_S)
    e_prev = prev.window[1]
    floor = e_prev if prev.c2 else 0.5 * (prev.window[0] + e_prev)
    ready = max(e_prev, prev.legs[-1].t0) + rng.uniform(*LATENCY_S)
    dur = saccade_duration(position_at(prev.legs, ready, prev.drift), p_to, p.sc)
    c = min(ready, latest - lead - dur)
    if c < e_prev and moves_at < s_next:
        # look k's lead-in (a sweep on its way) reaches back into look k-1's window: join it on the way
        c = max(e_prev, min(ready, s_next - lead - dur))
        for _ in range(2):
            p_from = position_at(prev.legs, c, prev.drift)
            p_to = position_at(p.legs, c + dur, p.drift)
            dur = saccade_duration(p_from, p_to, p.sc)
        return _Segment(k, c, [Leg("sac", c, c + dur, p_from, p_to)], c + dur, None)
    if c < floor:
        c = max(floor, min(ready, latest - dur))
    p_from = position_at(prev.legs, c, prev.drift)
    d_idx = _distractor(rng, scene, {p.object_index, prev.object_index})
    if d_idx is not None:
        d_pt = look_point(scene.objects[d_idx], rng)[:2]
        d1, d2 = saccade_duration(p_from, d_pt, p.sc), saccade_duration(d_pt, p_to, p.sc)
        c2 = latest - lead - d2
        if c2 - (c + d1) >= DISTRACTOR_MIN_S and rng.uniform() < DISTRACTOR_P:
            trans = [Leg("sac", c, c + d1, p_from, d_pt), Leg("fix", c + d1, c2, d_pt), Leg("sac", c2, c2 + d2, d_pt, p_to)]
            return _Segment(k, c, trans, c2 + d2, d_idx)
    dur = saccade_duration(p_from, p_to, p.sc)
    return _Segment(k, c, [Leg("sac", c, c + dur, p_from, p_to)], c + dur, None)


def build_timeline(rng: np.random.Generator, scene: Scene, plans: list[PlannedLook], times_s: np.ndarray,
                   t_begin: float, noise: NoiseModel) -> Timeline:
    """Stitch the looks into one gaze path from ``t_begin`` on and sample it at ``times_s`` (s)."""
    if not plans:
        raise ValueError("a gaze timeline needs at least one look")
    segs = [_enter_first(rng, scene, plans[0], t_begin)]
    for k in range(1, len(plans)):
        segs.append(_enter_next(rng, scene, plans[k - 1], plans[k], k))
        segs[-2].t1 = segs[-1].t0
    n = times_s.size
    eye, gaze, segment = np.zeros((n, 2)), np.zeros((n, 2)), np.full(n, -1)
    for seg in segs:
        p = plans[seg.k]
        p.legs[0].t0 = seg.land
        sel = np.flatnonzero((times_s >= seg.t0) & (times_s < seg.t1))
        if sel.size == 0:
            continue
        t = times_s[sel]
        before = t < seg.land
        out = np.zeros((sel.size, 2))
        if before.any():
            out[before] = _eye(rng, seg.trans, t[before], p.sc, None)
        out[~before] = _eye(rng, p.legs, t[~before], p.sc, p.drift)
        eye[sel] = out
        gaze[sel] = tracker_error(rng, out, p.sc.per_cm, noise)
        segment[sel] = seg.k
    look_index = np.full(n, -1)
    for k, p in enumerate(plans):
        look_index[(times_s >= p.window[0]) & (times_s < p.window[1])] = k
    return Timeline(times_s, eye, gaze, look_index, segment, tuple(s.land for s in segs),
                    tuple(s.t1 for s in segs), tuple(s.distractor for s in segs))
