"""Benchmark of the multi-view alignment: correct alignment rate at 45/90/135/180 degrees, and its speed.

Run:  python benchmarks/bench_alignment.py [--trials 100] [--seed 0] [--json]
      [--angles 45,90,135,180] [--worlds-per-scenario K] [--cache DIR] [--log FILE]
      [--no-warm]

What it measures
----------------
A trial renders one layout of the simulator (:mod:`famhri_rt.sim`) from the
robot camera and from the glasses, picks the referred object, and asks
:func:`famhri_rt.alignment.align` which robot-view detection it is. Correct
when the chosen id is the referred object's id (the simulator knows the ids
in both views). Per angle it prints the correct rate beside the paper's
(SuperGlue box count: 0.99 0.93 0.92 0.96) and the paper's QR-marker baseline
(0.88 0.74 0.91 0.82), with the paper's own method (box votes alone,
:attr:`AlignmentResult.votes_choice`) measured on the same trials, how often the
table plane was trusted, and how often the answer was flagged weak.

Trials
------
* Layouts: scenarios S1-S4, ``--worlds-per-scenario`` seeds each (default
  ``ceil(trials / 20)``, 5 for 100 trials), seeds ``1000 * seed + k``; the
  trials of an angle are spread evenly over the worlds.
* Referred object: always one of a set of twins. S1: one of the nine pawns
  (all nine are candidates); S2-S4: a category drawn from cup, fruit, plate,
  then one of its two instances (both are candidates).
* Glasses pose (:class:`famhri_rt.sim.cameras.HeadPose`): yaw exactly +angle or
  -angle relative to the robot camera (sign at random; 180 has one), distance
  U(0.4, 1.0) m, eye height U(0.3, 0.7) m, pitch U(30, 60) deg down. When the
  referred object is not seen (fewer than ``MIN_VISIBLE_PX`` visible pixels, or
  its box touches the image border, e.g. behind the arm at 180 deg), the pose is
  re-sampled, up to ``MAX_POSE_TRIES`` times; then another referred object is
  drawn. The re-sampling count is printed.
* Inputs to the alignment, images only: the glasses RGB, the robot RGB, the
  referred object's ground-truth box and mask in the glasses view, the
  ground-truth detections (id, box, mask) of its category in the robot view
  (the paper uses detector output there; we use the simulator's segmentation).
  No pose reaches the alignment.

Timing
------
"One alignment" is the whole :func:`align` call, robot-view features included
(cold): median and 99th percentile over all trials. With ``--no-warm`` off
(default) each trial is also run with the robot frame's features computed
once per frame (:func:`robot_features`, what a running system does when the
robot image arrives) and that per-target time is printed too, with how often
both runs agree. Renders are not timed (about 0.2 s per glasses RGB and 0.2 s
per segmentation on this CPU); ``--cache DIR`` keeps them on disk for re-runs.

Output: the table on stdout, progress on stderr; ``--json`` prints one JSON
document ``{"45": rate, "90": rate, "135": rate, "180": rate, "timing_ms": {...},
"details": {...}}``.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import cv2  # noqa: E402
import numpy as np  # noqa: E402
from famhri_rt.sim.cameras import (  # noqa: E402
    GLASSES_DISTANCE,
    GLASSES_HEIGHT,
    GLASSES_PITCH,
    ROBOT_INTRINSICS,
    HeadPose,
    project,
)
from famhri_rt.sim.perception import Detection, detect  # noqa: E402
from famhri_rt.sim.render import Renderer, camera_pose, place_glasses  # noqa: E402
from famhri_rt.sim.table import TABLE_HEIGHT  # noqa: E402
from famhri_rt.sim.world import World, build_world  # noqa: E402

from famhri_rt.alignment import (  # noqa: E402
    AlignmentParams,
    Candidate,
    Target,
    align,
    robot_features,
)

ANGLES: tuple[int, ...] = (45, 90, 135, 180)
PAPER: dict[int, float] = {45: 0.99, 90: 0.93, 135: 0.92, 180: 0.96}
PAPER_QR: dict[int, float] = {45: 0.88, 90: 0.74, 135: 0.91, 180: 0.82}
SCENARIOS: tuple[str, ...] = ("S1", "S2", "S3", "S4")
TWIN_CATEGORIES: dict[str, tuple[str, ...]] = {"S1": ("pawn",), "S2": ("cup", "fruit", "plate"),
                                               "S3": ("cup", "fruit", "plate"), "S4": ("cup", "fruit", "plate")}
#: Fewest visible glasses-view pixels of the referred object for a pose to count.
MIN_VISIBLE_PX: int = 150
#: Head poses tried per referred object before another object is drawn.
MAX_POSE_TRIES: int = 30


@dataclass
class Trial:
    """One alignment trial and its outcome."""

    scenario: str
    seed: int
    angle: int
    yaw: float
    head: HeadPose
    category: str
    referred: str
    chosen: str | None
    candidates: list[str]
    votes: list[int]
    votes_choice: str | None
    weak: bool
    plane_ok: bool
    plane_reason: str
    plane_inliers: int
    plane_local_inliers: int
    decided_by: str
    confidence: float
    footprint_err_px: float | None
    cold_ms: float
    warm_ms: float | None
    warm_chosen: str | None


@dataclass
class RunStats:
    """Counts across worlds: re-sampled glasses poses, per-frame robot feature times (ms)."""

    resampled: int = 0
    frame_ms: list[float] = field(default_factory=list)


class RenderCache:
    """Renders of one world, optionally kept on disk (PNG for RGB, compressed npz for segmentation)."""

    def __init__(self, world: World, scenario: str, seed: int, directory: Path | None) -> None:
        self.world, self.key, self.dir = world, f"{scenario}_{seed}", directory
        self.renderer = Renderer(world)
        if directory is not None:
            directory.mkdir(parents=True, exist_ok=True)

    def _path(self, name: str, ext: str) -> Path | None:
        return None if self.dir is None else self.dir / f"{self.key}_{name}.{ext}"

    def rgb(self, camera: str, name: str) -> np.ndarray:
        p = self._path(name, "png")
        if p is not None and p.exists():
            return cv2.imread(str(p), cv2.IMREAD_COLOR)[..., ::-1].copy()
        img = self.renderer.rgb(camera)  # type: ignore[arg-type]
        if p is not None:
            cv2.imwrite(str(p), img[..., ::-1])
        return img

    def segmentation(self, camera: str, name: str) -> np.ndarray:
        p = self._path(name, "npz")
        if p is not None and p.exists():
            return np.load(p)["seg"]
        seg = self.renderer.segmentation(camera)  # type: ignore[arg-type]
        if p is not None:
            np.savez_compressed(p, seg=seg.astype(np.int16))
        return seg

    def close(self) -> None:
        self.renderer.close()


def _pose_name(head: HeadPose) -> str:
    text = f"{head.distance:.6f}_{head.height:.6f}_{head.pitch_deg:.6f}_{head.yaw_deg:.3f}"
    return "g" + hashlib.sha1(text.encode()).hexdigest()[:12]


def _visible(det: Detection | None, size: int) -> bool:
    if det is None or det.pixels < MIN_VISIBLE_PX:
        return False
    x0, y0, x1, y1 = det.box
    return x0 > 0 and y0 > 0 and x1 < size and y1 < size


def _footprint_error(world: World, object_id: str, mapped: tuple[float, float] | None) -> float | None:
    """Evaluation only: distance (robot px) of the mapped footprint from the object's true contact centre."""
    if mapped is None:
        return None
    pos, _ = world.object_pose(object_id)
    uv, _ = project(ROBOT_INTRINSICS, camera_pose(world, "robot"), np.array([[pos[0], pos[1], TABLE_HEIGHT]]))
    return float(np.hypot(uv[0, 0] - mapped[0], uv[0, 1] - mapped[1]))


