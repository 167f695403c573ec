"""Eye movements on a plane of gaze: fixations, saccades on the main sequence, scanning and gliding sweeps.

A gaze path is a list of :class:`Leg` over time (s) on a 2D plane (plane units,
scaled by :class:`~.gaze_noise.PlaneScale`): a fixation holds ``p0``; a saccade
``p0 -> p1`` follows the minimum-jerk profile ``s(u) = 10u^3 - 15u^4 + 6u^5``,
``u = (t - t0)/(t1 - t0)``, and lasts the main sequence ``21 ms + 2.2 ms/deg`` of its
amplitude; a glide (``lin``) moves at constant speed. Sweeps, the paper's "saccade
behaviour":

* scanning: steps of U(5, 15) cm along the path (lateral scatter sd 2 cm) with
  pauses of U(60, 150) ms between them (at 10 Hz a pause holds one or two samples,
  never the three of a fixation);
* gliding: constant speed U(40, 120) cm/s on the table (a head-driven shift).

A primary saccade onto a target (:func:`arrive_legs`) undershoots (gain
N(0.93, 0.05), scatter 4 % of the amplitude) and a corrective saccade follows after
100-200 ms when the error exceeds 1 deg. :func:`sample` evaluates a path at sample
times with the fixational movements of :func:`~.gaze_noise.fixational_noise` inside
fixations, plus an optional :class:`Drift` after a given time. Draws come from the
caller's generator in a fixed order; nothing raises on valid input.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .gaze_noise import PlaneScale, fixational_noise

#: Scanning sweeps: step amplitude (cm on the table) and the pause (intersaccadic fixation, s)
#: between two steps; lateral scatter (sd, cm) of the intermediate landing points.
SCAN_STEP_CM = (5.0, 15.0)
SCAN_PAUSE_S = (0.06, 0.15)
SCAN_LATERAL_CM = 2.0
#: Smooth sweeps: constant gaze speed on the table (cm/s) when the sweep keeps its own pace.
SMOOTH_SPEED_CM_S = (40.0, 120.0)
#: Pauses of a search sweep fitted to its time (s): never the three samples of a fixation at 10 Hz.
G4_PAUSE_S = (0.04, 0.15)


@dataclass
class Leg:
    """A piece of the gaze path: a fixation at ``p0`` or a movement ``p0 -> p1`` over [t0, t1] (s, plane units)."""

    kind: str  # "fix", "sac" (minimum jerk) or "lin" (constant speed)
    t0: float
    t1: float
    p0: np.ndarray
    p1: np.ndarray | None = None


@dataclass(frozen=True)
class Drift:
    """The gaze keeps moving at ``velocity`` (plane units/s) from ``t0`` until ``t1`` (s), added to the path."""

    t0: float
    velocity: np.ndarray
    t1: float = float("inf")


def saccade_duration(p0: np.ndarray, p1: np.ndarray, sc: PlaneScale) -> float:
    """Main sequence: 21 ms + 2.2 ms per degree of amplitude (s)."""
    amp_deg = np.rad2deg(float(np.linalg.norm(p1 - p0)) / sc.per_rad)
    return (21.0 + 2.2 * amp_deg) / 1000.0


def scan_points(rng: np.random.Generator, a: np.ndarray, b: np.ndarray, sc: PlaneScale, n: int) -> list[np.ndarray]:
    """Landing points of an n-step scanning sweep from a to b: a, n - 1 table points along the way
    (lateral scatter 2 cm), b."""
    dist = float(np.linalg.norm(b - a))
    normal = np.array([-(b - a)[1], (b - a)[0]]) / max(dist, 1e-9)
    mids = [a + (i / n) * (b - a) + rng.normal(0.0, SCAN_LATERAL_CM * sc.per_cm) * normal for i in range(1, n)]
    return [a, *mids, b]


def scan_steps(rng: np.random.Generator, a: np.ndarray, b: np.ndarray, sc: PlaneScale) -> int:
    """Number of steps of a scanning sweep: the path in steps of U(5, 15) cm."""
    return max(1, int(np.ceil(float(np.linalg.norm(b - a)) / (rng.uniform(*SCAN_STEP_CM) * sc.per_cm))))


def scan_legs(pts: list[np.ndarray], t0: float, pauses: np.ndarray, sc: PlaneScale) -> tuple[list[Leg], float]:
    """Saccades between consecutive points from t0, with ``pauses[i]`` after the i-th one; returns the end time."""
    legs: list[Leg] = []
    t = t0
    for i in range(len(pts) - 1):
        d = saccade_duration(pts[i], pts[i + 1], sc)
        legs.append(Leg("sac", t, t + d, pts[i], pts[i + 1]))
        t += d
        if i < len(pts) - 2:
            legs.append(Leg("fix", t, t + pauses[i], pts[i + 1]))
            t += pauses[i]
    return legs, t


def _shift(legs: list[Leg], dt: float) -> None:
    for leg in legs:
        leg.t0, leg.t1 = leg.t0 + dt, leg.t1 + dt


def sweep_to(rng: np.random.Generator, a: np.ndarray, b: np.ndarray, t_arrive: float, sc: PlaneScale,
             smooth: bool) -> list[Leg]:
    """A sweep from a that reaches b at ``t_arrive``, at its own pace (G2); before it the gaze is on a."""
    if smooth:
        dur = float(np.linalg.norm(b - a)) / (rng.uniform(*SMOOTH_SPEED_CM_S) * sc.per_cm)
        return [Leg("fix", -10.0, t_arrive - dur, a), Leg("lin", t_arrive - dur, t_arrive, a, b)]
    pts = scan_points(rng, a, b, sc, scan_steps(rng, a, b, sc))
    pauses = rng.uniform(*SCAN_PAUSE_S, len(pts))
    legs, t_end = scan_legs(pts, 0.0, pauses, sc)
    _shift(legs, t_arrive - t_end)
    return [Leg("fix", -10.0, legs[0].t0, a), *legs]


def sweep_from(rng: np.random.Generator, a: np.ndarray, b: np.ndarray, t_leave: float, sc: PlaneScale,
               smooth: bool) -> list[Leg]:
    """A sweep that leaves a at ``t_leave`` towards b, at its own pace, then rests on b (G3)."""
    if smooth:
        dur = float(np.linalg.norm(b - a)) / (rng.uniform(*SMOOTH_SPEED_CM_S) * sc.per_cm)
        return [Leg("lin", t_leave, t_leave + dur, a, b), Leg("fix", t_leave + dur, 10.0, b)]
    pts = scan_points(rng, a, b, sc, scan_steps(rng, a, b, sc))
    legs, t_end = scan_legs(pts, t_leave, rng.uniform(*SCAN_PAUSE_S, len(pts)), sc)
    return [*legs, Leg("fix", t_end, 10.0, b)]


def sweep_through(rng: np.random.Generator, a: np.ndarray, b: np.ndarray, t_start: float, t_arrive: float,
                  sc: PlaneScale, smooth: bool) -> list[Leg]:
    """A search sweep from a onto b that fills [t_start, t_arrive] (G4). Gliding: the constant speed
    that fills it, at most 120 cm/s (faster, it starts earlier), ending on b at t_arrive. Scanning:
    the number of steps (>= 2 cm each) that fills the time best with pauses of a drawn U(60, 150) ms,
    each step followed by a pause (the last one on b, until t_arrive); the pauses are then stretched
    or shrunk to fill it, kept within ``G4_PAUSE_S`` (40-150 ms): time left over the gaze stays on a,
    and a span too short starts the sweep earlier. Before the sweep the gaze is on a."""
    dist = float(np.linalg.norm(b - a))
    k = sc.per_cm
    if smooth:
        t_start = min(t_start, t_arrive - dist / (SMOOTH_SPEED_CM_S[1] * k))
        return [Leg("fix", -10.0, t_start, a), Leg("lin", t_start, t_arrive, a, b)]
    span = t_arrive - t_start
    pause = rng.uniform(*SCAN_PAUSE_S)
    best = None
    for n in range(1, max(1, int(dist / k // 2.0)) + 1):
        sac = n * saccade_duration(a, a + (b - a) / n, sc)
        miss = abs(sac + n * pause - span)
        if best is None or miss < best[1]:
            best = (n, miss, sac)
    n, _, sac = best
    pts = scan_points(rng, a, b, sc, n)
    jit = rng.uniform(0.7, 1.3, n)
    pauses = np.clip(jit / jit.sum() * (span - sac), *G4_PAUSE_S)
    legs, t_end = scan_legs(pts, 0.0, pauses[:-1], sc)
    legs.append(Leg("fix", t_end, t_end + pauses[-1], b))
    _shift(legs, t_arrive - (t_end + pauses[-1]))
    return [Leg("fix", -10.0, legs[0].t0, a), *legs]


def arrive_legs(rng: np.random.Generator, a: np.ndarray, goal: np.ndarray, t0: float, gain: tuple[float, float],
                corrective: bool, sc: PlaneScale) -> tuple[list[Leg], np.ndarray]:
    """A primary saccade from a towards goal starting at t0 (gain N(mean, sd), scatter 4 % of the
    amplitude), plus a corrective saccade after 100-200 ms when the landing error exceeds 1 deg.
    Returns legs (the last one a fixation to +10 s) and the final landing point."""
    amp = goal - a
    land = a + amp * rng.normal(*gain) + rng.normal(0.0, 0.04 * np.linalg.norm(amp), 2)
    d = saccade_duration(a, land, sc)
    legs = [Leg("sac", t0, t0 + d, a, land)]
    t = t0 + d
    if corrective and np.linalg.norm(land - goal) > np.deg2rad(1.0) * sc.per_rad:
        lat = rng.uniform(0.10, 0.20)
        legs.append(Leg("fix", t, t + lat, land))
        t += lat
        fin = goal + rng.normal(0.0, 0.02 * np.linalg.norm(amp), 2)
        d2 = saccade_duration(land, fin, sc)
        legs.append(Leg("sac", t, t + d2, land, fin))
        t += d2
        land = fin
    legs.append(Leg("fix", t, 10.0, land))
    return legs, land


def sample(rng: np.random.Generator, legs: list[Leg], times: np.ndarray, sc: PlaneScale,
           tail: Drift | None) -> np.ndarray:
    """Noise-free eye position (plus fixational movements) at the sample ``times`` (s) -> (N, 2) plane units.

    A time no leg covers ([t0, t1) each) stays at the origin: give legs that cover the times.
    """
    out = np.zeros((times.size, 2))
    for leg in legs:
        sel = (times >= leg.t0) & (times < leg.t1)
        if not sel.any():
            continue
        t = times[sel]
        if leg.kind == "fix":
            out[sel] = leg.p0 + fixational_noise(rng, t, sc)
        else:
            out[sel] = position(leg, t)
    if tail is not None:
        after = times > tail.t0
        out[after] += (np.minimum(times[after], tail.t1) - tail.t0)[:, None] * tail.velocity
    return out


def position(leg: Leg, t: np.ndarray) -> np.ndarray:
    """Noise-free position (N, 2) on one leg at times ``t`` (s) inside it."""
    if leg.kind == "fix" or leg.p1 is None:
        return np.tile(leg.p0, (np.size(t), 1))
    s = (np.asarray(t, dtype=float) - leg.t0) / (leg.t1 - leg.t0)
    if leg.kind == "sac":
        s = 10 * s**3 - 15 * s**4 + 6 * s**5
    return leg.p0 + s[:, None] * (leg.p1 - leg.p0)


def position_at(legs: list[Leg], t: float, tail: Drift | None = None) -> np.ndarray:
    """Noise-free position (2,) of a path at time t (s): the leg covering t, else the nearest leg's end."""
    for leg in legs:
        if leg.t0 <= t < leg.t1:
            p = position(leg, np.array([t]))[0]
            break
    else:
        last = min(legs, key=lambda g: min(abs(t - g.t0), abs(t - g.t1)))
        p = last.p0 if t < last.t0 or last.p1 is None else last.p1
    if tail is not None and t > tail.t0:
        p = p + (min(t, tail.t1) - tail.t0) * tail.velocity
    return np.asarray(p, dtype=float)
