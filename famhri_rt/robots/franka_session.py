"""One Franka session: the arm, its gripper process, the job process, the ready move and the executor.

The composition the Franka paths share (``famhri run-plan --robot franka:HOST``, the Franka tests and
``benchmarks/bench_franka.py``). Per libfranka's budget, nothing slow runs between two ticks of the loop
thread: compiling a step and the pre-segment checks go to a ``spawn``ed job process
(:class:`~famhri_rt.executor.offload.PipeOffload`, as in the daemon), the gripper has its own process
(:mod:`.franka_gripper`), and the scene comes from a file (:mod:`.scene_feed`). The arm is opened in the
calling thread, which must be the thread that runs the loop.

:func:`franka_metrics` turns the backend's per-cycle log into the figures every Franka path reports:
``success_rate_min`` (libfranka's ``control_command_success_rate``, from the 100th cycle of each motion),
``missed_states`` (sum over cycles of ``Duration`` in ms less 1: states the robot sent that we never read),
our compute per cycle from ``readOnce`` returning to ``writeOnce`` being called (``tick_p50_us``,
``tick_p99_us``, ``tick_max_us``), in ``pink.solve_ik`` units too where a unit was measured, and
``tracking_max_mm`` (:func:`tracking_max_mm`).
"""

from __future__ import annotations

import gc
import multiprocessing as mp
import os
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np

from famhri_rt.dsl.primitives import Plan
from famhri_rt.dsl.scene import Scene
from famhri_rt.executor.config import ExecutorConfig
from famhri_rt.executor.executor import ExecutionResult, Executor
from famhri_rt.executor.offload import PipeOffload
from famhri_rt.robot import READY_Q
from famhri_rt.safety.limits import FR3_ARM, ArmModel

from .franka import FrankaArm, TickLog
from .franka_gripper import FrankaGripper
from .joint_move import plan_joint_move, run_joint_move
from .scene_feed import SceneFileFeed

#: Cycles of each motion before libfranka's success rate counts (its window fills over the first 100).
WARM_CYCLES = 100


@dataclass(frozen=True)
class ThreadScheduling:
    """A thread's scheduling policy, priority and CPU set (``os.sched_*`` of the calling thread)."""

    policy: int
    priority: int
    cpus: frozenset[int]

    @classmethod
    def of_caller(cls) -> ThreadScheduling | None:
        """The calling thread's, or None where the calls do not exist."""
        try:
            return cls(os.sched_getscheduler(0), os.sched_getparam(0).sched_priority, frozenset(os.sched_getaffinity(0)))
        except (OSError, AttributeError):
            return None

    def restore(self) -> None:
        """Give the calling thread this scheduling again (best effort)."""
        try:
            os.sched_setscheduler(0, self.policy, os.sched_param(self.priority))
            os.sched_setaffinity(0, self.cpus)
        except (OSError, AttributeError):
            pass


@contextmanager
def collector_off() -> Iterator[None]:
    """Python's cyclic collector off for a motion: a full collection stops the interpreter for milliseconds
    (lost cycles, then a reflex). What exists at the start is frozen out of it, as in the daemon's loop."""
    gc.collect()
    gc.freeze()
    gc.disable()
    try:
        yield
    finally:
        gc.enable()
        gc.unfreeze()


@dataclass
class FrankaSession:
    """The parts of a session (see the module docstring); :meth:`close` ends the processes."""

    arm: FrankaArm
    feed: SceneFileFeed
    executor: Executor
    jobs: Any
    ready_move_s: float = 0.0
    jobs_conn: Any = None
    #: The calling thread's scheduling before the session (policy, priority, CPUs), restored by :meth:`close`.
    caller: ThreadScheduling | None = None

    def run(self, plan: Plan) -> ExecutionResult:
        """Execute a verified plan with the cyclic collector held off (:func:`collector_off`)."""
        with collector_off():
            return self.executor.run(plan)

    def close(self) -> None:
        """Stop the job process and the gripper process; drop the connection."""
        try:
            if self.jobs_conn is not None:
                self.jobs_conn.send(None)
        except OSError:
            pass
        self.jobs.terminate()
        self.jobs.join(2.0)
        self.arm.close()
        if self.caller is not None:  # libfranka left this thread at SCHED_FIFO 99, pinned: give it back
            self.caller.restore()


