"""Benchmark of the table-point mapping: pixel error, cost and trust share of :func:`map_table_point`.

Run:  python benchmarks/bench_table_point.py [--trials 25] [--seed 0] [--json] [--angles 45,90,135,180]

What it measures
----------------
A trial renders one layout of the simulator (S1-S4 in turn, seeds
``1000 * seed + k``) from the robot camera and from the glasses, draws a free
table point (uniform on the table top, 3 cm in from its edges; free when a
25 x 25 px square around it sees only the table in both views), projects it
into both cameras (:func:`famhri_rt.sim.cameras.project`, evaluation only) and
asks :func:`famhri_rt.alignment.map_table_point` where the human-view pixel
lands in the robot image. Glasses pose: yaw exactly +-angle from the robot
camera (sign at random), distance U(0.4, 1.0) m, eye height U(0.3, 0.7) m,
pitch U(30, 60) deg; a pose where no free point is found in 200 draws is re-sampled.

Printed per angle: trials, share trusted (not weak), pixel error (robot px;
median and p99 over trusted trials, and over all trials that returned a
point), the error on the table (mm: the mapped pixel's robot-camera ray cut
with the table plane, against the true point), how many trusted answers were
off by more than 10 px (trusted but wrong), and the cost of one call, cold
(robot features included) and warm (the robot frame prepared once per world
with :func:`prepare_robot_view`), with the load average (1, 5, 15 min) at the
start and the end. Renders are not timed. ``--json`` prints one JSON document
with the same figures.

Measured (this machine, 2 cores shared with other jobs, ``--trials 25``, seed 0,
20 layouts): trusted 1.00 / 0.96 / 0.96 / 0.64 of the trials at 45 / 90 /
135 / 180 deg (0.89 in all); no trusted answer off by more than 10 px; the
weak ones had 7-8 plane inliers or an extrapolated point (at 180 deg the arm
and the grazing view leave little table around the point). Error of the
trusted answers, before and after SIFT keypoints got their half-pixel offset
(:data:`famhri_rt.alignment.features.SIFT_OFFSET`; both runs the same code
otherwise): median 1.04 -> 0.22 robot px, p99 2.73 -> 1.87 px; on the table
1.5 -> 0.3 mm, p99 3.4 -> 2.4 mm. Per angle, medians 0.70 / 0.95 / 1.28 /
1.28 -> 0.20 / 0.18 / 0.31 / 0.29 px. The costs of those runs (load average
13-16, so 5-10x the unloaded figures) say nothing; the alignment's speed is
measured in ``bench_alignment.py``.

With the robot frame's simulated views (issue 13, session 8; the same 100
trials, the code before and after run one after the other, load average
about 2): trusted 0.92 / 0.88 / 0.96 / 0.52 -> 1.00 / 0.92 / 0.88 / 0.84
(0.82 -> 0.91 in all), trusted answers off by more than 10 px 1 -> 0, error
of the trusted answers median 0.23 -> 0.28 px and p99 4.29 -> 2.28 px, one
warm call median 126 -> 78 ms.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from dataclasses import dataclass

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402
from famhri_rt.sim.cameras import (  # noqa: E402
    GLASSES_DISTANCE,
    GLASSES_HEIGHT,
    GLASSES_INTRINSICS,
    GLASSES_PITCH,
    ROBOT_INTRINSICS,
    HeadPose,
    pixel_ray,
    project,
)
from famhri_rt.sim.render import Renderer, camera_pose, place_glasses  # noqa: E402
from famhri_rt.sim.table import TABLE_HEIGHT, TABLE_X, TABLE_Y  # noqa: E402
from famhri_rt.sim.world import build_world  # noqa: E402

from famhri_rt.alignment import map_table_point, prepare_robot_view  # noqa: E402

ANGLES: tuple[int, ...] = (45, 90, 135, 180)
SCENARIOS: tuple[str, ...] = ("S1", "S2", "S3", "S4")
#: Half side (px) of the square that must see only the table around a point, in both views.
FREE_HALF_PX: int = 12
POINT_TRIES: int = 200
#: A trusted answer farther than this from the truth (robot px) counts as trusted but wrong.
WRONG_PX: float = 10.0


@dataclass
class Trial:
    """One mapping and its outcome (errors ``None`` when no point came back)."""

    scenario: str
    seed: int
    angle: int
    weak: bool
    reason: str
    err_px: float | None
    err_mm: float | None
    inliers: int
    local_inliers: int
    cold_ms: float
    warm_ms: float


def _free(seg: np.ndarray, uv: np.ndarray, table: np.ndarray) -> bool:
    c, r, h = int(uv[0]), int(uv[1]), FREE_HALF_PX
    if not (h <= c < seg.shape[1] - h and h <= r < seg.shape[0] - h):
        return False
    return bool(np.isin(seg[r - h:r + h + 1, c - h:c + h + 1], table).all())


def _table_point(T_robot: np.ndarray, uv: tuple[float, float]) -> np.ndarray:
    """Where the robot camera's ray through ``uv`` meets the table plane (m)."""
    o, d = pixel_ray(ROBOT_INTRINSICS, T_robot, uv[0], uv[1])
    s = (TABLE_HEIGHT - o[2]) / d[2] if abs(d[2]) > 1e-9 else math.inf
    return o + s * d


