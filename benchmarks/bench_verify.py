"""Time to parse and verify a 20-step plan against a scene (target: median under 1 ms).

Each run is one ``analyse(text, scene)``: extract the JSON payload, read every
step into its typed primitive, walk the primitive table with every default
check, and locate the findings. The plan is valid (no diagnostic), so the
figure is the cost of an accepted plan; ``--paper`` times the same plan in the
paper's one-key shape, ``--broken`` a copy with four errors (diagnostics
located by line and column).

    python benchmarks/bench_verify.py [--runs 2000] [--json] [--paper] [--broken]

Prints the median and the 99th percentile in microseconds; with ``--json`` one
object ``{"median_us": ..., "p99_us": ..., ...}``.

``--kinematic`` times the kinematic pass instead: ``analyse(plan, scene,
extra_checks=[ReachabilityCheck()])`` on each plan of ``famhri_rt/appendix.py``
in its scenario's simulated scene (``build_world(scenario, seed)``, seeds
``0 .. --seeds - 1``), ``--kin-runs`` times per plan with one check reused (as the
planning agent reuses it), against the old algorithm (``ReachabilityCheck(exact=True)``,
``--old-runs`` times) in the same process. Per command: median and p99 (ms), the
old median and the ratio old / new, every figure also in units of
``pink.solve_ik`` (daqp, :mod:`speed_unit`, measured before and after), the load
average, and how many poses the Newton solve answered and how many fell back to
IPOPT. Every fast run starts cold (``clear_cache()``); ``cached ms`` is the same
plan analysed again with the remembered poses (a planning agent's retry). The
verdicts of all three are compared on every plan (a difference is reported and
fails the run with exit 1).

    python benchmarks/bench_verify.py --kinematic [--seeds 5] [--kin-runs 10] [--old-runs 1] [--json]
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path
from typing import Any

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.parse import parse
from famhri_rt.dsl.scene_io import load_scene
from famhri_rt.dsl.verify import verify

sys.path.insert(0, str(Path(__file__).resolve().parent))
from speed_unit import load_average, measure_unit  # noqa: E402

SCENE = Path(__file__).resolve().parents[1] / "examples" / "scene.json"

O: dict[str, Any] = {"action": "open_gripper"}
C: dict[str, Any] = {"action": "close_gripper"}

#: 20 steps over the example scene: two puts on plates, a pour onto the fruit just put down,
#: a cup set back on the table, a look at the other cup, a move, two rotations and a swap.
STEPS: list[dict[str, Any]] = [
    O,
    {"action": "pick", "target": "fruit_1"},
    C,
    {"action": "put", "target": "plate_1"},
    O,
    {"action": "pick", "target": {"pixel": [687, 394]}},
    C,
    {"action": "put", "target": "plate_2"},
    O,
    {"action": "pick", "target": "cup_1"},
    C,
    {"action": "pour", "target": "fruit_2"},
    {"action": "put", "target": {"table": [0.30, 0.25]}},
    O,
    {"action": "move_to", "target": "cup_2"},
    {"action": "move", "offset": {"up": 0.05, "right": 0.0, "forward": 0.0}},
    {"action": "rotate", "degrees": 45},
    {"action": "swap", "a": "fruit_1", "b": "cup_2"},
    {"action": "move", "offset": {"up": 0.05, "right": 0.02, "forward": 0.0}},
    {"action": "rotate", "degrees": -45},
]

_PAPER = {"open_gripper": "OpenGripper", "close_gripper": "CloseGripper", "pick": "Pick", "put": "Put", "pour": "Pour", "move_to": "MoveTo", "rotate": "Rotate"}


def paper(step: dict[str, Any]) -> dict[str, Any]:
    """The step in the paper's one-key shape (MoveXYZ: x up, y right, z forward)."""
    a = step["action"]
    if a in ("open_gripper", "close_gripper"):
        return {_PAPER[a]: []}
    if a == "swap":
        return {"Swap": [step["a"], step["b"]]}
    if a == "move":
        o = step["offset"]
        return {"MoveXYZ": [[o["up"], o["right"], o["forward"]]]}
    if a == "rotate":
        return {"Rotate": [[step["degrees"]]]}
    t = step["target"]
    return {_PAPER[a]: [t["pixel"]] if isinstance(t, dict) and "pixel" in t else t}


