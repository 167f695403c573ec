"""Benchmark of the gaze trajectory filter: the paper's ablation table (6 methods x 8 cells).

Run:  python benchmarks/bench_gaze_filter.py [--trials 500] [--seed 0] [--json]
      [--noise paper|jitter|ring] [--sweep mixed|saccadic|smooth] [--scene all|S1|S234]
      [--segment-choice longest|latest] [--no-speed]

What it measures
----------------
For every method (uniform, linear, optics, last, no_optics, full) and every
cell (short windows N <= 3 and long windows N > 3, gaze patterns G1..G4) the
"correct referred probability" = trials whose chosen candidate is the target /
trials. A trial with no answer (only ``optics`` can give none) counts as not
correct; a cell where a method answers fewer than half of the trials is shown
as "-" (``null`` in ``--json``), the paper's notation for "OPTICS clustering over
short intervals does not work". The answer rate of ``optics`` is printed too.
It also prints the median time of filter + decision
(:func:`famhri_rt.fusion.conflict.resolve`, method ``full``) for N = 1..30 (on
stderr with ``--json``, so stdout stays one JSON document).

The gaze generator
------------------
The gaze model (patterns, eye movements, tracker error; the constants named below) is the
library's, shared with the synthetic user of the simulation: ``famhri_rt.sim.user.gaze_patterns``,
``.saccades`` and ``.gaze_noise``. This file keeps the scenes, the camera, the word windows and the
cells, and runs the model on the fisheye image (plane units px, ``PlaneScale(per_cm=f/d, per_rad=f)``).
Scene (table frame, cm; x right, y away from the user, z up):
* S1: nine pawns (base 3 cm, height 5 cm) on a 3 x 3 grid, 15 cm apart; all nine
  are candidates ("pick the pawn ...").
* S2-S4: two cups (6 cm across, 9 cm tall), two fruits (5.5 cm), two plates
  (21 cm, 2 cm tall) at random non-overlapping places (>= 3 cm apart) in a
  90 x 50 cm area; the target category is drawn at random and its two
  instances are the candidates; the other four objects are distractors gaze may
  visit.
Glasses camera: the Aria RGB camera, 1408 x 1408 px over ~110 degrees, taken as
an equidistant fisheye with f = 704 px / (55 deg in rad) = 733 px/rad (near the
axis a pinhole of that f), at 50-100 cm from the layout centre, looking down at
35-65 degrees with a few degrees of aim and roll error. The image scale at
distance d is f / d px/cm (14.7 px/cm at 0.5 m, 7.3 px/cm at 1 m); the filter is
given ``px_per_cm = f / d`` with d the distance to the layout centre, what a
caller knows from the gaze depth. Boxes and masks are the projections of the
objects' cylinders (spheres for fruit); the object centre is the box centre.
Gaze, in continuous time, sampled at the Aria eye-tracking rates 10, 30, 90 Hz
with a random phase, inside word windows of 0.2-0.6 s (``WORD_S``):
* the point looked at: on an object, its middle (cylinder axis at mid height,
  plate top) plus a uniform offset within 30 % of its radius (35 % for plates),
  +-25 % of its height; on the table, a table point;
* error, ``--noise paper`` (default): per-trial calibration bias of magnitude
  |N(1.45, 0.40)| cm, random direction, plus per-sample tracker noise 0.35 cm per
  axis and fixational drift and microsaccades (drift: diffusion 0.01 cm^2/s;
  microsaccades: 1.5 per s, amplitude lognormal, median 0.3 deg, sigma_log 0.5);
  the bias distribution was solved so that the distance of fixation samples from
  the point looked at has the paper's mean 1.58 cm and sd 0.62 cm (each run
  prints what it measured). Two harsher error models, for robustness:
  ``--noise jitter``, all of it white per-sample noise (sigma 1.26 cm per axis,
  Rayleigh mean 1.58 cm, sd 0.83 cm), and ``--noise ring``, per-sample error of
  magnitude N(1.58, 0.62) cm in a random direction (no bias).
* saccades: main sequence duration 21 ms + 2.2 ms/deg, minimum-jerk profile; a
  primary saccade onto a target to fixate (G2) undershoots (gain N(0.93, 0.05),
  scatter 4 % of the amplitude) and a corrective saccade follows after 100-200 ms
  when the error exceeds 1 deg;
* sweeps (the paper's "saccade behavior"), one of two kinds per trial with
  ``--sweep mixed`` (default), or all of one kind:
  ``saccadic``, a scan: steps of U(5, 15) cm (``SCAN_STEP_CM``) to table points
  along the path (lateral scatter sd 2 cm, ``SCAN_LATERAL_CM``) with brief pauses
  of U(60, 150) ms between them (``SCAN_PAUSE_S``; at the paper's 10 Hz a pause
  holds one or two samples, never the three of a fixation);
  ``smooth``, a glide at constant speed (a head-driven gaze shift), U(40, 120)
  cm/s on the table (``SMOOTH_SPEED_CM_S``) when the sweep keeps its own pace;
* the far end of a sweep (where G2 comes from, where G3 goes): half of the
  time a look-alike (another candidate of the target's category: the other cup,
  another pawn), a quarter of the time another object (in S1, another pawn), a
  quarter a table point 20-45 cm from the target (``FAR_ALIKE``, ``FAR_OBJECT``,
  ``FAR_TABLE_CM``); objects closer than 15 cm to the target are not far ends
  (``FAR_OBJECT_MIN_CM``; S1's neighbours, 15 cm, are). Why so many look-alikes:
  the paper's scenes are built on look-alikes, and its baselines need them: last
  gaze at 0.35 on long G3 means the gaze, leaving the target, ended nearer another
  candidate in two windows of three (G4 goes over a look-alike every time, below).
Patterns (window [0, T); the switch times are fractions of T):
* G1 fixed on the target through the window;
* G2 "sweep, then fixed gaze at the target": a sweep from the far end, at its
  own pace (scan pauses U(60, 150) ms, or a glide at U(40, 120) cm/s), whose
  primary saccade lands at U(0.25, 0.6) T (``G2_ARRIVAL``), then the fixation
  (with the corrective saccade);
* G3 "fixed gaze at the target, then sweep": fixating from before the window
  until U(0.4, 0.75) T (``G3_DEPARTURE``), then a sweep at its own pace towards
  the far end, resting there if it gets there;
* G4 "sweep until near the target; due to inertia, the later gaze point may
  drift away from the target (gaze noise)", read with the paper's G4 numbers:
  uniform weight 0.21 short / 0.13 long and OPTICS alone 0.03 long say that in
  most windows the bulk of the samples lay nearer another candidate than the
  target, and no fixation formed ("if no valid MEC can be formed (G4)"); the
  recency rules winning (linear 0.95 / 0.84, full 0.98 / 0.93) say the gaze
  reached the target only late; and the paper's own weights at N = 3 (0.24, 0.32,
  0.44) right where uniform is wrong in at least 77 % of short windows say the
  middle sample sat off the look-alike but still nearer it: with the first sample
  on the look-alike and the last on the target, that happens only when the middle
  one has gone 19-50 % of the way (at N = 2 the paper's alpha = 0 is uniform
  weight, so nearly all of those windows had three samples). So the window opens
  while the gaze is still searching among the look-alikes. The gaze leaves its start at
  U(0, 0.1) T (``G4_START``: the window opens as the sweep starts) and sweeps onto
  a look-alike (another candidate of the target's category, at least 15 cm from
  the target when there is one: the other cup, another pawn) from beyond it: from
  a table point within 45 degrees (``G4_BEYOND_DEG``) of the direction target ->
  look-alike, v times the sweep's duration away (v ~ U(40, 120) cm/s, the glide
  speeds; at least 10 cm, ``G4_COME_MIN_CM``; within the table), so every point it
  passes is nearer the look-alike than the target. Then one more search step off
  the look-alike towards the target, U(5, 15) cm (a scan step) but at most 0.4 of
  the way (``G4_STEP_MAX_SHARE``), leaving the look-alike at U(0.2, 0.45) T
  (``G4_LEAVE``). A scan pauses on the look-alike and after the step; its steps
  (>= 2 cm each) and pauses are fitted to the time, the pauses within 40-150 ms
  (``G4_PAUSE_S``: a pause holds one or two samples at 10 Hz, never the three of
  a fixation); a glide takes the speed that fills its time, at most 120 cm/s. Last,
  the target, now found, is reached with one saccade (for both kinds of sweep)
  landing at U(0.65, 0.95) T (``G4_ARRIVAL``), overshooting along its direction by
  U(-0.5, 2.5) cm (``G4_OVERSHOOT_CM``) with scatter sd 0.5 cm
  (``G4_LANDING_SD_CM``), no corrective saccade, and the gaze keeps drifting on in
  that direction at U(0, 15) cm/s (``G4_DRIFT_CM_S``): the last samples are off
  the target by gaze-noise amounts. The model is built back from the arrival;
  when a short word leaves too little time for the search at these speeds, its
  earlier parts start before the window (the window then opens on the look-alike
  or on the step). The physics: a search lingers near the look-alikes with small
  steps and brief pauses, and the saccade to a target found in the periphery is
  the large, late one.
Cells: short = 10 Hz with N <= 3 (N = 2 or 3 for 0.2-0.4 s words); long = N > 3
at 10, 30 or 90 Hz (one third each). The four scenarios S1, S2, S3, S4 in turn (S2-S4 share
the cup/fruit/plate layout), so a quarter of the trials are S1. Sample times are redrawn until
the pattern shows in the samples: for G2-G4 at least one sample on each side of the switch (the
arrival at, or the departure from, the target). Seeded: the same seed gives the same table.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass

import cv2
import numpy as np

from famhri_rt.fusion import Candidate, FusionParams, method_names, resolve, run_method
from famhri_rt.sim.user.gaze_noise import NOISE_MODELS, NoiseModel, PlaneScale, tracker_error
from famhri_rt.sim.user.gaze_patterns import PATTERNS, SearchPath, TableObject, far_point, look_point, plan, \
    search_path
from famhri_rt.sim.user.saccades import sample

RATES = (10.0, 30.0, 90.0)
F_PX_PER_RAD = 704.0 / np.deg2rad(55.0)
CENTRE_PX = 703.5
#: Paper, ablation table: method -> (short G1..G4, long G1..G4); None = "-".
PAPER = {
    "uniform": ([0.89, 0.73, 0.72, 0.21], [0.98, 0.94, 0.92, 0.13]),
    "linear": ([0.92, 0.94, 0.88, 0.95], [0.98, 0.95, 0.77, 0.84]),
    "optics": ([0.96, None, None, None], [0.98, 0.97, 0.95, 0.03]),
    "last": ([0.93, 0.92, 0.58, 0.89], [0.94, 0.93, 0.35, 0.72]),
    "no_optics": ([0.96, 0.94, 0.91, 0.98], [0.98, 0.97, 0.79, 0.93]),
    "full": ([0.96, 0.94, 0.91, 0.98], [0.98, 0.97, 0.95, 0.93]),
}
#: Error models by name (``--noise``): :data:`famhri_rt.sim.user.gaze_noise.NOISE_MODELS`.
NOISE = NOISE_MODELS
#: Word windows (s).
WORD_S = (0.2, 0.6)


# --------------------------------------------------------------------------- scene
Obj = TableObject


def layout_s1() -> list[Obj]:
    """Nine pawns on a 3 x 3 grid, 15 cm apart."""
    return [Obj("pawn", np.array([15.0 * i, 15.0 * j]), 1.5, 5.0) for j in (-1, 0, 1) for i in (-1, 0, 1)]


def layout_s234(rng: np.random.Generator) -> list[Obj]:
    """Two cups, two fruits, two plates at random non-overlapping places in 90 x 50 cm."""
    kinds = [("cup", 3.0, 9.0, False)] * 2 + [("fruit", 2.75, 5.5, True)] * 2 + [("plate", 10.5, 2.0, False)] * 2
    while True:
        objs: list[Obj] = []
        for cat, r, h, sph in kinds:
            for _ in range(200):
                xy = rng.uniform([-45 + r, -25 + r], [45 - r, 25 - r])
                if all(np.linalg.norm(xy - o.xy) >= r + o.radius + 3.0 for o in objs):
                    objs.append(Obj(cat, xy, r, h, sph))
                    break
        if len(objs) == len(kinds):
            return objs


@dataclass
class Camera:
    """Equidistant fisheye at ``eye`` (cm) with rotation ``R`` (world -> camera, OpenCV axes)."""

    eye: np.ndarray
    R: np.ndarray

    def project(self, pts: np.ndarray) -> np.ndarray:
        """(K, 3) world cm -> (K, 2) px."""
        pc = (np.atleast_2d(pts) - self.eye) @ self.R.T
        rho = np.hypot(pc[:, 0], pc[:, 1])
        theta = np.arctan2(rho, pc[:, 2])
        s = np.where(rho > 1e-12, F_PX_PER_RAD * theta / np.maximum(rho, 1e-12), F_PX_PER_RAD / pc[:, 2])
        return np.stack([CENTRE_PX + s * pc[:, 0], CENTRE_PX + s * pc[:, 1]], axis=1)

    def scale(self, p: np.ndarray) -> float:
        """Image scale (px/cm) for displacements across the line of sight at world point p."""
        return F_PX_PER_RAD / float(np.linalg.norm(p - self.eye))


def random_camera(rng: np.random.Generator, centre: np.ndarray) -> tuple[Camera, float]:
    """Viewer 50-100 cm from ``centre``, looking down 35-65 deg; returns the camera and that distance."""
    d = rng.uniform(50.0, 100.0)
    dep = np.deg2rad(rng.uniform(35.0, 65.0))
    az = np.deg2rad(rng.uniform(-15.0, 15.0))
    eye = centre + d * np.array([np.sin(az) * np.cos(dep), -np.cos(az) * np.cos(dep), np.sin(dep)])
    aim = centre + rng.normal(0.0, 0.05 * d, 3) * np.array([1.0, 1.0, 0.0])
    z = aim - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    roll = np.deg2rad(rng.uniform(-5.0, 5.0))
    x, y = np.cos(roll) * x + np.sin(roll) * y, -np.sin(roll) * x + np.cos(roll) * y
    return Camera(eye, np.stack([x, y, z])), d


def silhouette(obj: Obj, cam: Camera) -> np.ndarray:
    """Projected outline points of an object (cylinder or sphere), (K, 2) px."""
    a = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    if obj.sphere:
        lat = np.linspace(-np.pi / 2, np.pi / 2, 9)
        pts = [
            [obj.xy[0] + obj.radius * np.cos(t) * np.cos(b), obj.xy[1] + obj.radius * np.cos(t) * np.sin(b),
             obj.radius + obj.radius * np.sin(t)]
            for t in lat for b in a
        ]
    else:
        pts = [[obj.xy[0] + obj.radius * np.cos(b), obj.xy[1] + obj.radius * np.sin(b), z]
               for z in (0.0, obj.height) for b in a]
    return cam.project(np.array(pts))


def to_candidate(i: int, obj: Obj, cam: Camera) -> Candidate:
    """Box and convex-hull mask of the projected object."""
    uv = silhouette(obj, cam)
    hull = cv2.convexHull(uv.astype(np.float32)).reshape(-1, 2).astype(float)
    box = (float(uv[:, 0].min()), float(uv[:, 1].min()), float(uv[:, 0].max()), float(uv[:, 1].max()))
    return Candidate(id=f"{obj.category}_{i}", box=box, mask=hull)


# --------------------------------------------------------------------------- gaze process
# The gaze model (patterns, eye movements, tracker error) is the library's, shared with the synthetic
# user: famhri_rt.sim.user.gaze_patterns / .saccades / .gaze_noise. Here it runs on the fisheye image:
# plane units are px, PlaneScale(per_cm=f/d at the point looked at, per_rad=f).


@dataclass
class Trial:
    """One word window: gaze (N, 2) px, candidates, target index, scale, and the point looked at."""

    gaze: np.ndarray
    candidates: list[Candidate]
    target: int
    px_per_cm: float
    rate: float
    look_px: np.ndarray
    k: float


def make_trial(rng: np.random.Generator, scene: str, pattern: str, short: bool, noise: NoiseModel,
               sweep: str) -> Trial:
    """Draw one trial of a cell (scene "S1" or "S234"; sweep "saccadic", "smooth" or "mixed")."""
    smooth = sweep == "smooth" or (sweep == "mixed" and rng.uniform() < 0.5)
    objs = layout_s1() if scene == "S1" else layout_s234(rng)
    centre = np.mean([o.xy for o in objs], axis=0)
    cam, dist = random_camera(rng, np.array([centre[0], centre[1], 0.0]))
    target_obj = int(rng.integers(len(objs)))
    cat = objs[target_obj].category
    cand_objs = [i for i, o in enumerate(objs) if o.category == cat]
    look = look_point(objs[target_obj], rng)
    k = cam.scale(look)
    sc = PlaneScale(per_cm=k, per_rad=F_PX_PER_RAD)
    tgt = cam.project(look)[0]
    if pattern == "G4":
        far: np.ndarray | SearchPath = search_path(rng, objs, target_obj, cand_objs, cam)
    else:
        far = far_point(rng, objs, target_obj, cand_objs, cam)
    while True:  # redraw until the pattern shows in the samples (see the module docstring)
        rate = 10.0 if short else RATES[rng.integers(3)]
        T = rng.uniform(*WORD_S)
        times = rng.uniform(0, 1 / rate) + np.arange(0, int(T * rate) + 2) / rate
        times = times[times < T]
        if (times.size <= 3) != short or times.size < 1:
            continue
        legs, tail, t_switch = plan(rng, pattern, T, tgt, far, sc, smooth)
        if t_switch is None or (times.min() < t_switch <= times.max()):
            break
    eye = sample(rng, legs, times, sc, tail)
    gaze = tracker_error(rng, eye, k, noise)
    cands = [to_candidate(i, objs[i], cam) for i in cand_objs]
    return Trial(gaze, cands, cand_objs.index(target_obj), F_PX_PER_RAD / dist, rate, tgt, k)


# --------------------------------------------------------------------------- evaluation
def run_cells(trials: int, seed: int, noise: NoiseModel, sweep: str, params: FusionParams,
              scenes: tuple[str, ...]) -> tuple[dict, dict, list[float]]:
    """Correct rates and answer rates per method and cell; also fixation errors (cm) of G1 samples."""
    methods = method_names()
    correct = {m: {w: [0] * 4 for w in ("short", "long")} for m in methods}
    answered = {m: {w: [0] * 4 for w in ("short", "long")} for m in methods}
    errors: list[float] = []
    for wi, window in enumerate(("short", "long")):
        for pi, pattern in enumerate(PATTERNS):
            rng = np.random.default_rng([seed, wi, pi])
            for t in range(trials):
                tr = make_trial(rng, scenes[t % len(scenes)], pattern, window == "short", noise, sweep)
                if pattern == "G1":
                    errors.extend((np.linalg.norm(tr.gaze - tr.look_px, axis=1) / tr.k).tolist())
                p = params.with_scale(tr.px_per_cm)
                for m in methods:
                    res = run_method(m, tr.gaze, tr.candidates, p)
                    answered[m][window][pi] += res.index is not None
                    correct[m][window][pi] += res.index == tr.target
    rates = {m: {w: [c / trials if answered[m][w][i] >= trials / 2 else None for i, c in enumerate(v)]
                 for w, v in cw.items()} for m, cw in correct.items()}
    cover = {m: {w: [a / trials for a in v] for w, v in aw.items()} for m, aw in answered.items()}
    return rates, cover, errors


def speed(seed: int, params: FusionParams, repeats: int = 200) -> dict[int, float]:
    """Median time (ms) of filter + decision (:func:`resolve`, method full) for N = 1..30."""
    rng = np.random.default_rng(seed)
    out = {}
    for n in (1, 2, 3, 5, 10, 20, 30):
        cases = []
        for _ in range(20):
            tr = make_trial(rng, "S1", PATTERNS[rng.integers(4)], False, NOISE["paper"], "mixed")
            g = np.resize(tr.gaze, (n, 2)) + rng.normal(0, 1.0, (n, 2))
            cases.append((g, tr.candidates, params.with_scale(tr.px_per_cm)))
        times = []
        for r in range(repeats):
            g, c, p = cases[r % len(cases)]
            t0 = time.perf_counter()
            resolve(g, c, "full", p)
            times.append(time.perf_counter() - t0)
        out[n] = 1e3 * float(np.median(times))
    return out


def fmt(v: float | None) -> str:
    return "   - " if v is None else f"{v:5.2f}"


def print_table(rates: dict, cover: dict) -> None:
    """Paper-style table, ours beside the paper's."""
    head = "method     | short G1 G2 G3 G4          | long G1 G2 G3 G4"
    print(head)
    print("-" * len(head))
    for m in method_names():
        for label, src in (("ours", rates[m]), ("paper", dict(zip(("short", "long"), PAPER[m])))):
            row = " ".join(fmt(v) for v in src["short"]) + " | " + " ".join(fmt(v) for v in src["long"])
            print(f"{m if label == 'ours' else '':10s} {label:5s} {row}")
    print("answer rate of optics: short", " ".join(f"{v:.2f}" for v in cover["optics"]["short"]),
          "| long", " ".join(f"{v:.2f}" for v in cover["optics"]["long"]))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=500, help="trials per cell (default 500)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", action="store_true", help='print {"method": {"short": [...], "long": [...]}}')
    ap.add_argument("--noise", choices=sorted(NOISE), default="paper")
    ap.add_argument("--sweep", choices=("mixed", "saccadic", "smooth"), default="mixed")
    ap.add_argument("--scene", choices=("all", "S1", "S234"), default="all",
                    help="all: the paper's four scenarios in turn (S1, then S2-S4 with the cup/fruit/plate layout)")
    ap.add_argument("--segment-choice", choices=("longest", "latest"), default="longest")
    ap.add_argument("--no-speed", action="store_true", help="skip the timing run")
    args = ap.parse_args(argv)
    params = FusionParams(segment_choice=args.segment_choice)
    scenes = ("S1", "S234", "S234", "S234") if args.scene == "all" else (args.scene,)
    rates, cover, errors = run_cells(args.trials, args.seed, NOISE[args.noise], args.sweep, params,
                                     scenes)
    if args.json:
        print(json.dumps(rates))
        if not args.no_speed:
            sp = speed(args.seed, params)
            print("median filter+decision time (full): " + ", ".join(f"N={n}: {t:.3f} ms" for n, t in sp.items()),
                  file=sys.stderr)
        return 0
    print(f"gaze filter ablation: {args.trials} trials per cell, seed {args.seed}, noise {args.noise}, "
          f"sweep {args.sweep}, scenes {'S1-S4' if args.scene == 'all' else args.scene}")
    e = np.asarray(errors)
    print(f"fixation sample error (G1): mean {e.mean():.2f} cm, sd {e.std():.2f} cm (paper 1.58 +- 0.62)")
    print_table(rates, cover)
    if not args.no_speed:
        sp = speed(args.seed, params)
        print("median filter+decision time (full): " + ", ".join(f"N={n}: {t:.3f} ms" for n, t in sp.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
