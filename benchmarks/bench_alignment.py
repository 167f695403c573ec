"""Benchmark of the multi-view alignment: correct alignment rate at 45/90/135/180 degrees, and its speed.

Run:  python benchmarks/bench_alignment.py [--trials 100] [--seed 0] [--json]
      [--angles 45,90,135,180] [--worlds-per-scenario K] [--cache DIR] [--log FILE]
      [--no-reference] [--threads N]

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
"One alignment" is the :func:`align` call against the robot frame prepared
when it arrived (:func:`prepare_robot_view`, once per layout, with the
windows and kd-trees of every twin category's detections, timed apart as
"robot frame"): what a running system pays between the end of a word and the
answer. The same process also runs, on every trial, the path this issue
started from (the reference): the one-shot ``align(human_rgb, robot_rgb,
...)`` with the parameters before issue 13 (:data:`REFERENCE_PARAMS`) and its
matcher (:class:`ReferenceSift`: kd-trees rebuilt at every match), robot-view
features included ("cold"), and the same with that frame's
:func:`robot_features` computed ahead ("warm"). Printed: median and 99th
percentile of each, the ratios of the medians and p99s (reference / prepared
view, same trials, same load), each path's rate per angle, how often the two
paths agree, and the load average (1, 5, 15 min) at the start and the end.
``--no-reference`` skips the reference (its rates are then not printed);
``--threads N`` sets ``cv2.setNumThreads(N)`` first (default: OpenCV's
own, one per core). The prepared-view figures are also given in units of
one ``pink.solve_ik`` call (``benchmarks/speed_unit.py``, timed at the start
and the end of the run), which travel across machines and loads. Renders are not timed (about 0.2 s per glasses RGB and
0.2 s per segmentation on this CPU); ``--cache DIR`` keeps them on disk for re-runs.

Output: the table on stdout, progress on stderr; ``--json`` prints one JSON
document ``{"45": rate, "90": rate, "135": rate, "180": rate, "timing_ms": {...},
"reference": {...}, "load": {...}, "details": {...}}``.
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
from speed_unit import MissingBenchExtra, measure_unit  # noqa: E402

from famhri_rt.alignment import (  # noqa: E402
    AlignmentParams,
    Candidate,
    Features,
    Matches,
    MatchPass,
    SiftBackend,
    Target,
    align,
    match_features,
    prepare_robot_view,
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
#: The parameters before issue 13 (no human window cap, exit at 30 local inliers): the reference path.
REFERENCE_PARAMS = AlignmentParams(
    passes=(MatchPass(robot_scale=0.5, human_scale=1.0, human_min_half=160.0, tilts=(1.0, 0.5, 0.3)),
            MatchPass(robot_scale=0.7, human_scale=1.0, human_min_half=250.0, tilts=(1.0, 0.5, 0.3), dense=True,
                      robot_grow=8.0, robot_min_half=300.0)),
    early_exit_local_inliers=30)


class ReferenceSift(SiftBackend):
    """SIFT as before issue 13: the robot set's kd-trees rebuilt at every match (keypoints carry the half-pixel fix)."""

    def match(self, human: Features, robot: Features) -> Matches:
        return match_features(human, robot, self.ratio, self.mutual)


REFERENCE_BACKEND = ReferenceSift()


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
    ms: float
    tilts: int
    matches_run: int
    ref_chosen: str | None
    ref_plane_ok: bool | None
    ref_cold_ms: float | None
    ref_warm_ms: float | None


