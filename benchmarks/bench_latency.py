"""From the last word to the first motion: the stages of streamed synthetic-user interactions, timed.

    python benchmarks/bench_latency.py [--seeds 10] [--first-seed 1] [--commands all|NAME,...] [--speed 1]
                                       [--no-batch] [--json]

For each of the 8 commands of :mod:`famhri_rt.appendix` (spoken as the paper's
per-command rows say them, :data:`SPOKEN`; ``swap`` as "swap the <a> and the
<b>") on each seed, in the simulation with the embedded agents:

1. **Streamed** (the figure): a synthetic user's recording is written and read
   back, its glasses frames are rendered before the clock starts (on a real
   system they come from the cameras), the robot frame arrives and its
   detections and features are computed, then the words and gaze are fed at
   their own timestamps on the wall clock (:func:`famhri_rt.interaction.stream.feed`):
   each target is fused and aligned as soon as its word is final. From the
   last word on, the pipeline's processing stages are timed (command agent,
   fusion, alignment, planning with the static and kinematic verification;
   hovers and answers excluded), then the plan is handed to the executor and
   the time to its first tick is taken (the first step's compilation, the
   pre-segment IK and swept-mesh check of its first segment, the tick itself);
   the run is then stopped through ``Executor.request_stop``.
2. **Whole sentence at once** (the reference, unless ``--no-batch``): the same
   seed in a fresh world, the recording handed over complete after the last
   word, with nothing prepared ahead.

Processing = the processing stages after the last word + the time to the first
tick (ms). Figures: medians and p99s per command and over all, the gain of
streaming (batch / streamed medians, same process), the alignment per call
(features computed when the robot frame arrived), the kinematic pass per
command; each also in units of ``pink.solve_ik`` (``benchmarks/speed_unit.py``),
measured at the start and the end of the run, with the load average.

``--json`` keys: ``kinematic_ms_median`` (per command), ``alignment_ms_median``,
``processing_ms_median``, ``processing_ms_p99``, plus ``batch_processing_ms_median``,
``first_tick_ms_median``, ``stages_ms_median``, ``per_command``, ``unit_us``,
``load``, ``failures``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parent))

from speed_unit import load_average, measure_unit  # noqa: E402

from famhri_rt.appendix import COMMANDS  # noqa: E402
from famhri_rt.evaluation.rows import TEMPLATES  # noqa: E402
from famhri_rt.evaluation.templates import Draw, Instance, Template, scene_for  # noqa: E402

#: Appendix command -> the row of the paper's table that says it (``swap`` has none: :data:`SWAP`).
SPOKEN: dict[str, str] = {"pick": "pick_named", "put_on_plate": "put_on_plate", "put_then_pour": "put_then_pour",
                          "put_this_there": "put_this_there_named", "two_on_one_plate": "two_on_one_plate",
                          "one_on_each_plate": "one_on_each_plate", "lift_and_turn": "lift_and_turn_named"}


def _swap(d: Draw) -> Instance:
    a, b = d.ids("fruit", 2)
    na, nb = d.names(a, b)
    return Instance(f"swap the {na} and the {nb}", [a, b], [])  # not judged here


SWAP = Template("swap", "S3", "rule", "swap the <object1> and the <object2>", 0.0, None, _swap)
#: Stages counted after the last word (the pipeline's processing stages).
TIMED = ("command", "detection", "fusion", "alignment", "planning")


def template(command: str) -> Template:
    """The spoken template of an appendix command."""
    return SWAP if command == "swap" else TEMPLATES[SPOKEN[command]]


@dataclass
class Case:
    """One streamed interaction's figures (ms) and, when run, its batch reference."""

    command: str
    seed: int
    ok: bool
    processing_ms: float = float("nan")
    first_tick_ms: float = float("nan")
    kinematic_ms: float = float("nan")
    stages_ms: dict[str, float] = field(default_factory=dict)
    alignment_calls_ms: list[float] = field(default_factory=list)
    ahead_ms: float = 0.0
    batch_ms: float | None = None
    failure: str | None = None


def _first_tick_ms(cell: Any, plan: Any) -> float:
    """Hand ``plan`` to the cell's executor; ms until its first tick, after which the run is stopped."""
    ex = cell.executor
    t0 = time.perf_counter()
    seen: list[float] = []

    def hook(_k: int) -> None:
        if not seen:
            seen.append(time.perf_counter())
            ex.request_stop("bench_latency: first motion reached")

    ex.on_tick.append(hook)
    try:
        cell.execute(plan)
    finally:
        ex.on_tick.remove(hook)
    return (seen[0] - t0) * 1e3 if seen else float("nan")