def open_session(host: str, scene: Scene, arm_model: ArmModel = FR3_ARM, realtime: str = "ignore",
                 config: ExecutorConfig | None = None, go_ready: bool = True) -> FrankaSession:
    """Connect to the FR3 at ``host``, start the job and gripper processes, move to the ready pose."""
    from famhri_rt.daemon import loop_process

    caller = ThreadScheduling.of_caller()
    ctx = mp.get_context("spawn")
    jobs_loop, jobs_worker = ctx.Pipe()
    jobs = ctx.Process(target=loop_process.jobs_main, args=(jobs_worker, None, arm_model.name), name="famhri-jobs",
                       daemon=True)
    jobs.start()
    gripper = arm = None
    try:
        gripper = FrankaGripper(host)
        _pin_loop_thread(others=(jobs.pid, gripper.process.pid))
        arm = FrankaArm(host, realtime, gripper)
        ready_s = 0.0
        if go_ready:
            st = arm.read_state()
            start = st.q_commanded if st.q_commanded is not None else st.q
            if float(np.max(np.abs(start - READY_Q))) > 1e-3:
                move = plan_joint_move(start, READY_Q, arm_model)
                with collector_off():
                    run_joint_move(arm, move)
                ready_s = move.duration
        feed = SceneFileFeed(scene, arm)
        cfg = config or ExecutorConfig(paced=True, cpu_time=True, arm=arm_model)
        executor = Executor(arm, feed, None, None, cfg)
        executor.offload = PipeOffload(jobs_loop)
        feed.executor = executor
        executor.warm_up()
    except BaseException:  # nothing is left behind: the processes, the connection, this thread's scheduling
        jobs.terminate()
        if arm is not None:
            arm.close()
        elif gripper is not None:
            gripper.close()
        if caller is not None:
            caller.restore()
        raise
    session = FrankaSession(arm, feed, executor, jobs, ready_s, jobs_conn=jobs_loop, caller=caller)
    arm.ticks.clear()
    return session


def _pin_loop_thread(others: tuple[int | None, ...] = ()) -> int | None:
    """Pin the calling (loop) thread to the last CPU, as the daemon's loop does, and the processes ``others``
    (pids: the job and gripper processes) to the rest, where franka-sim also runs
    (:func:`~.franka_sim_process.cpus_off_loop`). Returns the loop's CPU (None on one CPU)."""
    try:
        cpus = sorted(os.sched_getaffinity(0))
        if len(cpus) < 2:
            return None
        for pid in others:
            if pid is not None:
                os.sched_setaffinity(pid, set(cpus[:-1]))
        os.sched_setaffinity(0, {cpus[-1]})
        return cpus[-1]
    except (OSError, AttributeError):
        return None


def tracking_max_mm(log: TickLog) -> float | None:
    """max over motion cycles of |FK(q) - FK(q_d)| at the TCP (mm): the measured arm against the robot's own
    commanded position, in the Panda chain the FR3 shares; computed after the run, never inside a tick."""
    if not log.q:
        return None
    from famhri_rt.kinematics.panda import PandaKinematics

    kin = PandaKinematics()
    worst = 0.0
    for q, q_d in zip(log.q, log.q_d):
        p = kin.tcp_pose(q).translation.copy()
        worst = max(worst, float(np.linalg.norm(p - kin.tcp_pose(q_d).translation)))
    return worst * 1e3


def cycle_figures(log: TickLog) -> dict[str, Any]:
    """``cycles``, ``success_rate_min`` (from the :data:`WARM_CYCLES`-th cycle of each motion; None without
    one) and ``missed_states`` (sum over cycles of ``Duration`` in ms less 1) of a cycle log."""
    period_ms = np.asarray(log.period) * 1e3
    rate = np.asarray(log.success_rate)
    warm = np.asarray(log.motion_cycle) >= WARM_CYCLES
    return {"cycles": int(len(period_ms)),
            "success_rate_min": float(rate[warm].min()) if warm.any() else None,
            "missed_states": int(round(float(np.maximum(period_ms - 1.0, 0.0).sum()))) if len(period_ms) else 0}


def tick_histogram(compute_us: np.ndarray) -> dict[str, int]:
    """The tick times as ``{whole microseconds: count}`` (only the occupied bins), so that figures over many
    runs are percentiles of all their ticks (:func:`pooled_percentile`), not of per-run figures."""
    values, counts = np.unique(np.floor(np.asarray(compute_us)).astype(int), return_counts=True)
    return {str(int(v)): int(c) for v, c in zip(values, counts)}


def merged_histogram(histograms: list[dict[str, int]]) -> dict[str, int]:
    """The tick histograms of several logs as one (:func:`tick_histogram`)."""
    merged: dict[str, int] = {}
    for h in histograms:
        for v, c in h.items():
            merged[v] = merged.get(v, 0) + int(c)
    return merged


def pooled_percentile(histograms: list[dict[str, int]], q: float) -> float | None:
    """The ``q``-th percentile (us, to the microsecond bin's lower edge) of all ticks of ``histograms``."""
    merged = {int(v): c for v, c in merged_histogram(histograms).items()}
    if not merged:
        return None
    values = sorted(merged)
    cum = np.cumsum([merged[v] for v in values])
    rank = q / 100.0 * (cum[-1] - 1)
    return float(values[int(np.searchsorted(cum, rank + 1))])


def franka_metrics(log: TickLog, unit_us: float | None = None) -> dict[str, Any]:
    """The Franka figures of a cycle log (see the module docstring); ``None`` where there were no cycles."""
    compute = np.asarray(log.compute) * 1e6
    out: dict[str, Any] = {
        **cycle_figures(log),
        "tick_p50_us": float(np.median(compute)) if len(compute) else None,
        "tick_p99_us": float(np.percentile(compute, 99)) if len(compute) else None,
        "tick_max_us": float(compute.max()) if len(compute) else None,
        "tick_histogram_us": tick_histogram(compute),
        "unit_us": unit_us,
        "tracking_max_mm": tracking_max_mm(log),
    }
    for key in ("p50", "p99"):
        v = out[f"tick_{key}_us"]
        out[f"tick_{key}_units"] = v / unit_us if (v is not None and unit_us) else None
    return out
