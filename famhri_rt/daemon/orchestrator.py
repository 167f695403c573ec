"""The daemon's orchestrator: one interaction or plan at a time on the arm, its state, questions and stops.

States (``GET /status``): ``stopped`` (e-stopped, until a reset), ``confirming``
(a question waits for its answer), ``executing`` (a plan runs on the arm),
``interacting`` (an interaction runs its other stages), ``idle``.

- An interaction runs in its own thread through the one pipeline
  (:func:`famhri_rt.trial.run_trial` with a :class:`~famhri_rt.trial.Robot`
  on the daemon's arm): the synthetic user speaks and looks in the cell's
  world (:class:`~.cell.Interactions`), the pipeline fuses, aligns, confirms,
  plans and executes on the loop. A cell without interactions (the Franka,
  which has no robot camera) refuses them (409, the cell's reason).
  Answers come from the synthetic user, or, with ``answers: "api"``, from
  ``POST /interactions/{id}/confirm`` (:class:`ApiConfirmer`; 30 s without
  an answer counts as no). Its episode goes to the episodes folder.
- A plan (``POST /plans``) is linted against the cell's scene now
  (:func:`famhri_rt.dsl.analysis.analyse`, kinematic pass included, with the
  cell's extra checks) and, if it verifies, runs in its own thread; its
  effects are judged where the cell has a judge.
- E-stop, cancel and shutdown all post a stop request to the loop
  (:meth:`Arm.stop`, honoured within 2 ticks through
  ``Executor.request_stop``); a cancel or e-stop also ends the interaction at
  its next stage or question (:class:`Cancelled`).
- A run the robot aborted (FLT526: a reflex, a lost connection) leaves the
  daemon ``stopped`` as an e-stop does; ``POST /reset`` then has the loop
  recover the robot (:meth:`Arm.recover`) before anything runs again. Nothing
  retries a motion.
"""

from __future__ import annotations

import itertools
import json
import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from famhri_rt.interaction.outcome import Stage

from .arm import Arm, ArmError
from .events import EventBus
from .remote_cell import RemoteCell

#: Seconds a question waits for its answer through the API (then it counts as no).
QUESTION_TIMEOUT_S = 30.0


class Conflict(Exception):
    """The request cannot be served in the daemon's state (HTTP 409)."""


class NotFound(Exception):
    """No such interaction, run or episode (HTTP 404)."""


class Cancelled(Exception):
    """The interaction was cancelled or the arm e-stopped; raised at its next stage, plan or question."""


@dataclass
class Job:
    """One interaction or plan run: what was asked, where it stands, what came out."""

    id: str
    kind: str  # "interaction" | "run"
    request: dict[str, Any]
    state: str = "queued"
    done: bool = False
    result: dict[str, Any] | None = None
    error: str | None = None
    question: dict[str, Any] | None = None
    cancelled: bool = False
    stages: list[dict[str, Any]] = field(default_factory=list)
    _answer: threading.Event = field(default_factory=threading.Event, repr=False)
    _given: bool | None = field(default=None, repr=False)

    def check(self) -> None:
        """Raise :class:`Cancelled` once the job was cancelled."""
        if self.cancelled:
            raise Cancelled(self.id)

    def to_json(self, step: int | None = None) -> dict[str, Any]:
        """The job's public view (the interaction's ``famhri interact --json`` object once it ended; a run's
        report, or while it runs the step it is at)."""
        progress = {} if self.result or step is None else {"step": step, "steps_done": step}
        return {**(self.result or {}), "id": self.id, "state": self.state, "done": self.done, "question": self.question,
                "error": self.error, **({} if self.result else {"stages": self.stages}), **progress}


class ApiConfirmer:
    """A :class:`~famhri_rt.interaction.interfaces.Confirmer` answered through the API."""

    def __init__(self, job: Job, orchestrator: Orchestrator, timeout_s: float = QUESTION_TIMEOUT_S) -> None:
        self.job, self.orch, self.timeout_s = job, orchestrator, timeout_s

    def ask(self, question: str, object_id: str | None, timeout_s: float, target: int | None = None) -> bool | None:
        """Publish the question, wait for ``POST .../confirm`` (``QUESTION_TIMEOUT_S``); None when none came."""
        job = self.job
        job.check()
        job._answer.clear()
        job._given = None
        job.question = {"text": question, "object": object_id, "target": target}
        job.state = "confirming"
        self.orch.publish("question", {"interaction": job.id, **job.question})
        answered = job._answer.wait(self.timeout_s)
        job.question = None
        job.state = "running"
        job.check()
        self.orch.publish("answer", {"interaction": job.id, "object": object_id,
                                     "answer": job._given if answered else None})
        return job._given if answered else None


