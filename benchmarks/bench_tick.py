"""Control-tick cost and real-time factor of real S3 executions, and the diff-IK ratio.

    python benchmarks/bench_tick.py                 # table
    python benchmarks/bench_tick.py --json          # one JSON object
    python benchmarks/bench_tick.py --out DIR       # also DIR/tick_histogram.png

Runs verified example plans (by default ``put_on_plate`` and
``two_on_one_plate``) on ``build_world("S3", seed)`` with the
:class:`~famhri_rt.executor.executor.Executor`, seed after seed, until at least
``--min-ticks`` control ticks have run (default 20,000). Reported:

- ``tick_median_us``, ``tick_p99_us``: the controller tick (reference, proxy
  distances, diff-IK, jerk filter, monitors; everything but the physics step)
  as the executor's :class:`~famhri_rt.executor.recorder.Recorder` records it,
  over every tick of every run;
- ``realtime_factor``: simulated time over wall time of the whole executions
  (``sum duration / sum wall``; wall includes physics, perception, contacts,
  skill compilation and plan-time IK, from ``Executor.run`` entry to return);
  the per-run factors are in ``runs``;
- ``ik_ratio_vs_pink``: ``benchmarks/bench_ik.py``'s like-for-like median
  of our diff-IK step over ``pink.solve_ik`` with daqp on the same circle,
  in this process (skipped with ``--no-ik``).

With ``--cpu`` the controller tick is also timed in thread CPU time
(``tick_cpu_median_us``, ``tick_cpu_p99_us``): on a shared machine the wall
time of a tick includes the time the process waits for a core, which the CPU
time does not (the wrapper adds about a microsecond to the wall figures).
The load average at start and end is reported as ``load``.

With ``--breakdown`` the wall time of the executions is also split by what
spends it (``breakdown``: microseconds per tick and share of the wall time of
the controller tick, the physics step, the command write, perception,
contacts, the TCP probe, the recorder and the pre-segment checks), timed by
wrappers around those calls (each adds well under a microsecond); whatever is
left is the executor's own loop, skill compilation and plan-time IK.

The same tick is also given in units of this machine's speed
(``benchmarks/speed_unit.py``: the median of one ``pink.solve_ik`` call with
daqp, measured once before the executions and once after them; ``unit_us`` is
the mean of the two, ``unit_start_us`` and ``unit_end_us`` the two):
``tick_p50_units = tick_median_us / unit_us`` and ``tick_p99_units``. Skipped
(``None``) with ``--no-unit`` or without the ``bench`` extra.

With ``--breakdown`` the controller tick itself is also split
(``tick_breakdown``: microseconds per tick and calls per tick of the reference
step, the forward kinematics, the distance field and its coal pair distances, the damper
rows, the diff-IK step and its parts (``diffik_numpy_path``: the ticks its compiled kernel
hands back; ``diffik_osqp``: the OSQP solves), the jerk filter, the monitors and the
measured-state monitors), by the same kind of wrappers (nested inside the
tick's own, so the tick figures of a breakdown run are a few microseconds
high).

Targets (issue 4): median < 150 us, p99 < 400 us, real-time factor > 3,
ratio < 0.5; (issue 21, libfranka's budget) ``tick_p50_units <= 1.0`` and
``tick_p99_units <= 1.5``. Progress goes to stderr. Timing figures belong here, never in
tests (the machine is shared: repeat runs to see the spread).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from famhri_rt.dsl.analysis import analyse
from famhri_rt.sim.backend import MujocoPanda
from famhri_rt.sim.executor_channels import SimChannels
from famhri_rt.sim.world import build_world

from famhri_rt.executor.executor import Executor

PLANS = ("put_on_plate", "two_on_one_plate")
TARGETS = {"tick_median_us": 150.0, "tick_p99_us": 400.0, "realtime_factor": 3.0, "ik_ratio_vs_pink": 0.5}
#: libfranka's budget in ``pink.solve_ik`` units (issue 21): at most these (``<=``).
UNIT_TARGETS = {"tick_p50_units": 1.0, "tick_p99_units": 1.5}


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


CPU_TICKS: list[float] = []


def time_cpu() -> None:
    """Wrap :meth:`Controller.tick` to record its thread CPU time (s) into ``CPU_TICKS``."""
    from famhri_rt.executor import controller

    tick = controller.Controller.tick

    def timed(self: controller.Controller, k: int) -> controller.TickOutput:
        t0 = time.thread_time()
        out = tick(self, k)
        CPU_TICKS.append(time.thread_time() - t0)
        return out

    controller.Controller.tick = timed  # type: ignore[method-assign]


PARTS: dict[str, float] = {}


def time_parts() -> None:
    """Wrap the calls the executor's loop spends its time in, accumulating wall seconds in ``PARTS``."""
    from famhri_rt.executor import controller, executor, recorder

    targets = [(controller.Controller, "tick", "controller_tick"), (MujocoPanda, "step", "physics_step"),
               (MujocoPanda, "write_command", "write_command"), (SimChannels, "latest", "perception"),
               (SimChannels, "contacts", "contacts"), (SimChannels, "tcp_position", "tcp_probe"),
               (recorder.Recorder, "tick", "recorder"), (executor.SegmentChecker, "check", "segment_check")]
    for owner, name, label in targets:
        def timed(*args, _f=getattr(owner, name), _label=label, **kwargs):  # type: ignore[no-untyped-def]
            t0 = time.perf_counter()
            try:
                return _f(*args, **kwargs)
            finally:
                PARTS[_label] = PARTS.get(_label, 0.0) + time.perf_counter() - t0

        setattr(owner, name, timed)