def _processing(stages: list[Any]) -> tuple[float, dict[str, float]]:
    per: dict[str, float] = {}
    for s in stages:
        if s.name in TIMED:
            per[s.name] = per.get(s.name, 0.0) + s.ms
    return sum(per.values()), per


def run_case(command: str, seed: int, agents: Any, speed: float, batch: bool) -> Case:
    """Stream one interaction (and, with ``batch``, run its whole-sentence reference)."""
    from famhri_rt.interaction.stream import InteractionStream, feed
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.user.options import UserOptions
    from famhri_rt.sim.world import build_world
    from famhri_rt.trial import TrialSpec, spans_for, stage

    t = template(command)
    inst = t.instance(scene_for(t.scenario, seed), seed)
    spec = TrialSpec(t.scenario, seed, inst.say, inst.looks, inst.expect, user_seed=seed, execute=False)
    spans = spans_for(agents.command, spec.say, len(spec.looks))
    case = Case(command, seed, False)
    with tempfile.TemporaryDirectory(prefix="famhri-latency-") as tmp:
        world = build_world(t.scenario, seed)
        s = stage(world, SimChannels(world), spec, spans, UserOptions(), agents, seed, Path(tmp) / "stream")
        try:
            for ref in _window_frames(s.rec):  # rendered before the clock starts: the cameras' work
                s.frames.frame_at(ref)
            stream = InteractionStream(s.interaction, s.frames, calibration_final=True)
            stream.robot_frame(s.cell.frame())
            fed = feed(stream, s.rec, speed)
            out = fed.outcome
            case.ahead_ms = sum(st.ms for st in stream.ahead)
            case.alignment_calls_ms = [st.ms for st in stream.ahead + out.stages if st.name == "alignment"
                                       and st.ms > 0.05]  # memo hits (a lookup) are not calls
            if out.failure is not None or out.plan_outcome is None or out.plan_outcome.typed is None:
                case.failure = f"{out.failure_stage}: {out.failure}"
                return case
            case.processing_ms, case.stages_ms = _processing(out.stages)
            case.kinematic_ms = out.plan_outcome.kinematic_ms
            case.first_tick_ms = _first_tick_ms(s.cell, out.plan_outcome.typed)
            case.stages_ms["first_tick"] = case.first_tick_ms
            case.processing_ms += case.first_tick_ms
            case.ok = True
        finally:
            s.frames.close()
        if batch:
            case.batch_ms = _batch_ms(t.scenario, seed, spec, spans, agents, Path(tmp) / "batch")
    return case


def _window_frames(rec: Any) -> list[int]:
    """Gaze row times (us) of the speech: every frame a window may be reconstructed into."""
    t0, t1 = rec.words[0].start_s * 1e6, rec.words[-1].end_s * 1e6
    return [int(x) for x in rec.gaze.t_us if t0 <= x <= t1]


def _batch_ms(scenario: str, seed: int, spec: Any, spans: Any, agents: Any, folder: Path) -> float | None:
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.user.options import UserOptions
    from famhri_rt.sim.world import build_world
    from famhri_rt.trial import stage

    world = build_world(scenario, seed)
    s = stage(world, SimChannels(world), spec, spans, UserOptions(), agents, seed, folder)
    try:
        for ref in _window_frames(s.rec):
            s.frames.frame_at(ref)
        frame = s.cell.frame()  # the robot frame arrives; nothing is computed on it ahead
        s.cell.frame = lambda: frame  # type: ignore[method-assign]
        out = s.interaction.run(s.rec, s.frames)
        if out.plan_outcome is None or out.plan_outcome.typed is None:
            return None
        ms, _ = _processing(out.stages)
        robot_view = sum(st.ms for st in out.stages if st.name == "robot_view")  # done at the last word here
        return ms + robot_view + _first_tick_ms(s.cell, out.plan_outcome.typed)
    finally:
        s.frames.close()


def _median(xs: list[float]) -> float:
    return statistics.median(xs) if xs else float("nan")


def _p99(xs: list[float]) -> float:
    if not xs:
        return float("nan")
    ys = sorted(xs)
    return ys[min(len(ys) - 1, int(round(0.99 * (len(ys) - 1))))]


