"""Run many trials of the evaluation: in this process, over worker processes, or as Ray tasks.

A :class:`Job` names a template (:data:`~.rows.TEMPLATES`), a seed (scene, the
instance's random choices and the synthetic user all follow it), the ablation
and the backend. :func:`run_job` builds the instance in the seed's scene,
runs :func:`famhri_rt.trial.run_trial` and reduces the result to a small dict
(:func:`reduce`; times in s and ms as named) that pickles cheaply. A trial
never raises: an exception becomes a failure at stage ``error``. When the
ablation's command agent lists other targets than the user means, the trial
fails at stage ``command`` without running (the user could not be staged).

:func:`run_jobs`: ``jobs`` worker processes (``forkserver`` context), each
building its agents once (the embedded model loads in about 5 s), or, with
Ray, one Ray task per trial (workers keep their agents between tasks), through
the shared runner :mod:`famhri_rt.parallel`. Progress goes to stderr.
Failed trials' episodes are moved into ``episodes`` when given.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")

Result = dict[str, Any]


@dataclass(frozen=True)
class Job:
    """One trial to run: template key, seed, ablation, backend, and where failed episodes go (or ``None``)."""

    key: str
    seed: int
    ablation: str = "full"
    backend: str = "embedded"
    episodes: str | None = None


_AGENTS: dict[tuple[str, str], Any] = {}


def agents_for(ablation: str, backend: str) -> Any:
    """This process's agents for ``ablation`` and ``backend``, built once."""
    from .ablation import make_agents

    if (ablation, backend) not in _AGENTS:
        _AGENTS[(ablation, backend)] = make_agents(ablation, backend)
    return _AGENTS[(ablation, backend)]


def reduce(result: Any) -> Result:
    """The small dict of one :class:`~famhri_rt.trial.TrialResult` (s, ms)."""
    o = result.outcome
    plan = o.plan_outcome
    return {"success": bool(result.success), "interaction_time_s": round(o.interaction_time_s(), 3),
            "speech_s": round(o.speech_s[1] - o.speech_s[0], 3), "processing_ms": round(o.processing_ms, 2),
            "stage_ms": {k: round(v, 2) for k, v in o.stage_ms().items()},
            "kinematic_ms": round(plan.kinematic_ms, 2) if plan else 0.0,
            "execution_s": round(o.execution.duration_s, 3) if o.execution else 0.0,
            "hover_s": round(o.hover_s, 3), "confirmations": len(o.confirmations), "repeated": result.repeated, "referred": o.referred,
            "failure": o.failure, "failure_stage": o.failure_stage,
            "effects": [v for v in result.verdicts if not v["held"]]}


def _mismatch(agents: Any, say: str, n_looks: int) -> str | None:
    from famhri_rt.agents import request_of
    from famhri_rt.agents.text_words import words_from_text

    out = agents.command.analyse(request_of(words_from_text(say)))
    n = len(out.analysis.distinct()) if out.analysis is not None else 0
    return None if n == n_looks else f"the command agent found {n} target(s); the user meant {n_looks}"


def run_job(job: Job, agents: Any | None = None) -> Result:
    """Run one trial and reduce it (see the module docstring)."""
    from famhri_rt.trial import TrialSpec, run_trial

    from .rows import TEMPLATES
    from .templates import scene_for

    t0 = time.perf_counter()
    t = TEMPLATES[job.key]
    out: Result = {"key": job.key, "scenario": t.scenario, "style": t.style, "seed": job.seed, "ablation": job.ablation}
    try:
        agents = agents or agents_for(job.ablation, job.backend)
        inst = t.instance(scene_for(t.scenario, job.seed), job.seed)
        out.update(say=inst.say, looks=[lk if isinstance(lk, str) else list(lk) for lk in inst.looks])
        why = _mismatch(agents, inst.say, len(inst.looks))
        if why is not None:
            out.update(success=False, failure_stage="command", failure=why)
            return out
        spec = TrialSpec(t.scenario, job.seed, inst.say, inst.looks, inst.expect, user_seed=job.seed)
        with tempfile.TemporaryDirectory(prefix="famhri-eval-") as tmp:
            result = run_trial(spec, agents, out_dir=tmp if job.episodes else None)
            out.update(reduce(result))
            if job.episodes and result.episode is not None and not result.success:
                dst = Path(job.episodes) / f"{job.key}_{job.ablation}_seed{job.seed}"
                shutil.rmtree(dst, ignore_errors=True)
                dst.parent.mkdir(parents=True, exist_ok=True)
                shutil.move(str(result.episode), dst)
                out["episode"] = str(dst)
    except Exception as exc:  # one broken trial must not end the campaign
        out.update(success=False, failure_stage="error", failure=f"{type(exc).__name__}: {exc}")
    out["wall_s"] = round(time.perf_counter() - t0, 2)
    return out


def _warm(ablation: str, backend: str) -> None:
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    agents_for(ablation, backend)


def _describe(r: Result) -> str:
    return f"{r['key']} seed {r['seed']}: {'ok' if r.get('success') else r.get('failure_stage')}"


def run_jobs(jobs: Iterable[Job], n_jobs: int = 1, ray_address: str | None = None, use_ray: bool = False,
             progress: bool = True) -> list[Result]:
    """Every job's result, in the order of ``jobs`` (see the module docstring); ``RuntimeError`` without ray."""
    from famhri_rt.parallel import progress_printer, run_tasks

    todo = list(jobs)
    if not todo:
        return []
    tick = progress_printer(len(todo), _describe, "trial", lambda r: bool(r.get("success"))) if progress else None
    a = todo[0]
    return run_tasks(run_job, todo, jobs=n_jobs, use_ray=use_ray, ray_address=ray_address, warm=_warm,
                     warm_args=(a.ablation, a.backend), on_result=tick)