def run_world(scenario: str, seed: int, angles: list[int], rng: np.random.Generator) -> list[Trial]:
    """One trial per entry of ``angles`` in the world of ``scenario`` and ``seed``."""
    world = build_world(scenario, seed)
    table = np.array([g for g, thing in enumerate(world.geom_thing) if thing == "table"])
    out = []
    with Renderer(world) as r:
        robot_rgb, robot_seg, T_robot = r.rgb("robot"), r.segmentation("robot"), camera_pose(world, "robot")
        view = prepare_robot_view(robot_rgb)
        for angle in angles:
            while True:
                sign = 1.0 if angle % 180 == 0 or rng.random() < 0.5 else -1.0
                head = HeadPose(float(rng.uniform(*GLASSES_DISTANCE)), float(rng.uniform(*GLASSES_HEIGHT)),
                                float(rng.uniform(*GLASSES_PITCH)), sign * angle)
                T = place_glasses(world, head)
                seg = r.segmentation("glasses")
                found = None
                for _ in range(POINT_TRIES):
                    X = np.array([rng.uniform(TABLE_X[0] + 0.03, TABLE_X[1] - 0.03),
                                  rng.uniform(TABLE_Y[0] + 0.03, TABLE_Y[1] - 0.03), TABLE_HEIGHT])
                    (uh,), _ = project(GLASSES_INTRINSICS, T, X[None])
                    (ur,), _ = project(ROBOT_INTRINSICS, T_robot, X[None])
                    if _free(seg, uh, table) and _free(robot_seg, ur, table):
                        found = (X, uh, ur)
                        break
                if found is not None:
                    break
            X, uh, ur = found
            human_rgb = r.rgb("glasses")
            t0 = time.perf_counter()
            res = map_table_point(human_rgb, robot_rgb, (float(uh[0]), float(uh[1])))
            t1 = time.perf_counter()
            map_table_point(human_rgb, view, (float(uh[0]), float(uh[1])))
            t2 = time.perf_counter()
            err_px = err_mm = None
            if res.robot_uv is not None:
                err_px = float(np.hypot(res.robot_uv[0] - ur[0], res.robot_uv[1] - ur[1]))
                err_mm = float(np.linalg.norm(_table_point(T_robot, res.robot_uv) - X) * 1e3)
            out.append(Trial(scenario, seed, angle, res.weak, res.reason, err_px, err_mm, res.inliers,
                             res.local_inliers, (t1 - t0) * 1e3, (t2 - t1) * 1e3))
    return out


def _pct(values: list[float], q: float) -> float | None:
    return float(np.percentile(values, q)) if values else None


def summarise(trials: list[Trial], angles: list[int], wall_s: float) -> dict[str, object]:
    """The ``--json`` document: per angle and over all trials."""
    def block(ts: list[Trial]) -> dict[str, object]:
        trusted = [t for t in ts if not t.weak]
        px_t = [t.err_px for t in trusted if t.err_px is not None]
        px_all = [t.err_px for t in ts if t.err_px is not None]
        mm_t = [t.err_mm for t in trusted if t.err_mm is not None]
        return {"trials": len(ts), "trusted": len(trusted) / len(ts) if ts else None,
                "err_px_trusted_median": _pct(px_t, 50), "err_px_trusted_p99": _pct(px_t, 99),
                "err_px_all_median": _pct(px_all, 50), "err_px_all_p99": _pct(px_all, 99),
                "err_mm_trusted_median": _pct(mm_t, 50), "err_mm_trusted_p99": _pct(mm_t, 99),
                "trusted_wrong": sum(1 for e in px_t if e > WRONG_PX),
                "cold_ms_median": _pct([t.cold_ms for t in ts], 50), "cold_ms_p99": _pct([t.cold_ms for t in ts], 99),
                "warm_ms_median": _pct([t.warm_ms for t in ts], 50), "warm_ms_p99": _pct([t.warm_ms for t in ts], 99),
                "weak_reasons": sorted({t.reason for t in ts if t.weak})}
    out: dict[str, object] = {str(a): block([t for t in trials if t.angle == a]) for a in angles}
    out["all"] = block(trials)
    out["wall_s"] = wall_s
    return out