@dataclass
class RunStats:
    """Counts across worlds: re-sampled glasses poses, per-frame preparation times (ms)."""

    resampled: int = 0
    frame_ms: list[float] = field(default_factory=list)
    ref_frame_ms: list[float] = field(default_factory=list)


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
              cache_dir: Path | None, reference: bool, stats: RunStats) -> list[Trial]:
    """All trials of one world; ``plan`` lists the angle of each trial."""
    world = build_world(scenario, seed)
    cache = RenderCache(world, scenario, seed, cache_dir)
    try:
        robot_rgb = cache.rgb("robot", "robot")
        robot_dets = detect(world, cache.segmentation("robot", "robot_seg"))
        t0 = time.perf_counter()
        groups = [[Candidate(d.id, d.box, d.mask) for d in robot_dets if d.category == c]
                  for c in sorted({c for cs in TWIN_CATEGORIES.values() for c in cs})]
        view = prepare_robot_view(robot_rgb, params, candidates=groups)
        stats.frame_ms.append((time.perf_counter() - t0) * 1e3)
        ref_feats = None
        if reference:
            t0 = time.perf_counter()
            ref_feats = robot_features(robot_rgb, REFERENCE_BACKEND, REFERENCE_PARAMS)
            stats.ref_frame_ms.append((time.perf_counter() - t0) * 1e3)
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
                res = align(human_rgb, view, target, cands)
                ms = (time.perf_counter() - t1) * 1e3
                ref_id = ref_ok = ref_cold = ref_warm = None
                if ref_feats is not None:
                    t2 = time.perf_counter()
                    ref = align(human_rgb, robot_rgb, target, cands, REFERENCE_PARAMS, REFERENCE_BACKEND)
                    t3 = time.perf_counter()
                    align(human_rgb, robot_rgb, target, cands, REFERENCE_PARAMS, REFERENCE_BACKEND, robot_feats=ref_feats)
                    t4 = time.perf_counter()
                    ref_id, ref_ok = ref.object_id, ref.plane_ok
                    ref_cold, ref_warm = (t3 - t2) * 1e3, (t4 - t3) * 1e3
                trial = Trial(scenario, seed, angle, head.yaw_deg, head, category, referred, res.object_id,
                              list(res.candidate_ids), list(res.votes), res.votes_choice, res.weak, res.plane_ok,
                              res.plane_reason, res.plane_inliers, res.plane_local_inliers, res.decided_by,
                              res.confidence, _footprint_error(world, referred, res.mapped_footprint), ms,
                              len(res.tilts_tried), len(res.views_tried), ref_id, ref_ok, ref_cold, ref_warm)
            trials.append(trial)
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
    ap.add_argument("--no-reference", action="store_true", help="skip the reference path (before issue 13)")
    ap.add_argument("--threads", type=int, default=None, help="cv2.setNumThreads(N) first (default: OpenCV's)")
    args = ap.parse_args(argv)
    angles = [int(a) for a in args.angles.split(",") if a.strip()]
    if args.trials < 1 or not angles:
        ap.error("--trials must be >= 1 and --angles non-empty")
    if args.threads is not None:
        if args.threads < 0:
            ap.error("--threads must be >= 0")
        cv2.setNumThreads(args.threads)
    load_start = os.getloadavg()
    units = []
    try:
        units.append(measure_unit(1000).median_ms)
    except MissingBenchExtra as exc:
        print(f"no pink.solve_ik unit: {exc}", file=sys.stderr)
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
        trials += run_world(scenario, seed, plans[(scenario, seed)], rng, params, args.cache, not args.no_reference,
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
    report["load"] = {"start": list(load_start), "end": list(os.getloadavg()), "cv2_threads": cv2.getNumThreads()}
    if units:
        units.append(measure_unit(1000).median_ms)
        unit = float(np.mean(units))
        timing: dict = report["timing_ms"]  # type: ignore[assignment]
        report["pink_unit"] = {"ms": unit, "start_ms": units[0], "end_ms": units[1],
                               "median_units": timing["median"] / unit, "p99_units": timing["p99"] / unit}
    if args.json:
        print(json.dumps(report))
    else:
        print_table(report, args.trials, len(worlds), args.seed)
    return 0


def _percentiles(values: list[float]) -> dict[str, float | None]:
    if not values:
        return {"median": None, "p99": None}
    return {"median": float(np.median(values)), "p99": float(np.percentile(values, 99))}


def _ratio(a: float | None, b: float | None) -> float | None:
    return a / b if a is not None and b else None


def summarise(trials: list[Trial], angles: list[int], stats: RunStats, wall: float) -> dict[str, object]:
    """The ``--json`` document: rate per angle, timing, the reference path, and the details of the table."""
    by_angle = {a: [t for t in trials if t.angle == a] for a in angles}
    ours = _percentiles([t.ms for t in trials])
    timing = {"median": ours["median"], "p99": ours["p99"],
              "robot_frame_median": _percentiles(stats.frame_ms)["median"],
              "tilts_mean": float(np.mean([t.tilts for t in trials])) if trials else None,
              "matches_mean": float(np.mean([t.matches_run for t in trials])) if trials else None}
    with_ref = [t for t in trials if t.ref_cold_ms is not None]
    reference: dict[str, object] = {}
    if with_ref:
        cold = _percentiles([t.ref_cold_ms for t in with_ref])  # type: ignore[misc]
        warm = _percentiles([t.ref_warm_ms for t in with_ref])  # type: ignore[misc]
        reference = {
            **{str(a): _rate(ts, lambda t: t.ref_chosen == t.referred) for a, ts in by_angle.items()},
            "plane_trusted": {str(a): _rate(ts, lambda t: bool(t.ref_plane_ok)) for a, ts in by_angle.items()},
            "cold_median": cold["median"], "cold_p99": cold["p99"],
            "warm_median": warm["median"], "warm_p99": warm["p99"],
            "robot_frame_median": _percentiles(stats.ref_frame_ms)["median"],
            "ratio_cold_median": _ratio(cold["median"], ours["median"]),
            "ratio_cold_p99": _ratio(cold["p99"], ours["p99"]),
            "ratio_warm_median": _ratio(warm["median"], ours["median"]),
            "ratio_warm_p99": _ratio(warm["p99"], ours["p99"]),
            "agreement": _rate(with_ref, lambda t: t.ref_chosen == t.chosen)}
    details: dict[str, object] = {}
    for a, ts in by_angle.items():
        wrong = [t for t in ts if t.chosen != t.referred]
        details[str(a)] = {
            "trials": len(ts), "paper": PAPER.get(a), "paper_qr": PAPER_QR.get(a),
            "votes_only": float(np.mean([_votes_credit(t) for t in ts])) if ts else None,
            "no_votes": _rate(ts, lambda t: sum(t.votes) == 0),
            "plane_trusted": _rate(ts, lambda t: t.plane_ok), "weak": _rate(ts, lambda t: t.weak),
            "wrong": len(wrong), "wrong_flagged_weak": sum(t.weak for t in wrong),
            "ms_median": _percentiles([t.ms for t in ts])["median"]}
    errors = [t.footprint_err_px for t in trials if t.footprint_err_px is not None]
    details["footprint_error_px"] = {**_percentiles(errors),
                                     "p90": float(np.percentile(errors, 90)) if errors else None}
    details["resampled_poses"] = stats.resampled
    details["wall_s"] = wall
    out: dict[str, object] = {str(a): _rate(ts, lambda t: t.chosen == t.referred) for a, ts in by_angle.items()}
    out["timing_ms"] = timing
    out["reference"] = reference
    out["details"] = details
    return out


def print_table(report: dict[str, object], trials: int, worlds: int, seed: int) -> None:
    """The human-readable table of :func:`summarise`'s report."""
    details: dict = report["details"]  # type: ignore[assignment]
    timing: dict = report["timing_ms"]  # type: ignore[assignment]
    ref: dict = report["reference"]  # type: ignore[assignment]
    load: dict = report.get("load", {})  # type: ignore[assignment]
    print(f"Multi-view alignment, {trials} trials per angle, {worlds} layouts (S1-S4), seed {seed}")
    print(f"{'angle':>5} {'trials':>6} {'ours':>6} {'ref':>6} {'paper':>6} {'QR':>6} {'votes':>6} {'novote':>6} "
          f"{'plane':>6} {'weak':>6} {'wrong':>6} {'ms':>6}")
    for key, d in details.items():
        if not key.isdigit():
            continue
        a = int(key)
        paper = f"{PAPER[a]:.2f}" if a in PAPER else "-"
        qr = f"{PAPER_QR[a]:.2f}" if a in PAPER_QR else "-"
        r = f"{ref[key]:.3f}" if key in ref else "-"
        print(f"{a:>5} {d['trials']:>6} {report[key]:>6.3f} {r:>6} {paper:>6} {qr:>6} {d['votes_only']:>6.3f} "
              f"{d['no_votes']:>6.3f} {d['plane_trusted']:>6.3f} {d['weak']:>6.3f} "
              f"{d['wrong']:>3}/{d['wrong_flagged_weak']:<2} {d['ms_median']:>6.0f}")
    print("ours: our combined decision, robot frame prepared ahead; ref: the same trials through the path before")
    print("issue 13 (one-shot call, REFERENCE_PARAMS); paper: the paper's SuperGlue box count; QR: its QR-marker")
    print("baseline; votes: the paper's rule (most box votes, ties at random) with our SIFT matches on the same trials;")
    print("novote: trials without a single box vote; plane: table homography trusted; weak: flagged too weak;")
    print("wrong: wrong answers / of them flagged weak; ms: median of one call.")
    fe = details["footprint_error_px"]
    if fe["median"] is not None:
        print(f"mapped footprint vs true contact centre (evaluation only, robot px): median {fe['median']:.1f}, "
              f"p90 {fe['p90']:.1f}, p99 {fe['p99']:.1f}")
    print(f"one alignment, robot frame prepared ahead: median {timing['median']:.1f} ms, p99 {timing['p99']:.1f} ms "
          f"({timing['tilts_mean']:.2f} human windows and {timing['matches_mean']:.2f} matches per call; "
          f"preparing a robot frame: median {timing['robot_frame_median']:.0f} ms, once per frame)")
    if ref:
        print(f"reference, one-shot (robot features included): median {ref['cold_median']:.1f} ms, p99 "
              f"{ref['cold_p99']:.1f} ms: {ref['ratio_cold_median']:.1f}x / {ref['ratio_cold_p99']:.1f}x ours")
        print(f"reference, robot_features ahead: median {ref['warm_median']:.1f} ms, p99 {ref['warm_p99']:.1f} ms: "
              f"{ref['ratio_warm_median']:.1f}x / {ref['ratio_warm_p99']:.1f}x ours; same answer as ours in "
              f"{ref['agreement']:.3f}")
    unit: dict | None = report.get("pink_unit")  # type: ignore[assignment]
    if unit:
        print(f"in pink.solve_ik units ({unit['ms']:.3f} ms, mean of the start and the end): median "
              f"{unit['median_units']:.0f}, p99 {unit['p99_units']:.0f}")
    if load:
        print(f"load average (1, 5, 15 min): start {', '.join(f'{x:.1f}' for x in load['start'])}; end "
              f"{', '.join(f'{x:.1f}' for x in load['end'])}; OpenCV threads {load['cv2_threads']}")
    print(f"re-sampled glasses poses (referred object not seen): {details['resampled_poses']}; "
          f"wall time {details['wall_s']:.0f} s")


if __name__ == "__main__":
    raise SystemExit(main())