def _sample_head(rng: np.random.Generator, angle: int) -> HeadPose:
    sign = 1.0 if angle % 180 == 0 or rng.random() < 0.5 else -1.0
    return HeadPose(distance=float(rng.uniform(*GLASSES_DISTANCE)), height=float(rng.uniform(*GLASSES_HEIGHT)),
                    pitch_deg=float(rng.uniform(*GLASSES_PITCH)), yaw_deg=sign * float(angle))


def run_world(scenario: str, seed: int, plan: list[int], rng: np.random.Generator, params: AlignmentParams,
              cache_dir: Path | None, warm: bool, stats: RunStats) -> list[Trial]:
    """All trials of one world; ``plan`` lists the angle of each trial."""
    world = build_world(scenario, seed)
    cache = RenderCache(world, scenario, seed, cache_dir)
    try:
        robot_rgb = cache.rgb("robot", "robot")
        robot_dets = detect(world, cache.segmentation("robot", "robot_seg"))
        t0 = time.perf_counter()
        frame_feats = robot_features(robot_rgb, params=params) if warm else None
        frame_ms = (time.perf_counter() - t0) * 1e3
        trials = []
        for angle in plan:
            trial = None
            while trial is None:
                category = str(rng.choice(TWIN_CATEGORIES[scenario]))
                ids = [p.id for p in world.layout.of(category)]
                referred = str(rng.choice(ids))
                for _ in range(MAX_POSE_TRIES):
                    head = _sample_head(rng, angle)
                    place_glasses(world, head)
                    name = _pose_name(head)
                    seg = cache.segmentation("glasses", name + "_seg")
                    det = next((d for d in detect(world, seg, category) if d.id == referred), None)
                    if _visible(det, seg.shape[1]):
                        break
                    stats.resampled += 1
                else:
                    continue
                assert det is not None
                human_rgb = cache.rgb("glasses", name)
                target = Target(det.box, det.mask)
                cands = [Candidate(d.id, d.box, d.mask) for d in robot_dets if d.category == category]
                t1 = time.perf_counter()
                res = align(human_rgb, robot_rgb, target, cands, params)
                cold = (time.perf_counter() - t1) * 1e3
                warm_ms = warm_id = None
                if frame_feats is not None:
                    t2 = time.perf_counter()
                    wres = align(human_rgb, robot_rgb, target, cands, params, robot_feats=frame_feats)
                    warm_ms, warm_id = (time.perf_counter() - t2) * 1e3, wres.object_id
                trial = Trial(scenario, seed, angle, head.yaw_deg, head, category, referred, res.object_id,
                              list(res.candidate_ids), list(res.votes), res.votes_choice, res.weak, res.plane_ok, res.plane_reason, res.plane_inliers,
                              res.plane_local_inliers, res.decided_by, res.confidence,
                              _footprint_error(world, referred, res.mapped_footprint), cold,
                              warm_ms, warm_id)
            trials.append(trial)
        if warm:
            stats.frame_ms.append(frame_ms)
        return trials
    finally:
        cache.close()