def plan_text(paper_shape: bool, broken: bool) -> str:
    steps = [dict(s) for s in STEPS]
    if broken:  # an unknown id, a pour onto a cup, a move into the table, a rotation beyond 180
        steps[3]["target"] = "mug_9"
        steps[11]["target"] = "cup_2"
        steps[15] = {"action": "move", "offset": {"up": -0.6, "right": 0.0, "forward": 0.0}}
        steps[19]["degrees"] = 270
    body = [paper(s) for s in steps] if paper_shape else steps
    lines = ",\n".join("  " + json.dumps(s) for s in body)
    return f"[\n{lines}\n]" if paper_shape else '{"steps": [\n' + lines + "\n]}"


def _times(fn: Any, runs: int, warmup: int) -> list[float]:
    for _ in range(warmup):
        fn()
    out = []
    clock = time.perf_counter_ns
    for _ in range(runs):
        t0 = clock()
        fn()
        out.append((clock() - t0) / 1000.0)
    return out


def _p99(xs: list[float]) -> float:
    s = sorted(xs)
    return s[min(len(s) - 1, int(round(0.99 * (len(s) - 1))))]


#: Targets of issue 13 for the kinematic pass (ms, median on this machine).
KINEMATIC_TARGETS_MS = {"pick": 20.0, "put_on_plate": 20.0, "put_then_pour": 50.0, "swap": 50.0}


def kinematic(seeds: int, runs: int, old_runs: int) -> dict[str, Any]:
    """Time the kinematic pass on every appendix plan (see the module docstring)."""
    from famhri_rt.appendix import COMMANDS
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.world import build_world
    from famhri_rt.skills.reachability import ReachabilityCheck

    load0 = load_average()
    unit0 = measure_unit()
    scenarios = sorted({sc for sc, _ in COMMANDS.values()})
    scenes = {(sc, k): SimChannels(build_world(sc, k)).latest() for sc in scenarios for k in range(seeds)}
    t0 = time.perf_counter()
    fast, exact = ReachabilityCheck(), ReachabilityCheck(exact=True)
    build_s = time.perf_counter() - t0
    per: dict[str, dict[str, Any]] = {}
    mismatches: list[str] = []
    static: list[float] = []
    for command, (scenario, build) in COMMANDS.items():
        new, old, warm = [], [], []
        for k in range(seeds):
            scene = scenes[scenario, k]
            text = json.dumps(build(scene))
            static += _times(lambda: analyse(text, scene), 5, 1)
            verdicts = []
            for check, n, out in ((exact, old_runs, old), (fast, runs, new), (fast, runs, warm)):
                for _ in range(n):
                    if check.fast is not None and out is new:
                        check.fast.clear_cache()  # cold: nothing remembered from an earlier run
                    t = time.perf_counter()
                    a = analyse(text, scene, extra_checks=[check])
                    out.append((time.perf_counter() - t) * 1e3)
                verdicts.append([(d.code, d.pointer, d.step, d.message) for d in a.diagnostics])
            if not verdicts[0] == verdicts[1] == verdicts[2]:
                mismatches.append(f"{command} seed {k}: old {verdicts[0]} new {verdicts[1]} cached {verdicts[2]}")
        per[command] = {"median_ms": statistics.median(new), "p99_ms": _p99(new), "old_median_ms": statistics.median(old),
                        "ratio_old_over_new": statistics.median(old) / statistics.median(new), "samples": len(new),
                        "cached_median_ms": statistics.median(warm)}
    unit1 = measure_unit()
    unit_ms = statistics.median([unit0.median_ms, unit1.median_ms])
    for row in per.values():
        for key in ("median_ms", "p99_ms", "old_median_ms", "cached_median_ms"):
            row[key.replace("_ms", "_units")] = row[key] / unit_ms
    return {
        "commands": per,
        "kinematic_ms_median": {c: r["median_ms"] for c, r in per.items()},
        "targets_ms": KINEMATIC_TARGETS_MS,
        "targets_met": {c: per[c]["median_ms"] < t for c, t in KINEMATIC_TARGETS_MS.items()},
        "static_analyse_ms_median": statistics.median(static) / 1e3,
        "unit_pink_solve_ik_ms": unit_ms, "unit_before_ms": unit0.median_ms, "unit_after_ms": unit1.median_ms,
        "poses": dict(fast.fast.stats) if fast.fast is not None else {},
        "check_construction_s": build_s, "seeds": seeds, "runs": runs, "old_runs": old_runs,
        "verdict_mismatches": mismatches, "loadavg_before": load0, "loadavg_after": load_average(),
        "cores": os.cpu_count(), "python": platform.python_version(),
    }


