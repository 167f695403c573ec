"""One target, end to end, on the real Aria MPS sample: reconstruction + trajectory filter + decision.

    python benchmarks/bench_gaze_pipeline.py [--repeats 300] [--json]

For each window length N (1, 2, 3, 5, 10, 20, 30 samples) it takes windows of
N consecutive rows of the Gen1 MPS sample's ``generalized_eye_gaze.csv`` (10 Hz)
at several places in the recording and times, per window, what the runtime
does for one spoken target:

1. ``reconstruct_window``: each gaze row's CPF point moved, with the
   closed-loop head poses interpolated at its timestamp, into the RGB camera
   of the window's first row and projected with FISHEYE624 (the online
   calibration closest in time);
2. ``resolve``: the trajectory filter (method ``full``) and the conflict rules
   over the candidates of the category (two look-alike boxes 60 px wide, one
   on the window's median gaze pixel and one 150 px to its right).

Reading the files and building the candidates are outside the timed part.
Printed per N: median and p99 (us) over all windows and repeats. Target
(issue 5): median under 5 ms for N up to 30. The files are found through
``$FAMHRI_ARIA_DATA`` (default ``../shared/data/aria`` next to the repository);
without them the benchmark says where to get them and exits 0.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

from famhri_rt.fusion import Candidate, resolve
from famhri_rt.gaze import (closest_record, gaze_points, read_eyegaze, read_online_calibration, read_trajectory,
                            reconstruct_window, rgb_camera, t_device_cpf)

LENGTHS = (1, 2, 3, 5, 10, 20, 30)
DEFAULT_DIR = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "aria"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=300, help="timed calls per window length")
    ap.add_argument("--json", action="store_true", help="print one JSON object {N: {median_us, p99_us}}")
    args = ap.parse_args()
    root = Path(os.environ.get("FAMHRI_ARIA_DATA", str(DEFAULT_DIR))) / "mps_sample_gen1"
    if not root.is_dir():
        print(f"the Aria MPS sample is not at {root}: set FAMHRI_ARIA_DATA to a folder holding the 'data/' "
              "files of facebookresearch/projectaria_tools (mps_sample_gen1, ...)", file=sys.stderr)
        return 0
    gaze = read_eyegaze(root / "eye_gaze" / "generalized_eye_gaze.csv")
    points = gaze_points(gaze)
    traj = read_trajectory(root / "trajectory" / "closed_loop_trajectory.csv")
    records = read_online_calibration(root / "trajectory" / "online_calibration.jsonl")
    T_dc = t_device_cpf("DVT-S")
    out: dict[str, dict[str, float]] = {}
    for n in LENGTHS:
        starts = np.linspace(0, len(gaze.t_us) - n, 10).astype(int)
        cases = []
        for s in starts:
            t, P = gaze.t_us[s:s + n], points.points_cpf[s:s + n]
            cam = rgb_camera(records[int(closest_record(records, [int(t[0])])[0])])
            uv = reconstruct_window(t, P, traj, int(t[0]), cam, T_dc).uv
            c = np.nanmedian(uv, axis=0) if np.isfinite(uv).any() else np.array([704.0, 704.0])
            boxes = [Candidate("cup_1", (c[0] - 30, c[1] - 30, c[0] + 30, c[1] + 30)),
                     Candidate("cup_2", (c[0] + 120, c[1] - 30, c[0] + 180, c[1] + 30))]
            cases.append((t, P, cam, boxes))
        times = []
        for r in range(args.repeats):
            t, P, cam, boxes = cases[r % len(cases)]
            t0 = time.perf_counter()
            uv = reconstruct_window(t, P, traj, int(t[0]), cam, T_dc).uv
            resolve(uv, boxes)
            times.append(time.perf_counter() - t0)
        us = np.asarray(times) * 1e6
        out[str(n)] = {"median_us": float(np.median(us)), "p99_us": float(np.percentile(us, 99))}
        print(f"N={n:2d}: median {out[str(n)]['median_us']:7.0f} us, p99 {out[str(n)]['p99_us']:7.0f} us",
              file=sys.stderr if args.json else sys.stdout, flush=True)
    if args.json:
        print(json.dumps(out))
    else:
        worst = max(v["median_us"] for v in out.values())
        print(f"worst median {worst / 1000:.2f} ms (target < 5 ms for N <= 30)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
