"""The two language agents on the labelled command sets, beside the paper's command-processing ablation.

    python benchmarks/bench_agents.py [--set FILE ...] [--frozen FILE] [--json] [--no-kinematic] [--backend embedded]

Sets (JSONL, :class:`famhri_rt.agents.evaluation.LabelledCommand`): by default the
project set ``benchmarks/agents/commands.jsonl`` and the frozen set
``benchmarks/agents/frozen.jsonl``; ``--set`` replaces the project set (several
files are pooled) and then only the sets named run (add ``--frozen FILE`` for a
frozen set too).

Per command: the scenario/seed scene is built once (cached); the command agent
analyses the labelled words (``request_of(words)``) and the analysis is scored
against the labelled targets (:func:`~famhri_rt.agents.evaluation.score_targets`).
When the analysis has as many distinct targets as the label, the planning agent
(kinematic pass on unless ``--no-kinematic``) plans with the label's referred
objects (:func:`~famhri_rt.agents.evaluation.referred_of`) and the plan's
intended effects are scored (:func:`~famhri_rt.agents.evaluation.score_effects`);
otherwise no plan is made. A command is right when both scores hold.

Prints: the share right, rule | fuzzy, for the project set and the frozen set,
beside the paper's rows (full method 0.98 | 0.91; keyword trigger 0.94 | 0;
fixed window N=3 0.81 | 0.79; behaviour tree 0.94 | 0); latency per command
(ms, median and p99) of the command agent, of the planning agent without the
kinematic pass (``PlanOutcome.latency_ms - kinematic_ms``) and of the kinematic
pass; the backend's model load time (s, ``model_load_s`` when it has one); the
CPU load average; every wrong command with its reason. ``--json`` prints one
object instead (keys in :func:`summary`). Progress goes to stderr.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

from famhri_rt.agents import CommandAgent, PlanningAgent, PlanRequest, make_backend, request_of  # noqa: E402
from famhri_rt.agents.evaluation import (LabelledCommand, describe_targets, load_set, referred_of, score_effects,  # noqa: E402
                                         score_targets)
from famhri_rt.dsl.scene import Scene  # noqa: E402

HERE = Path(__file__).resolve().parent
PROJECT_SET = HERE / "agents" / "commands.jsonl"
FROZEN_SET = HERE / "agents" / "frozen.jsonl"

#: The paper's ablation of command processing: share right, (rule-based, fuzzy).
PAPER: dict[str, tuple[float, float]] = {
    "full method (paper)": (0.98, 0.91),
    "keyword trigger": (0.94, 0.0),
    "fixed window N=3": (0.81, 0.79),
    "behaviour tree": (0.94, 0.0),
}
#: The paper's GPT-4o latency per call (ms): command processing and planning, low-high.
PAPER_MS = {"command": (1353, 2202), "plan": (1281, 1997)}


@dataclass
class Result:
    """One command's outcome: right or not, where it went wrong, and the times (ms)."""

    set: str
    text: str
    scenario: str
    seed: int
    style: str
    row: str | None
    right: bool
    stage: str  # "ok", "command" (no analysis), "targets", "count" (no plan made), "plan", "effects", "error"
    reason: str
    command_ms: float | None = None
    plan_ms: float | None = None
    kinematic_ms: float | None = None
    plan_calls: int | None = None


class SceneCache:
    """The simulated scene of each (scenario, seed), built once."""

    def __init__(self) -> None:
        self._scenes: dict[tuple[str, int], Scene] = {}

    def get(self, scenario: str, seed: int) -> Scene:
        """The scene the robot camera exports for ``scenario`` and ``seed``."""
        key = (scenario, seed)
        if key not in self._scenes:
            from famhri_rt.sim.executor_channels import SimChannels
            from famhri_rt.sim.world import build_world

            self._scenes[key] = SimChannels(build_world(scenario, seed)).latest()
        return self._scenes[key]