def print_kinematic(out: dict[str, Any]) -> None:
    u = out["unit_pink_solve_ik_ms"]
    print(f"kinematic pass on the appendix plans, seeds 0-{out['seeds'] - 1}, {out['runs']} runs each (old: {out['old_runs']})")
    print(f"unit: pink.solve_ik (daqp) median {u * 1e3:.1f} us (before {out['unit_before_ms'] * 1e3:.1f}, "
          f"after {out['unit_after_ms'] * 1e3:.1f}); load average {out['loadavg_before'][0]:.2f} -> "
          f"{out['loadavg_after'][0]:.2f} on {out['cores']} cores")
    print(f"{'command':18s} {'median ms':>10s} {'p99 ms':>8s} {'old ms':>8s} {'old/new':>8s} {'median u':>9s} {'p99 u':>7s} {'old u':>7s} {'cached ms':>10s}  target")
    for c, r in out["commands"].items():
        t = out["targets_ms"].get(c)
        mark = "" if t is None else f"< {t:.0f} ms {'ok' if r['median_ms'] < t else 'MISSED'}"
        print(f"{c:18s} {r['median_ms']:10.1f} {r['p99_ms']:8.1f} {r['old_median_ms']:8.1f} {r['ratio_old_over_new']:8.1f} "
              f"{r['median_units']:9.0f} {r['p99_units']:7.0f} {r['old_median_units']:7.0f} {r['cached_median_ms']:10.2f}  {mark}")
    print(f"static analyse alone: median {out['static_analyse_ms_median']:.2f} ms ({out['static_analyse_ms_median'] / u:.1f} u); "
          f"poses answered by {out['poses']}")
    for m in out["verdict_mismatches"]:
        print(f"VERDICT MISMATCH {m}")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=2000)
    p.add_argument("--kinematic", action="store_true", help="time the kinematic pass on the appendix plans")
    p.add_argument("--seeds", type=int, default=5, help="--kinematic: scene seeds per scenario")
    p.add_argument("--kin-runs", type=int, default=10, help="--kinematic: timed runs of the fast pass per plan")
    p.add_argument("--old-runs", type=int, default=1, help="--kinematic: timed runs of the old pass per plan")
    p.add_argument("--warmup", type=int, default=200)
    p.add_argument("--paper", action="store_true", help="the plan in the paper's one-key shape")
    p.add_argument("--broken", action="store_true", help="an error in every fifth step")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    args = p.parse_args(argv)
    if args.kinematic:
        if min(args.seeds, args.kin_runs, args.old_runs) < 1:
            print("bench_verify: --seeds, --kin-runs and --old-runs must be at least 1", file=sys.stderr)
            return 2
        out = kinematic(args.seeds, args.kin_runs, args.old_runs)
        print(json.dumps(out)) if args.json else print_kinematic(out)
        return 1 if out["verdict_mismatches"] else 0

    scene = load_scene(SCENE)
    text = plan_text(args.paper, args.broken)
    result = analyse(text, scene)
    n_steps = len(result.parsed.sources)
    assert n_steps == 20, n_steps
    if not args.broken:
        assert result.ok and not result.diagnostics, result.diagnostics
    parsed = parse(text)
    plan = parsed.plan if parsed.plan is not None else parsed.readable_prefix

    gc.collect()
    total = _times(lambda: analyse(text, scene), args.runs, args.warmup)
    parse_only = _times(lambda: parse(text), args.runs // 2, args.warmup // 2)
    verify_only = _times(lambda: verify(plan, scene, sources=parsed.sources), args.runs // 2, args.warmup // 2) if plan is not None else []

    out = {
        "median_us": round(statistics.median(total), 1),
        "p99_us": round(_p99(total), 1),
        "mean_us": round(statistics.fmean(total), 1),
        "parse_median_us": round(statistics.median(parse_only), 1),
        "verify_median_us": round(statistics.median(verify_only), 1) if verify_only else None,
        "runs": args.runs,
        "steps": n_steps,
        "shape": "paper" if args.paper else "canonical",
        "diagnostics": len(result.diagnostics),
        "python": platform.python_version(),
    }
    if args.json:
        print(json.dumps(out))
    else:
        print(f"parse+verify of a {n_steps}-step {out['shape']} plan, {args.runs} runs, {out['diagnostics']} diagnostics")
        print(f"  median {out['median_us']:8.1f} us   p99 {out['p99_us']:8.1f} us   mean {out['mean_us']:8.1f} us")
        print(f"  parse median {out['parse_median_us']:.1f} us, verify median {out['verify_median_us']} us")
    return 0


if __name__ == "__main__":
    sys.exit(main())