TICK_PARTS: dict[str, float] = {}
TICK_CALLS: dict[str, int] = {}


def time_tick_parts() -> None:
    """Wrap the calls inside :meth:`Controller.tick` (and the executor's measured-state monitors),
    accumulating wall seconds in ``TICK_PARTS`` and call counts in ``TICK_CALLS``."""
    import coal

    from famhri_rt.collision import distances
    from famhri_rt.executor import controller
    from famhri_rt.ik.bounds import JointVelocityBounds
    from famhri_rt.ik.diff_ik import DiffIK
    from famhri_rt.kinematics.panda import PandaKinematics
    from famhri_rt.motion.cartesian_reference import CartesianReference
    from famhri_rt.motion.joint_filter import JointFilter
    from famhri_rt.safety import monitors, stale_sensor, tracking

    def wrap(f, label):  # type: ignore[no-untyped-def]
        def timed(*args, **kwargs):  # type: ignore[no-untyped-def]
            t0 = time.perf_counter()
            try:
                return f(*args, **kwargs)
            finally:
                TICK_PARTS[label] = TICK_PARTS.get(label, 0.0) + time.perf_counter() - t0
                TICK_CALLS[label] = TICK_CALLS.get(label, 0) + 1
        return timed

    methods = [(CartesianReference, "step", "reference_step"), (PandaKinematics, "update", "kin_update"),
               (distances.DistanceField, "measure", "distance_measure"),
               (distances.DistanceField, "damper_rows", "damper_rows"), (DiffIK, "step", "diffik_step"),
               (DiffIK, "_null_space", "diffik_null_space"), (JointVelocityBounds, "into", "diffik_bounds"),
               (DiffIK, "_collision_rows", "diffik_collision_rows"), (DiffIK, "_solve", "diffik_osqp"),
               (DiffIK, "_step_numpy", "diffik_numpy_path"),
               (JointFilter, "step", "jerk_filter"), (PandaKinematics, "tcp_jacobian", "tcp_jacobian"),
               (monitors.JointMonitor, "check", "joint_monitor"),
               (tracking.TrackingMonitor, "check", "tracking_monitor"),
               (stale_sensor.StaleSensorMonitor, "check", "stale_sensor_monitor")]
    for owner, name, label in methods:
        if hasattr(owner, name):
            setattr(owner, name, wrap(getattr(owner, name), label))
    for name in ("check_cartesian_speed", "check_workspace", "check_min_distance"):
        setattr(controller, name, wrap(getattr(controller, name), name))
    coal.distance = wrap(coal.distance, "coal_distance")  # looked up at each measure call


def run_one(plan_name: str, seed: int) -> tuple[dict, np.ndarray]:
    """Execute one example plan on S3 ``seed``; returns its figures and the tick times (us)."""
    world = build_world("S3", seed)
    ch = SimChannels(world)
    text = (ROOT / "examples" / "plans" / f"{plan_name}.json").read_text()
    a = analyse(text, ch.latest())
    if not a.ok or a.plan is None:
        raise SystemExit(f"{plan_name} does not verify on S3 seed {seed}: {[d.code for d in a.diagnostics]}")
    ex = Executor(MujocoPanda(world), ch, ch, ch)

    def progress(k: int) -> None:
        if k % 5000 == 0 and k:
            log(f"    tick {k}")

    ex.on_tick.append(progress)
    wall0 = time.perf_counter()
    r = ex.run(a.plan)
    wall = time.perf_counter() - wall0
    m = r.metrics
    ticks_us = np.asarray(r.recorder.compute) * 1e6
    info = {"plan": plan_name, "seed": seed, "completed": r.completed, "faults": [f.code for f in r.faults],
            "ticks": int(ticks_us.size), "duration_s": r.duration_s, "wall_s": wall,
            "realtime_factor": r.duration_s / wall, "tick_median_us": m["tick_median_us"],
            "tick_p99_us": m["tick_p99_us"], "tracking_rms_mm": m["tracking_rms_mm"],
            "min_distance_m": m["min_distance_m"]}
    return info, ticks_us