def _votes_credit(t: Trial) -> float:
    """The paper's rule on this trial: 1 if the referred object has the most votes alone, 1/k if k tie for the most."""
    top = max(t.votes) if t.votes else 0
    tied = [c for c, v in zip(t.candidates, t.votes) if v == top]
    return 1.0 / len(tied) if t.referred in tied else 0.0


def _rate(trials: list[Trial], pred) -> float:  # type: ignore[no-untyped-def]
    return sum(1 for t in trials if pred(t)) / len(trials) if trials else float("nan")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=100, help="trials per angle (default 100)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", action="store_true", help='print {"45": rate, ..., "timing_ms": {...}}')
    ap.add_argument("--angles", default=",".join(map(str, ANGLES)), help="comma-separated yaw angles (deg)")
    ap.add_argument("--worlds-per-scenario", type=int, default=0, help="layouts per scenario (default trials/20)")
    ap.add_argument("--cache", type=Path, default=None, help="directory keeping renders between runs")
    ap.add_argument("--log", type=Path, default=None, help="write one JSON line per trial")
    ap.add_argument("--no-warm", action="store_true", help="skip the run with precomputed robot-frame features")
    args = ap.parse_args(argv)
    angles = [int(a) for a in args.angles.split(",") if a.strip()]
    if args.trials < 1 or not angles:
        ap.error("--trials must be >= 1 and --angles non-empty")
    k = args.worlds_per_scenario or max(1, math.ceil(args.trials / 20))
    worlds = [(s, 1000 * args.seed + j) for j in range(k) for s in SCENARIOS]
    # spread each angle's trials evenly over the worlds
    plans: dict[tuple[str, int], list[int]] = {w: [] for w in worlds}
    for angle in angles:
        for i in range(args.trials):
            plans[worlds[i % len(worlds)]].append(angle)
    rng = np.random.default_rng(args.seed)
    params = AlignmentParams()
    trials: list[Trial] = []
    stats = RunStats()
    start = time.perf_counter()
    for n, (scenario, seed) in enumerate(worlds, start=1):
        trials += run_world(scenario, seed, plans[(scenario, seed)], rng, params, args.cache, not args.no_warm,
                            stats)
        done = len(trials)
        ok = sum(t.chosen == t.referred for t in trials)
        print(f"[{n}/{len(worlds)}] {scenario} seed {seed}: {done} trials, {ok / done:.3f} correct so far, "
              f"{time.perf_counter() - start:.0f} s", file=sys.stderr, flush=True)
    wall = time.perf_counter() - start
    if args.log is not None:
        with args.log.open("w") as fh:
            for t in trials:
                fh.write(json.dumps(dict(t.__dict__, head=t.head.__dict__)) + "\n")
    report = summarise(trials, angles, stats, wall)
    if args.json:
        print(json.dumps(report))
    else:
        print_table(report, args.trials, len(worlds), args.seed)
    return 0


def _percentiles(values: list[float]) -> dict[str, float | None]:
    if not values:
        return {"median": None, "p99": None}
    return {"median": float(np.median(values)), "p99": float(np.percentile(values, 99))}


