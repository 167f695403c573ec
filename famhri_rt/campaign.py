"""Run one appendix command on one seed of the simulated Panda and judge it.

Used by ``benchmarks/eval_skills.py`` (the 20-seed campaign) and the test
suite's fast subset. A trial passes when the plan verifies, runs to the end
without a fault (so no commanded limit was broken and no unplanned contact
happened), every intended effect holds, and the RMS tracking error is under
``rms_limit_mm``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

from famhri_rt.appendix import COMMANDS
from famhri_rt.dsl.analysis import analyse
from famhri_rt.effects import intended_effects
from famhri_rt.executor.config import ExecutorConfig
from famhri_rt.executor.executor import Executor
from famhri_rt.skills.reachability import ReachabilityCheck

RMS_LIMIT_MM = 3.0


@dataclass
class Trial:
    """Outcome of one command on one seed."""

    command: str
    seed: int
    verified: bool
    completed: bool
    effects: list[dict[str, object]] = field(default_factory=list)
    faults: list[dict[str, object]] = field(default_factory=list)
    metrics: dict[str, float] = field(default_factory=dict)
    diagnostics: list[str] = field(default_factory=list)

    @property
    def success(self) -> bool:
        """Verified, completed without fault, every effect held, tracking RMS under the limit."""
        return (self.verified and self.completed and not self.faults and all(e["held"] for e in self.effects)
                and self.metrics.get("tracking_rms_mm", 0.0) < RMS_LIMIT_MM)


def run_trial(command: str, seed: int, config: ExecutorConfig | None = None) -> Trial:
    """Build the command's scenario for ``seed``, verify and execute its plan, judge the effects."""
    from famhri_rt.sim.backend import MujocoPanda
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.judge import Judge
    from famhri_rt.sim.world import build_world

    cfg = config or ExecutorConfig()
    scenario, build = COMMANDS[command]
    world = build_world(scenario, seed)
    channels = SimChannels(world)
    scene = channels.latest()
    text = json.dumps(build(scene))
    result = analyse(text, scene, extra_checks=[ReachabilityCheck(cfg.skills)])
    trial = Trial(command, seed, result.ok, False, diagnostics=[f"{d.code} {d.message}" for d in result.diagnostics])
    if not result.ok or result.plan is None:
        return trial
    judge = Judge(world)
    executor = Executor(MujocoPanda(world), channels, channels, channels, cfg)
    run = executor.run(result.plan)
    trial.completed = run.completed
    trial.faults = [f.to_json() for f in run.faults]
    seg = executor.segment
    if trial.faults and seg is not None:  # where the run stopped: the plan's step and the segment
        trial.faults[0]["step"], trial.faults[0]["segment"] = int(seg.step), seg.name
    if executor.unplanned_contact and trial.faults:
        trial.faults[-1]["contact"] = list(executor.unplanned_contact)
    trial.effects = [v.to_json() for v in judge.judge(intended_effects(result.plan, scene, cfg.skills.geometry),
                                                      completed=run.completed)]
    trial.metrics = {k: v for k, v in run.metrics.items() if v is not None}
    return trial
