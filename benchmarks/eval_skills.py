"""The 20-seed skills campaign: every appendix command on the simulated Panda.

For each command of the paper's appendix table (``famhri_rt.appendix``) and
each seed, the scenario is built, the hand-written plan is verified (scene and
kinematic passes) and executed, and the intended effects are judged by the
simulation's predicates (``famhri_rt.campaign.run_trial``). A trial succeeds
when the run completes without a fault (no commanded limit broken, no
unplanned contact), every effect holds and the RMS tracking error is under
3 mm. Target: at least 19 of 20 seeds per command.

    python benchmarks/eval_skills.py [--seeds 20] [--jobs 2] [--commands pick swap] [--json]

Progress goes to stderr; the table (or JSON) to stdout. The JSON lists, per
command, every trial that did not succeed (``failures``): the verifier's refusal
codes, each fault with its tick and the plan step and segment where the run
stopped, and the effects that did not hold.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor

os.environ.setdefault("MUJOCO_GL", "egl")

from famhri_rt.appendix import COMMANDS  # noqa: E402
from famhri_rt.campaign import Trial, run_trial  # noqa: E402


def _one(job: tuple[str, int]) -> Trial:
    return run_trial(*job)


def _failure(t: Trial) -> dict:
    """Why one trial failed: the verifier's refusal codes, the faults (code, tick, step and segment of the
    stop), the effects that did not hold, the tracking RMS."""
    return {"seed": t.seed, "refused": [d.split()[0] for d in t.diagnostics] if not t.verified else [],
            "faults": [{k: f[k] for k in ("code", "tick", "step", "segment", "values") if k in f} for f in t.faults],
            "effects_failed": [e for e in t.effects if not e.get("held")],
            "tracking_rms_mm": t.metrics.get("tracking_rms_mm")}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=20, help="seeds per command (1..N)")
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2, help="parallel processes")
    ap.add_argument("--commands", nargs="*", default=sorted(COMMANDS), choices=sorted(COMMANDS))
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    jobs = [(c, s) for c in args.commands for s in range(args.first_seed, args.first_seed + args.seeds)]
    trials: list[Trial] = []
    t0 = time.time()
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for k, tr in enumerate(pool.map(_one, jobs), 1):
            trials.append(tr)
            codes = ",".join(str(f["code"]) for f in tr.faults) or "-"
            print(f"[{k}/{len(jobs)} {time.time() - t0:.0f}s] {tr.command} seed {tr.seed}: "
                  f"{'ok' if tr.success else 'FAIL'} faults={codes} rms={tr.metrics.get('tracking_rms_mm', float('nan')):.2f} mm",
                  file=sys.stderr, flush=True)
    rows = {}
    for c in args.commands:
        ts = [t for t in trials if t.command == c]
        rms = [t.metrics.get("tracking_rms_mm", float("nan")) for t in ts if t.metrics]
        rows[c] = {
            "success": sum(t.success for t in ts), "trials": len(ts),
            "rms_mm_max": max(rms) if rms else None, "tracking_max_mm": max((t.metrics.get("tracking_max_mm", 0.0) for t in ts), default=None),
            "faults": dict(Counter(str(f["code"]) for t in ts for f in t.faults)),
            "not_verified": sum(not t.verified for t in ts),
            "failed_seeds": [t.seed for t in ts if not t.success],
            "failures": [_failure(t) for t in ts if not t.success],
        }
    if args.json:
        print(json.dumps(rows))
        return 0
    print(f"{'command':20s} {'success':>9s} {'max RMS mm':>11s} {'max err mm':>11s}  faults / failed seeds")
    for c, r in rows.items():
        rms = f"{r['rms_mm_max']:.2f}" if r["rms_mm_max"] is not None else "-"
        mx = f"{r['tracking_max_mm']:.2f}" if r["tracking_max_mm"] is not None else "-"
        print(f"{c:20s} {r['success']:>4d}/{r['trials']:<4d} {rms:>11s} {mx:>11s}  {r['faults'] or '-'} {r['failed_seeds'] or ''}")
    print(f"total {sum(r['success'] for r in rows.values())}/{len(trials)} in {time.time() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