def summarise(trials: list[Trial], angles: list[int], stats: RunStats, wall: float) -> dict[str, object]:
    """The ``--json`` document: rate per angle, timing, and the details of the table."""
    by_angle = {a: [t for t in trials if t.angle == a] for a in angles}
    cold = _percentiles([t.cold_ms for t in trials])
    warm = _percentiles([t.warm_ms for t in trials if t.warm_ms is not None])
    timing = {"median": cold["median"], "p99": cold["p99"], "warm_median": warm["median"], "warm_p99": warm["p99"],
              "robot_frame_features_median": _percentiles(stats.frame_ms)["median"]}
    details: dict[str, object] = {}
    for a, ts in by_angle.items():
        wrong = [t for t in ts if t.chosen != t.referred]
        details[str(a)] = {
            "trials": len(ts), "paper": PAPER.get(a), "paper_qr": PAPER_QR.get(a),
            "votes_only": float(np.mean([_votes_credit(t) for t in ts])) if ts else None,
            "no_votes": _rate(ts, lambda t: sum(t.votes) == 0),
            "plane_trusted": _rate(ts, lambda t: t.plane_ok), "weak": _rate(ts, lambda t: t.weak),
            "wrong": len(wrong), "wrong_flagged_weak": sum(t.weak for t in wrong)}
    errors = [t.footprint_err_px for t in trials if t.footprint_err_px is not None]
    details["footprint_error_px"] = {**_percentiles(errors),
                                     "p90": float(np.percentile(errors, 90)) if errors else None}
    details["resampled_poses"] = stats.resampled
    details["warm_agreement"] = _rate([t for t in trials if t.warm_chosen is not None],
                                      lambda t: t.warm_chosen == t.chosen)
    details["wall_s"] = wall
    out: dict[str, object] = {str(a): _rate(ts, lambda t: t.chosen == t.referred) for a, ts in by_angle.items()}
    out["timing_ms"] = timing
    out["details"] = details
    return out


def print_table(report: dict[str, object], trials: int, worlds: int, seed: int) -> None:
    """The human-readable table of :func:`summarise`'s report."""
    details: dict = report["details"]  # type: ignore[assignment]
    timing: dict = report["timing_ms"]  # type: ignore[assignment]
    print(f"Multi-view alignment, {trials} trials per angle, {worlds} layouts (S1-S4), seed {seed}")
    print(f"{'angle':>5} {'trials':>6} {'ours':>6} {'paper':>6} {'QR':>6} {'votes':>6} {'novote':>6} "
          f"{'plane':>6} {'weak':>6} {'wrong':>6}")
    for key, d in details.items():
        if not key.isdigit():
            continue
        a = int(key)
        paper = f"{PAPER[a]:.2f}" if a in PAPER else "-"
        qr = f"{PAPER_QR[a]:.2f}" if a in PAPER_QR else "-"
        print(f"{a:>5} {d['trials']:>6} {report[key]:>6.3f} {paper:>6} {qr:>6} {d['votes_only']:>6.3f} "
              f"{d['no_votes']:>6.3f} {d['plane_trusted']:>6.3f} {d['weak']:>6.3f} "
              f"{d['wrong']:>3}/{d['wrong_flagged_weak']:<2}")
    print("ours: our combined decision; paper: the paper's SuperGlue box count; QR: the paper's QR-marker baseline;")
    print("votes: the paper's rule (most box votes, ties at random) with our SIFT matches on the same trials;")
    print("novote: trials without a single box vote; plane: table homography trusted; weak: flagged too weak;")
    print("wrong: wrong answers / of them flagged weak.")
    fe = details["footprint_error_px"]
    if fe["median"] is not None:
        print(f"mapped footprint vs true contact centre (evaluation only, robot px): median {fe['median']:.1f}, "
              f"p90 {fe['p90']:.1f}, p99 {fe['p99']:.1f}")
    print(f"one alignment (cold, robot features included): median {timing['median']:.0f} ms, "
          f"p99 {timing['p99']:.0f} ms")
    if timing["warm_median"] is not None:
        print(f"one alignment with the robot frame's features precomputed: median {timing['warm_median']:.0f} ms, "
              f"p99 {timing['warm_p99']:.0f} ms (features once per frame, both passes: median "
              f"{timing['robot_frame_features_median']:.0f} ms; same answer as cold in {details['warm_agreement']:.3f})")
    print(f"re-sampled glasses poses (referred object not seen): {details['resampled_poses']}; "
          f"wall time {details['wall_s']:.0f} s")


if __name__ == "__main__":
    raise SystemExit(main())