def summarise(cases: list[Case], unit_us: float) -> dict[str, Any]:
    """The figures of the run (see the module docstring)."""
    ok = [c for c in cases if c.ok]
    per: dict[str, Any] = {}
    for cmd in dict.fromkeys(c.command for c in cases):
        mine = [c for c in ok if c.command == cmd]
        b = [c.batch_ms for c in mine if c.batch_ms is not None]
        per[cmd] = {"cases": sum(c.command == cmd for c in cases), "ok": len(mine),
                    "processing_ms_median": _median([c.processing_ms for c in mine]),
                    "processing_ms_p99": _p99([c.processing_ms for c in mine]),
                    "kinematic_ms_median": _median([c.kinematic_ms for c in mine]),
                    "batch_processing_ms_median": _median(b) if b else None}
    names = sorted({k for c in ok for k in c.stages_ms})
    align = [x for c in ok for x in c.alignment_calls_ms]
    batch = [c.batch_ms for c in ok if c.batch_ms is not None]
    proc = [c.processing_ms for c in ok]
    return {
        "kinematic_ms_median": {k: v["kinematic_ms_median"] for k, v in per.items()},
        "alignment_ms_median": _median(align), "alignment_ms_p99": _p99(align),
        "processing_ms_median": _median(proc), "processing_ms_p99": _p99(proc),
        "batch_processing_ms_median": _median(batch) if batch else None,
        "first_tick_ms_median": _median([c.first_tick_ms for c in ok]),
        "stages_ms_median": {n: _median([c.stages_ms.get(n, 0.0) for c in ok]) for n in names},
        "ahead_ms_median": _median([c.ahead_ms for c in ok]),
        "per_command": per, "unit_us": unit_us,
        "failures": [{"command": c.command, "seed": c.seed, "failure": c.failure} for c in cases if not c.ok],
    }


def _u(ms: float | None, unit_us: float) -> str:
    if ms is None or ms != ms:
        return "-"
    return f"{ms:8.1f} ms {ms * 1e3 / unit_us:7.0f} u"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--commands", default="all", help="all, or appendix commands separated by commas")
    ap.add_argument("--speed", type=float, default=1.0, help="wall-clock pacing of the recording (0: none)")
    ap.add_argument("--no-batch", action="store_true", help="skip the whole-sentence reference")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    commands = list(COMMANDS) if args.commands == "all" else args.commands.split(",")
    unknown = [c for c in commands if c not in COMMANDS]
    if unknown:
        print(f"bench_latency: unknown command(s) {', '.join(unknown)}; known: {', '.join(COMMANDS)}", file=sys.stderr)
        return 2
    from famhri_rt.trial import Agents

    unit0 = measure_unit()
    agents = Agents("embedded")
    cases: list[Case] = []
    total = len(commands) * args.seeds
    for cmd in commands:
        for seed in range(args.first_seed, args.first_seed + args.seeds):
            c = run_case(cmd, seed, agents, args.speed, not args.no_batch)
            cases.append(c)
            print(f"[{len(cases)}/{total}] {cmd} seed {seed}: " + (f"{c.processing_ms:.1f} ms" if c.ok else
                                                                   f"FAILED {c.failure}"), file=sys.stderr)
    unit1 = measure_unit()
    unit_us = (unit0.median_ms + unit1.median_ms) / 2 * 1e3
    out = summarise(cases, unit_us)
    out["unit_us_start_end"] = [unit0.median_ms * 1e3, unit1.median_ms * 1e3]
    out["load"] = list(load_average())
    if args.json:
        print(json.dumps(out, indent=1, default=float))
        return 0
    print(f"last word -> first motion, streamed, {len(cases) - len(out['failures'])}/{len(cases)} cases "
          f"(unit pink.solve_ik = {unit_us:.0f} us; load {out['load'][0]:.1f})")
    print(f"  processing   median {_u(out['processing_ms_median'], unit_us)}   p99 {_u(out['processing_ms_p99'], unit_us)}")
    b = out["batch_processing_ms_median"]
    if b:
        print(f"  whole sentence at once: median {_u(b, unit_us)}  (x{b / out['processing_ms_median']:.2f} the streamed)")
    print(f"  alignment per call median {_u(out['alignment_ms_median'], unit_us)}   p99 {_u(out['alignment_ms_p99'], unit_us)}")
    for n, v in out["stages_ms_median"].items():
        print(f"  stage {n:<11} median {_u(v, unit_us)}")
    for cmd, v in out["per_command"].items():
        print(f"  {cmd:<18} {v['ok']}/{v['cases']}  processing {_u(v['processing_ms_median'], unit_us)}  "
              f"kinematic {_u(v['kinematic_ms_median'], unit_us)}")
    for f in out["failures"]:
        print(f"  failed: {f['command']} seed {f['seed']}: {f['failure']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