def run_one(label: LabelledCommand, set_name: str, commands: CommandAgent, planner: PlanningAgent, scenes: SceneCache) -> Result:
    """Analyse, plan and score one labelled command."""
    r = Result(set_name, label.text, label.scenario, label.seed, label.style, label.row, False, "ok", "")
    try:
        scene = scenes.get(label.scenario, label.seed)
        outcome = commands.analyse(request_of(label.words))
        r.command_ms = outcome.latency_ms
        if outcome.analysis is None:
            r.stage, r.reason = "command", outcome.error or "no analysis"
            return r
        ok_t, why_t = score_targets(label, outcome.analysis)
        if len(outcome.analysis.distinct()) != len(label.distinct()):
            r.stage, r.reason = "count", (f"{len(outcome.analysis.distinct())} distinct targets, labelled {len(label.distinct())}: "
                                          f"got {describe_targets(outcome.analysis)}")
            return r
        plan = planner.plan(PlanRequest(text=label.text, analysis=outcome.analysis, referred=referred_of(label), scene=scene))
        r.plan_ms, r.kinematic_ms, r.plan_calls = plan.latency_ms - plan.kinematic_ms, plan.kinematic_ms, plan.attempts
        if not ok_t:
            r.stage, r.reason = "targets", why_t
            return r
        if not plan.verified:
            last = "; ".join(f"{d.get('code')} {d.get('message')}" for d in plan.diagnostics[:3])
            r.stage, r.reason = "plan", f"{plan.failure or 'not verified'} after {plan.attempts} calls: {last}"
            return r
        ok_e, why_e = score_effects(label, plan.plan, scene)
        r.right, r.stage, r.reason = ok_e, "ok" if ok_e else "effects", why_e
    except Exception as exc:  # a backend under development must not stop the run; the failure is listed
        r.stage, r.reason = "error", f"{type(exc).__name__}: {exc}"
    return r


def _progress(total: int) -> Any:
    try:
        from tqdm import tqdm

        return tqdm(total=total, file=sys.stderr, unit="cmd", leave=False)
    except ImportError:
        return None


def run_all(sets: Sequence[tuple[str, list[LabelledCommand]]], backend_name: str, kinematic: bool) -> tuple[list[Result], Any]:
    """Every command of every set through one backend; returns the results and the backend."""
    backend = make_backend(backend_name)
    commands, planner = CommandAgent(backend), PlanningAgent(backend, kinematic=kinematic)
    scenes = SceneCache()
    jobs = [(name, label) for name, labels in sets for label in labels]
    bar = _progress(len(jobs))
    out = []
    t0 = time.perf_counter()
    for k, (name, label) in enumerate(jobs, 1):
        out.append(run_one(label, name, commands, planner, scenes))
        if bar is not None:
            bar.update(1)
        else:
            print(f"\r[{k}/{len(jobs)} {time.perf_counter() - t0:.0f}s]", end="", file=sys.stderr, flush=True)
    if bar is not None:
        bar.close()
    else:
        print(file=sys.stderr)
    return out, backend


def _share(results: Iterable[Result], style: str) -> float | None:
    rs = [r for r in results if r.style == style]
    return sum(r.right for r in rs) / len(rs) if rs else None


def _stats(values: Iterable[float | None]) -> tuple[float | None, float | None]:
    v = [x for x in values if x is not None]
    if not v:
        return None, None
    return float(np.median(v)), float(np.percentile(v, 99))


def _counts(results: Sequence[Result]) -> dict[str, int]:
    return {"rule": sum(r.style == "rule" for r in results), "fuzzy": sum(r.style == "fuzzy" for r in results),
            "rule_right": sum(r.right for r in results if r.style == "rule"),
            "fuzzy_right": sum(r.right for r in results if r.style == "fuzzy")}


def summary(results: Sequence[Result], backend: Any, backend_name: str, kinematic: bool) -> dict[str, Any]:
    """The figures: accuracies (share right, ``None`` without commands of that style), latencies (ms), counts, failures."""
    project = [r for r in results if r.set == "project"]
    frozen = [r for r in results if r.set == "frozen"]
    cmd = _stats(r.command_ms for r in results)
    plan = _stats(r.plan_ms for r in results)
    kin = _stats(r.kinematic_ms for r in results) if kinematic else (None, None)
    load = getattr(backend, "model_load_s", None)
    return {
        "backend": backend_name, "kinematic": kinematic,
        "rule_accuracy": _share(project, "rule"), "fuzzy_accuracy": _share(project, "fuzzy"),
        "frozen_rule_accuracy": _share(frozen, "rule"), "frozen_fuzzy_accuracy": _share(frozen, "fuzzy"),
        "command_ms_median": cmd[0], "command_ms_p99": cmd[1],
        "plan_ms_median": plan[0], "plan_ms_p99": plan[1],
        "kinematic_ms_median": kin[0], "kinematic_ms_p99": kin[1],
        "model_load_s": float(load) if load is not None else None,
        "counts": {"project": _counts(project), "frozen": _counts(frozen), "plans_made": sum(r.plan_ms is not None for r in results)},
        "failures": [asdict(r) for r in results if not r.right],
        "loadavg": list(os.getloadavg()), "cpus": os.cpu_count(),
        "paper": {k: {"rule": v[0], "fuzzy": v[1]} for k, v in PAPER.items()},
    }


