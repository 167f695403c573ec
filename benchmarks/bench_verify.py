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
"""

from __future__ import annotations

import argparse
import gc
import json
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


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=2000)
    p.add_argument("--warmup", type=int, default=200)
    p.add_argument("--paper", action="store_true", help="the plan in the paper's one-key shape")
    p.add_argument("--broken", action="store_true", help="an error in every fifth step")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    args = p.parse_args(argv)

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