class TellingConfirmer:
    """The synthetic user's answers, each question and answer also published on the event stream."""

    def __init__(self, inner: Any, job: Job, orchestrator: Orchestrator) -> None:
        self.inner, self.job, self.orch = inner, job, orchestrator

    def ask(self, question: str, object_id: str | None, timeout_s: float, target: int | None = None) -> bool | None:
        """Ask the synthetic user (the cell's :meth:`~.cell.Interactions.confirmer`)."""
        self.job.check()
        self.orch.publish("question", {"interaction": self.job.id, "text": question, "object": object_id,
                                       "target": target})
        answer = self.inner.ask(question, object_id, timeout_s, target)
        self.orch.publish("answer", {"interaction": self.job.id, "object": object_id, "answer": answer})
        return answer


class Orchestrator:
    """See the module docstring."""

    def __init__(self, arm: Arm, agents: Any, episodes: Path, bus: EventBus) -> None:
        self.arm, self.agents, self.episodes, self.bus = arm, agents, Path(episodes), bus
        self.jobs: dict[str, Job] = {}
        self.current: Job | None = None
        self.estopped = False
        self.last_fault: dict[str, Any] | None = None
        self._ids = itertools.count(1)
        self._lock = threading.Lock()
        self._state = "idle"
        self.started = time.monotonic()

    # -- state -------------------------------------------------------------------------------

    @property
    def state(self) -> str:
        """``stopped``, ``confirming``, ``executing``, ``interacting`` or ``idle``."""
        if self.estopped or self.arm.aborted is not None:
            return "stopped"
        job = self.current
        if job is not None and job.question is not None:
            return "confirming"
        if self.arm.busy:
            return "executing"
        if job is not None and job.kind == "interaction":
            return "interacting"
        return "idle"

    def publish(self, kind: str, payload: dict[str, Any]) -> None:
        """Put an event on the stream, and a ``state`` event when the state changed."""
        self.bus.publish(kind, payload)
        self._state_changed()

    def _state_changed(self) -> None:
        s = self.state
        if s != self._state:
            self._state = s
            self.bus.publish("state", {"state": s, "interaction": self.current.id if self.current else None})

    def status(self) -> dict[str, Any]:
        """``GET /status``."""
        job = self.current
        return {"state": self.state, "estopped": self.estopped,
                "interaction": job.id if job is not None and job.kind == "interaction" else None,
                "run": job.id if job is not None and job.kind == "run" else None,
                **self.arm.cell.status(), "robot_abort": self.arm.aborted, "tick": self.arm.tick, "loop_alive": self.arm.alive,
                "loop_pid": self.arm.loop.pid, "pid": os.getpid(), "uptime_s": round(time.monotonic() - self.started, 3),
                "ticks": self.arm.stats.summary(), "last_fault": self.last_fault, "estops": self.arm.estops[-50:],
                "scheduling": self.arm.info.get("scheduling"), "lost_tick_rows": self.arm.lost_rows}

    # -- starting work -----------------------------------------------------------------------

    def _refuse_if_busy(self) -> None:
        """:class:`Conflict` when the arm is e-stopped, its loop is gone, or other work runs."""
        if self.estopped:
            raise Conflict("the arm is e-stopped: POST /reset first")
        if self.arm.aborted is not None:
            raise Conflict(f"the robot aborted the last motion ({self.arm.aborted}): POST /reset recovers it")
        if not self.arm.alive:
            raise Conflict("the control loop is not running")
        job = self.current
        if job is not None or self.arm.busy:
            raise Conflict(f"busy with {job.kind} {job.id}" if job is not None else "busy with a plan")

    def _claim(self, kind: str, request: dict[str, Any]) -> Job:
        with self._lock:
            self._refuse_if_busy()
            prefix = "i" if kind == "interaction" else "r"
            job = Job(f"{prefix}{next(self._ids)}", kind, request)
            self.jobs[job.id] = job
            self.current = job
        return job

    def start_interaction(self, request: dict[str, Any]) -> Job:
        """Start one interaction (a synthetic user's ``say``/``look``, or an episode's recorded command)."""
        if self.arm.cell.interactions is None:
            raise Conflict(self.arm.cell.no_interactions)
        spec = self._trial_spec(request)
        job = self._claim("interaction", request)
        threading.Thread(target=self._interact, args=(job, spec), name=f"interaction-{job.id}", daemon=True).start()
        self.publish("interaction", {"id": job.id, "started": True, "say": spec.say})
        return job

    def _trial_spec(self, request: dict[str, Any]) -> Any:
        """The trial of a request; ``ValueError`` naming the field for a look the scene does not have."""
        from famhri_rt.trial import TrialSpec, check_looks, parse_look

        cell = self.arm.cell.interactions
        if request.get("recording"):
            from famhri_rt.replay.episode_files import load_episode

            ep = load_episode(request["recording"])
            if (ep.scenario, ep.seed) != (cell.scenario, cell.seed):
                raise Conflict(f"the episode ran in {ep.scenario} seed {ep.seed}; the daemon's scene is "
                               f"{cell.scenario} seed {cell.seed} (POST /scene/reset first)")
            say, looks = str(ep.user["say"]), [x if isinstance(x, str) else tuple(x) for x in ep.user["looks"]]
            user_seed = int(ep.user.get("user_seed", 0) or 0)
        else:
            say, user_seed = request["say"], int(request.get("user_seed", 0))
            looks = []
            for k, text in enumerate(request["look"]):
                try:
                    looks.append(parse_look(text))
                except ValueError as exc:
                    raise ValueError(f"look.{k}: {exc}") from None
        if not looks:
            raise ValueError("look: give one look per target of the command")
        check_looks(looks, cell.object_ids())
        return TrialSpec(cell.scenario, cell.seed, say, looks, user_seed=user_seed)

    def _interact(self, job: Job, spec: Any) -> None:
        from famhri_rt.trial import Robot, run_trial

        job.state = "running"
        api = job.request.get("answers") == "api"

        def stage(s: Stage) -> None:
            item = {"name": s.name, "ms": round(s.ms, 2), **({"target": s.target} if s.target is not None else {})}
            job.stages.append(item)
            self.publish("stage", {"interaction": job.id, **item})
            job.check()

        cell = self.arm.cell.interactions
        confirmer = ApiConfirmer(job, self) if api else TellingConfirmer(cell.confirmer(spec.looks), job, self)
        name = f"{time.strftime('%Y%m%dT%H%M%S')}_{job.id}_{spec.scenario}_seed{spec.seed}"
        robot = Robot(world=cell.world, sync=cell.sync, confirmer=confirmer, on_stage=stage, episode=name,
                      cell=lambda frames: RemoteCell(self.arm, frames, check=job.check, on_run=self._ran))
        try:
            result = run_trial(spec, self.agents, out_dir=self.episodes, robot=robot)
            job.result = result.to_json()
            job.state = "done"
        except Cancelled:
            job.state = "cancelled"
        except (ValueError, ArmError) as exc:
            job.state, job.error = "failed", str(exc)
        except Exception as exc:  # a broken part must not take the daemon down: report it
            job.state, job.error = "failed", f"{type(exc).__name__}: {exc}"
        finally:
            self._end(job)

    def submit_plan(self, text: str) -> dict[str, Any]:
        """Lint ``text`` against the cell's scene now; run it when it verifies (``POST /plans``)."""
        from famhri_rt.dsl.analysis import analyse

        self._refuse_if_busy()  # before linting; checked again when the run is claimed
        cell = self.arm.cell
        scene = cell.plan_scene()
        result = analyse(text, scene, extra_checks=cell.checks())
        if not result.ok or result.plan is None:
            return {"verified": False, "diagnostics": [d.as_dict() for d in result.diagnostics]}
        job = self._claim("run", {"plan": json.loads(text)})
        threading.Thread(target=self._run_plan, args=(job, result.plan, scene), name=f"run-{job.id}", daemon=True).start()
        return {"verified": True, "run": job.id,
                "diagnostics": [d.as_dict() for d in result.diagnostics]}

    def _run_plan(self, job: Job, plan: Any, scene: Any) -> None:
        from famhri_rt.dsl.bind import bind_pixels
        from famhri_rt.effects import intended_effects

        job.state = "running"
        self.publish("run", {"id": job.id, "started": True})
        cell = self.arm.cell
        try:
            judge = cell.judge()
            run = self.arm.execute(plan)
            cell.sync()
            self._ran(run)
            effects = intended_effects(bind_pixels(plan, scene), scene) if judge is not None else []
            verdicts = judge.judge(effects, completed=run.completed) if run.completed and effects else []
            job.result = {"state": "completed" if run.completed else "stopped", "steps_done": run.steps_done,
                          "steps": len(plan.steps), "faults": [f.to_json() for f in run.faults],
                          "stop_violations": [f.to_json() for f in run.stop_violations],
                          "metrics": {**run.metrics, **cell.run_metrics()}, "effects": [v.to_json() for v in verdicts],
                          "stop": _stop_json(run), "speed": self.arm.last_speed}
            job.state = job.result["state"]
        except ArmError as exc:
            job.state, job.error = "failed", str(exc)
        finally:
            self._end(job)

    def _ran(self, run: Any) -> None:
        if run.faults:
            self.last_fault = run.faults[0].to_json()
            self.publish("fault", self.last_fault)

    def _end(self, job: Job) -> None:
        job.done = True
        job.question = None
        with self._lock:
            if self.current is job:
                self.current = None
        self.publish(job.kind, {"id": job.id, "done": True, "state": job.state, "error": job.error})

    # -- answering, stopping -----------------------------------------------------------------

    def job(self, job_id: str, kind: str) -> Job:
        """The job ``job_id`` of ``kind`` (:class:`NotFound` otherwise)."""
        job = self.jobs.get(job_id)
        if job is None or job.kind != kind:
            raise NotFound(f"no {kind} {job_id!r}")
        return job

    def confirm(self, job_id: str, answer: bool) -> None:
        """The answer to the interaction's pending question."""
        job = self.job(job_id, "interaction")
        if job.question is None:
            raise Conflict(f"interaction {job_id} has no pending question")
        job._given = answer
        job._answer.set()

    def cancel(self, job_id: str) -> dict[str, Any]:
        """Cancel an interaction: the arm brakes to rest if it moves, the interaction ends."""
        job = self.job(job_id, "interaction")
        if job.done:
            return {"cancelled": False, "state": job.state}
        job.cancelled = True
        job._answer.set()
        received = self.arm.stop(2) if self.arm.busy else None
        return {"cancelled": True, "received_tick": received}

    def estop(self) -> dict[str, Any]:
        """E-stop: the loop starts the safe stop within 2 ticks; work is refused until :meth:`reset`."""
        received = self.arm.stop(1)
        self.estopped = True
        job = self.current
        if job is not None:
            job.cancelled = True
            job._answer.set()
        self.publish("estop", {"received_tick": received})
        end = time.monotonic() + 0.2  # the loop's record of it: within 2 ticks, read back at the next drain
        while time.monotonic() < end:
            record = next((e for e in reversed(self.arm.estops) if e["received_tick"] == received), None)
            if record is not None:
                return {"estopped": True, **record}
            time.sleep(0.005)
        return {"estopped": True, "received_tick": received}

    def reset(self) -> dict[str, Any]:
        """Clear the e-stop once the arm is at rest (no plan running); after a robot abort, recover the robot
        first (:class:`Conflict` when it refuses: the daemon stays stopped)."""
        end = time.monotonic() + 2.0
        while self.arm.busy and time.monotonic() < end:
            time.sleep(0.01)
        if self.arm.busy:
            raise Conflict("the arm is still stopping")
        if not self.arm.alive:
            raise Conflict("the control loop is not running; restart the daemon")
        if self.arm.aborted is not None:
            try:
                self.arm.recover()
            except ArmError as exc:
                raise Conflict(str(exc)) from None
        self.estopped = False
        self._state_changed()
        return {"estopped": False}

    def reset_scene(self, scenario: str | None, seed: int | None) -> dict[str, Any]:
        """Reset the cell's scene (idle only): the simulation rebuilt, or the Franka's scene file reloaded."""
        if self.current is not None or self.arm.busy:
            raise Conflict("busy")
        error = self.arm.reset_scene(scenario, seed)
        if error:
            raise ValueError(error)
        return {k: v for k, v in self.arm.cell.status().items() if k != "robot"}

    def shutdown(self, timeout: float = 15.0) -> str | None:
        """Stop the arm safely, end the interaction, stop the loop; returns what became of the work that ran."""
        job = self.current
        if job is not None:
            job.cancelled = True
            job._answer.set()
        if self.arm.busy:
            self.arm.stop(3)
        end = time.monotonic() + timeout
        while (self.arm.busy or self.current is not None) and time.monotonic() < end:
            time.sleep(0.02)
        self.arm.close()
        if job is None:
            return None
        faults = (job.result or {}).get("faults") or []
        codes = ", ".join(f"{f['code']} {f.get('detail', '')}".strip() for f in faults if isinstance(f, dict))
        return f"{job.kind} {job.id} ended {job.state}" + (f" ({codes})" if codes else "")


def _stop_json(run: Any, dt: float = 0.001) -> dict[str, Any] | None:
    """A stopped run's stop: the fault's tick, the tick the stop was requested at (an external stop), the
    first brake tick, the tick the command came to rest and its time from the fault (s)."""
    if run.stop is None:
        return None
    f, rest = run.stop.fault, run.stop.rest_tick
    requested = f.values.get("requested_tick") if f.values else None
    return {"code": f.code, "fault_tick": int(f.tick), "requested_tick": None if requested is None else int(requested),
            "start_tick": int(run.stop.start_tick), "rest_tick": None if rest is None else int(rest),
            "rest_s": None if rest is None else round((int(rest) - int(f.tick)) * dt, 4)}