def _f(x: float | None, fmt: str = ".2f") -> str:
    return "-" if x is None else format(x, fmt)


def print_table(s: dict[str, Any]) -> None:
    """The human-readable report of :func:`summary`."""
    c = s["counts"]
    print(f"command processing, share right ({s['backend']} backend, kinematic pass {'on' if s['kinematic'] else 'off'})")
    print(f"{'':26s} {'rule':>5s} | {'fuzzy':<5s}  commands")
    for name, key, rk, fk in (("project set", "project", "rule_accuracy", "fuzzy_accuracy"),
                              ("frozen set", "frozen", "frozen_rule_accuracy", "frozen_fuzzy_accuracy")):
        n = c[key]
        if n["rule"] + n["fuzzy"]:
            print(f"{name:26s} {_f(s[rk]):>5s} | {_f(s[fk]):<5s}  {n['rule_right']}/{n['rule']} rule, {n['fuzzy_right']}/{n['fuzzy']} fuzzy")
    for name, (r, f) in PAPER.items():
        print(f"{name:26s} {r:>5.2f} | {f:<5.2f}")
    print("latency per command (ms)         median      p99")
    print(f"  command agent              {_f(s['command_ms_median'], '9.1f')} {_f(s['command_ms_p99'], '9.1f')}"
          f"   (paper, GPT-4o: {PAPER_MS['command'][0]}-{PAPER_MS['command'][1]})")
    print(f"  planning agent, no kinematic{_f(s['plan_ms_median'], '8.1f')} {_f(s['plan_ms_p99'], '9.1f')}"
          f"   (paper, GPT-4o: {PAPER_MS['plan'][0]}-{PAPER_MS['plan'][1]})")
    print(f"  kinematic pass             {_f(s['kinematic_ms_median'], '9.1f')} {_f(s['kinematic_ms_p99'], '9.1f')}")
    print(f"model load {_f(s['model_load_s'], '.2f')} s; {c['plans_made']} plans made; "
          f"load average {' '.join(f'{x:.2f}' for x in s['loadavg'])} on {s['cpus']} CPUs")
    fails = s["failures"]
    print(f"wrong commands: {len(fails)}")
    for r in fails:
        print(f"  [{r['set']}] {r['scenario']} seed {r['seed']} {r['style']} {r['row'] or '-'}: {r['text']!r}\n"
              f"      {r['stage']}: {r['reason']}")


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark; 0 unless a set cannot be read (exit 2)."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--set", dest="sets", type=Path, action="append", help="project set file(s), JSONL (default: agents/commands.jsonl)")
    ap.add_argument("--frozen", type=Path, help="frozen set file (default: agents/frozen.jsonl unless --set is given)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--no-kinematic", action="store_true", help="plan without the kinematic pass (FAM401-404)")
    ap.add_argument("--backend", default="embedded", help="language backend (embedded, openai, replay)")
    args = ap.parse_args(argv)
    project_files = args.sets or [PROJECT_SET]
    frozen_file = args.frozen if args.frozen is not None else (None if args.sets else FROZEN_SET)
    try:
        sets = [("project", [label for p in project_files for label in load_set(p)])]
        if frozen_file is not None:
            sets.append(("frozen", load_set(frozen_file)))
    except (OSError, ValueError) as exc:
        print(f"bench_agents: {exc}", file=sys.stderr)
        return 2
    kinematic = not args.no_kinematic
    results, backend = run_all(sets, args.backend, kinematic)
    s = summary(results, backend, args.backend, kinematic)
    if args.json:
        print(json.dumps(s))
    else:
        print_table(s)
    return 0


if __name__ == "__main__":
    sys.exit(main())