def measure_unit_us(args: argparse.Namespace) -> float | None:
    """One speed-unit measurement (``pink.solve_ik`` median, us), or ``None`` when skipped or not installed."""
    if args.no_unit:
        return None
    from speed_unit import MissingBenchExtra, measure_unit

    try:
        unit = measure_unit(args.unit_calls)
    except MissingBenchExtra as exc:
        log(f"no speed unit: {exc}")
        return None
    log(f"speed unit: pink.solve_ik median {unit.median_ms * 1e3:.1f} us")
    return unit.median_ms * 1e3


def unit_figures(median_us: float, p99_us: float, start: float | None, end: float | None) -> dict:
    """``unit_us`` (the mean of the start and end measurements) and the tick's median and p99 in it."""
    if start is None or end is None:
        return {"unit_us": None, "unit_start_us": start, "unit_end_us": end, "tick_p50_units": None,
                "tick_p99_units": None}
    unit = 0.5 * (start + end)
    return {"unit_us": unit, "unit_start_us": start, "unit_end_us": end, "tick_p50_units": median_us / unit,
            "tick_p99_units": p99_us / unit}


def histogram(ticks_us: np.ndarray, out: Path, summary: dict) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    hi = float(np.percentile(ticks_us, 99.9))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.hist(np.clip(ticks_us, 0.0, hi), bins=120, color="#4477aa")
    for key, style in (("tick_median_us", "-"), ("tick_p99_us", "--")):
        ax.axvline(summary[key], color="k", ls=style, lw=1, label=f"{key[5:-3]} {summary[key]:.0f} us")
    for key, color in (("tick_median_us", "#228833"), ("tick_p99_us", "#ee6677")):
        ax.axvline(TARGETS[key], color=color, ls=":", lw=1.5, label=f"target {key[5:-3]} {TARGETS[key]:.0f} us")
    ax.set_yscale("log")
    ax.set_xlabel("controller tick compute time (us), physics excluded")
    ax.set_ylabel("ticks")
    ax.set_title(f"{ticks_us.size} ticks of S3 executions (clipped at p99.9 = {hi:.0f} us)")
    ax.legend()
    fig.tight_layout()
    path = out / "tick_histogram.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plans", nargs="+", default=list(PLANS), help="example plan names (examples/plans/NAME.json)")
    ap.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3, 4, 5, 6])
    ap.add_argument("--min-ticks", type=int, default=20000)
    ap.add_argument("--ik-ticks", type=int, default=5000)
    ap.add_argument("--no-ik", action="store_true", help="skip the pink comparison")
    ap.add_argument("--cpu", action="store_true", help="also time the tick in thread CPU time")
    ap.add_argument("--breakdown", action="store_true", help="also split the wall time by part of the loop")
    ap.add_argument("--no-unit", action="store_true", help="skip the pink.solve_ik speed unit")
    ap.add_argument("--unit-calls", type=int, default=2000, help="pink.solve_ik calls per unit measurement")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--out", type=Path, default=None, help="folder for tick_histogram.png")
    args = ap.parse_args(argv)

    import os

    load0 = os.getloadavg()[0]
    unit_start = measure_unit_us(args)
    if args.cpu:
        time_cpu()
    if args.breakdown:
        time_parts()
        time_tick_parts()
    runs, all_ticks, total = [], [], 0
    for seed in args.seeds:
        for name in args.plans:
            if total >= args.min_ticks:
                break
            log(f"S3 seed {seed}: {name} ...")
            info, ticks = run_one(name, seed)
            runs.append(info)
            all_ticks.append(ticks)
            total += ticks.size
            log(f"  {info['ticks']} ticks, completed {info['completed']}, median {info['tick_median_us']:.0f} us, "
                f"p99 {info['tick_p99_us']:.0f} us, real-time factor {info['realtime_factor']:.2f}")
    ticks_us = np.concatenate(all_ticks)
    unit_end = measure_unit_us(args)
    duration, wall = sum(r["duration_s"] for r in runs), sum(r["wall_s"] for r in runs)
    out = {"tick_median_us": float(np.median(ticks_us)), "tick_p99_us": float(np.percentile(ticks_us, 99)),
           "realtime_factor": duration / wall, "ik_ratio_vs_pink": None,
           "ticks": int(ticks_us.size), "tick_p90_us": float(np.percentile(ticks_us, 90)),
           "tick_p999_us": float(np.percentile(ticks_us, 99.9)), "tick_max_us": float(ticks_us.max()),
           "duration_s": duration, "wall_s": wall, "all_completed": all(r["completed"] for r in runs),
           "load": [load0, os.getloadavg()[0]], "runs": runs}
    out.update(unit_figures(out["tick_median_us"], out["tick_p99_us"], unit_start, unit_end))
    if CPU_TICKS:
        cpu = np.asarray(CPU_TICKS) * 1e6
        out.update(tick_cpu_median_us=float(np.median(cpu)), tick_cpu_p99_us=float(np.percentile(cpu, 99)))
    if PARTS:
        n = ticks_us.size
        out["breakdown"] = {k: {"us_per_tick": 1e6 * v / n, "share": v / wall} for k, v in
                            sorted(PARTS.items(), key=lambda kv: -kv[1])}
        out["breakdown"]["rest"] = {"us_per_tick": 1e6 * (wall - sum(PARTS.values())) / n,
                                    "share": 1.0 - sum(PARTS.values()) / wall}
    if TICK_PARTS:
        n = ticks_us.size
        out["tick_breakdown"] = {k: {"us_per_tick": 1e6 * v / n, "calls_per_tick": TICK_CALLS[k] / n}
                                 for k, v in sorted(TICK_PARTS.items(), key=lambda kv: -kv[1])}
    if not args.no_ik:
        import bench_ik

        log(f"diff-IK vs pink: {args.ik_ticks} ticks of the circle ...")
        ik = bench_ik.run(args.ik_ticks, 300)
        out["ik_ratio_vs_pink"] = ik["ik_ratio_vs_pink"]
        out["ik"] = ik
    if args.out is not None:
        out["histogram"] = str(histogram(ticks_us, args.out, out))
        log(f"wrote {out['histogram']}")
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"{'figure':<22}{'measured':>12}{'target':>10}  ok")
    for key, target in TARGETS.items():
        v = out[key]
        if v is None:
            print(f"{key:<22}{'-':>12}{target:>10}")
            continue
        ok = v < target if key != "realtime_factor" else v > target
        print(f"{key:<22}{v:>12.3f}{('<' if key != 'realtime_factor' else '>') + format(target, 'g'):>10}  {'yes' if ok else 'NO'}")
    for key, target in UNIT_TARGETS.items():
        v = out[key]
        if v is None:
            print(f"{key:<22}{'-':>12}{'<=' + format(target, 'g'):>10}")
            continue
        print(f"{key:<22}{v:>12.3f}{'<=' + format(target, 'g'):>10}  {'yes' if v <= target else 'NO'}")
    if out["unit_us"] is not None:
        print(f"unit_us (pink.solve_ik median) {out['unit_us']:.1f} us: {out['unit_start_us']:.1f} at start, "
              f"{out['unit_end_us']:.1f} at end")
    print(f"over {out['ticks']} ticks of {len(runs)} runs (all completed: {out['all_completed']}); "
          f"p90 {out['tick_p90_us']:.0f} us, p99.9 {out['tick_p999_us']:.0f} us, max {out['tick_max_us']:.0f} us")
    if CPU_TICKS:
        print(f"tick in thread CPU time: median {out['tick_cpu_median_us']:.0f} us, p99 {out['tick_cpu_p99_us']:.0f} us")
    print(f"load average: {out['load'][0]:.2f} at start, {out['load'][1]:.2f} at end (2 cores)")
    if "breakdown" in out:
        print("wall time per tick: " + ", ".join(f"{k} {v['us_per_tick']:.0f} us ({100 * v['share']:.0f}%)"
                                                  for k, v in out["breakdown"].items()))
    if "tick_breakdown" in out:
        print("controller tick by part (us per tick, calls per tick): " + ", ".join(
            f"{k} {v['us_per_tick']:.1f} ({v['calls_per_tick']:.2f})" for k, v in out["tick_breakdown"].items()))
    if "ik" in out:
        ik = out["ik"]
        print(f"diff-IK step: ours {ik['ours_median_us']:.1f} us, pink+daqp {ik['pink_median_us']:.1f} us (medians)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