def _f(x: object, spec: str = ".1f") -> str:
    return "-" if x is None else format(x, spec)


def print_table(report: dict[str, object], seed: int) -> None:
    """The human-readable table of :func:`summarise`'s report."""
    print(f"Table-point mapping (map_table_point), seed {seed}")
    print(f"{'angle':>5} {'trials':>6} {'trusted':>7} {'px med':>7} {'px p99':>7} {'all med':>7} {'all p99':>7} "
          f"{'mm med':>7} {'mm p99':>7} {'wrong':>5} {'cold ms':>8} {'p99':>6} {'warm ms':>8} {'p99':>6}")
    for key, d in report.items():
        if not isinstance(d, dict) or key == "load":
            continue
        print(f"{key:>5} {d['trials']:>6} {_f(d['trusted'], '.3f'):>7} {_f(d['err_px_trusted_median'], '.2f'):>7} "
              f"{_f(d['err_px_trusted_p99'], '.2f'):>7} {_f(d['err_px_all_median'], '.2f'):>7} "
              f"{_f(d['err_px_all_p99'], '.2f'):>7} {_f(d['err_mm_trusted_median']):>7} "
              f"{_f(d['err_mm_trusted_p99']):>7} {d['trusted_wrong']:>5} {_f(d['cold_ms_median'], '.0f'):>8} "
              f"{_f(d['cold_ms_p99'], '.0f'):>6} {_f(d['warm_ms_median'], '.0f'):>8} {_f(d['warm_ms_p99'], '.0f'):>6}")
    print("px: robot-image error of trusted answers (all: every answer with a point); mm: the same on the table;")
    print(f"wrong: trusted answers off by more than {WRONG_PX:.0f} px; cold: robot features included; "
          "warm: robot frame prepared ahead (prepare_robot_view).")
    reasons = report["all"]["weak_reasons"]  # type: ignore[index]
    if reasons:
        print("weak because: " + "; ".join(reasons))
    load = report.get("load")
    if isinstance(load, dict):
        print("load average (1, 5, 15 min): start " + ", ".join(f"{x:.1f}" for x in load["start"])
              + "; end " + ", ".join(f"{x:.1f}" for x in load["end"]))
    print(f"wall time {report['wall_s']:.0f} s")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--trials", type=int, default=25, help="trials per angle (default 25)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", action="store_true", help="print one JSON document")
    ap.add_argument("--angles", default=",".join(map(str, ANGLES)), help="comma-separated yaw angles (deg)")
    args = ap.parse_args(argv)
    angles = [int(a) for a in args.angles.split(",") if a.strip()]
    if args.trials < 1 or not angles:
        ap.error("--trials must be >= 1 and --angles non-empty")
    k = max(1, math.ceil(args.trials / 5))
    worlds = [(s, 1000 * args.seed + j) for j in range(k) for s in SCENARIOS]
    plans: dict[tuple[str, int], list[int]] = {w: [] for w in worlds}
    for angle in angles:
        for i in range(args.trials):
            plans[worlds[i % len(worlds)]].append(angle)
    rng = np.random.default_rng(args.seed)
    trials: list[Trial] = []
    load_start = os.getloadavg()
    start = time.perf_counter()
    for n, w in enumerate(worlds, start=1):
        if plans[w]:
            trials += run_world(w[0], w[1], plans[w], rng)
        print(f"[{n}/{len(worlds)}] {w[0]} seed {w[1]}: {len(trials)} trials, {time.perf_counter() - start:.0f} s",
              file=sys.stderr, flush=True)
    report = summarise(trials, angles, time.perf_counter() - start)
    report["load"] = {"start": list(load_start), "end": list(os.getloadavg())}
    if args.json:
        print(json.dumps(report))
    else:
        print_table(report, args.seed)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
