"""The daemon's handle on its control-loop process: start, supervise, run plans, stop, watch the ticks.

:class:`Arm` is handed the robot cell's spec (:class:`~.cell.RobotCell`), builds the cell's daemon half
(:class:`~.cell.DaemonCell`, :attr:`Arm.cell`) and starts two ``spawn``ed processes, the loop
(:mod:`.loop_process`, which builds the cell's loop half) and its job process (compiling and pre-segment
checks, under the cell's arm model), and three threads in the daemon:

- the *reader* of the loop's messages (runs started and done, e-stop records,
  resets, recoveries, robot aborts);
- the *drain* of the tick ring every :data:`DRAIN_PERIOD` s: tick statistics
  (:class:`~.tick_stats.TickStats`), the traces of the running plan and the
  newest row;
- the *perception feed* every :data:`SCENE_PERIOD` s: the cell's perceived scene
  (:meth:`~.cell.DaemonCell.perceive`; in the simulation the ground truth of a
  copy of the newest state), published to the loop through the
  :class:`~.shared.SceneSlot` where the loop reads its scenes from there.

:meth:`execute` sends a verified plan and blocks its caller until the run
ends; the caller gets an :class:`~famhri_rt.executor.executor.ExecutionResult`
whose recorder is rebuilt from the ring. :meth:`stop` posts a stop request
(e-stop, cancel, shutdown) that the loop honours within 2 ticks. After a run
the robot aborted (FLT526), :attr:`aborted` says why until :meth:`recover`
has the loop recover the robot.
"""

from __future__ import annotations

import atexit
import multiprocessing as mp
import os
import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from famhri_rt.executor.executor import ExecutionResult
from famhri_rt.executor.recorder import Recorder

from .shared import F_BRAKE, F_RUN, F_TRANSIT, STEP_SHIFT, SceneSlot, Snapshot, StopLatch, TickRing
from .tick_stats import TickStats

#: Seconds between two drains of the tick ring.
DRAIN_PERIOD = 0.02
#: Seconds between two published scenes (20 Hz, as a perception pipeline).
SCENE_PERIOD = 0.05
#: Memory settings of the loop and job processes: every allocation through the C library, which keeps what it
#: once had instead of giving it back to the system. On this VM, pages given back and touched again cost
#: milliseconds each (tick CPU time p99 0.74 -> 0.60 ms, max 13.6 -> 2.6 ms, ticks over 1.5 ms 15 -> 0 in one
#: put-on-plate run under SCHED_FIFO, each controller call timed; docs/daemon.md).
LOOP_ENV = {"PYTHONMALLOC": "malloc", "MALLOC_TRIM_THRESHOLD_": "4000000000", "MALLOC_MMAP_THRESHOLD_": "4000000000",
            "MALLOC_TOP_PAD_": str(16 << 20)}
#: Seconds the loop may take to start (imports, the cell: a world, or a robot connection and its ready move).
START_TIMEOUT = 120.0
#: Seconds a robot recovery may take.
RECOVER_TIMEOUT = 30.0


class ArmError(RuntimeError):
    """The loop process is not there or did not answer."""


class Arm:
    """See the module docstring. ``on_event(kind, payload)`` is told of runs, e-stops and tick statistics."""

    def __init__(self, cell: Any, on_event: Callable[[str, dict[str, Any]], None] | None = None,
                 pin: bool = True, hard_bound: float = 0.005) -> None:
        from . import loop_process

        self.on_event = on_event or (lambda kind, payload: None)
        self.spec = cell
        self.last_speed: dict[str, float | int | None] = {}  # the last run's commanded joint speed (run_speed)
        self.cell = cell.daemon()  # ValueError for a spec that cannot be built (before any process starts)
        ctx = mp.get_context("spawn")
        self.ring, self.slot, self.latch = TickRing(ctx), SceneSlot(ctx), StopLatch(ctx)
        self.snapshot = Snapshot(ctx, max(1, self.cell.snapshot_capacity))
        self.ring.attach()
        self.snapshot.attach()
        self._cmd, cmd_child = ctx.Pipe()
        jobs_loop, jobs_worker = ctx.Pipe()
        cpus = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
        loop_cpu = cpus[-1] if pin and len(cpus) > 1 else None
        other = set(cpus[:-1]) if loop_cpu is not None else None
        self.jobs = ctx.Process(target=loop_process.jobs_main, args=(jobs_worker, None, cell.arm), name="famhri-jobs",
                                daemon=True)
        self.loop = ctx.Process(target=loop_process.main, name="famhri-loop", daemon=not cell.loop_children,
                                args=(cell, self.ring, self.snapshot, self.slot, self.latch, cmd_child,
                                      jobs_loop, loop_cpu, hard_bound))
        saved = {k: os.environ.get(k) for k in LOOP_ENV}
        os.environ.update(LOOP_ENV)  # read by the children's interpreter and C library at their start
        try:
            self.jobs.start()
            self.loop.start()
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v
        if cell.loop_children:  # not a daemon process: stopped at exit even if nobody called close
            atexit.register(self.close)
        if other:  # the daemon's threads and the job process keep off the loop's CPU
            try:
                os.sched_setaffinity(0, other)
                os.sched_setaffinity(self.jobs.pid, other)  # type: ignore[arg-type]
            except OSError:
                pass
        end = time.monotonic() + START_TIMEOUT
        while not self._cmd.poll(0.2):
            if not self.loop.is_alive() or time.monotonic() > end:
                self._alive = False
                self.close()
                raise ArmError(f"the control loop did not start (exit code {self.loop.exitcode}); see its log above")
        kind, info = self._cmd.recv()
        if kind != "ready":
            self._alive = False
            self.close()
            raise ArmError(f"the control loop did not start: {info}")
        self.info: dict[str, Any] = info
        self.stats = TickStats()
        self.estops: list[dict[str, Any]] = []
        self.lost_rows = 0
        self._drained = 0  # the last tick the drain has read
        self._lock = threading.Lock()
        self._run_no = 0
        self._run: dict[str, Any] | None = None  # the running plan's number, rows, result
        self._replies: dict[str, Any] = {}  # the loop's answers to "reset" and "recover", by kind
        self.last_row: np.ndarray | None = None  # the newest tick row drained
        self.aborted: str | None = None  # why the robot aborted the last motion, until a recovery
        self.latest_scene: Any = None
        self.cell.bind(self.snapshot, lambda: self.last_row)
        self._alive = True
        self._threads = [threading.Thread(target=f, name=n, daemon=True)
                         for f, n in ((self._read, "arm-reader"), (self._drain, "arm-drain"), (self._feed, "arm-feed"))]
        for t in self._threads:
            t.start()

    # -- what the daemon asks --------------------------------------------------------------

    @property
    def alive(self) -> bool:
        """Whether the loop process runs."""
        return self.loop.is_alive()

    @property
    def tick(self) -> int:
        """Ticks the loop has run so far."""
        return self.ring.head

    @property
    def step(self) -> int | None:
        """The step the running plan is at (0-based), None when no plan runs."""
        run = self._run
        return None if run is None else int(run["step"])

    @property
    def busy(self) -> bool:
        """Whether a plan runs."""
        return self._run is not None

    def stop(self, code: int) -> int:
        """Post a stop request (:data:`~.shared.REASONS`); returns the loop tick it was received at."""
        received = self.ring.head
        self.latch.request(code, received)
        return received

    def execute(self, plan: Any) -> ExecutionResult:
        """Run a verified typed plan to its end or a safe stop; blocks the caller, never the loop."""
        with self._lock:
            if self._run is not None:
                raise ArmError("a plan is already running")
            self._run_no += 1
            run = self._run = {"no": self._run_no, "rows": [], "done": threading.Event(), "summary": None, "step": 0}
        self._cmd.send(("run", run["no"], plan))
        while not run["done"].wait(0.5):
            if not self.alive:
                self._run = None
                raise ArmError(f"the control loop exited (code {self.loop.exitcode}) during a run")
        while self._drained < run["summary"]["last_tick"] - 1 and self.alive:  # the run's last rows
            time.sleep(DRAIN_PERIOD)
        self._run = None
        self.last_speed = run_speed(run["rows"])
        return _result(run["summary"], run["rows"])

    def reset_scene(self, scenario: str | None, seed: int | None, timeout: float = 120.0) -> str | None:
        """Reset the cell's scene (idle only; the current scenario or seed where None); returns the loop's
        error, or None. ``ValueError`` when the cell refuses the request, before the loop is asked."""
        if self._run is not None:
            raise ArmError("a plan is running")
        prepared = self.cell.prepare_reset(scenario, seed)
        reply = self._ask("reset", ("reset", self.cell.loop_payload(prepared)), timeout)
        if reply[1] is None:
            self.cell.commit_reset(prepared)
            self.cell.loop_report(reply[3])
            self.info.update({k: v for k, v in reply[2].items() if k != "scheduling"})
            self.latest_scene = None
        return reply[1]

    def recover(self, timeout: float = RECOVER_TIMEOUT) -> None:
        """Have the loop recover the robot after an abort (idle only); :class:`ArmError` when it refuses."""
        if self._run is not None:
            raise ArmError("a plan is running")
        reply = self._ask("recovered", ("recover",), timeout)
        if reply[1] is not None:
            raise ArmError(f"the robot did not recover: {reply[1]}")
        self.aborted = None

    def _ask(self, kind: str, msg: tuple[Any, ...], timeout: float) -> tuple[Any, ...]:
        """Send ``msg`` to the loop and wait for its ``kind`` answer."""
        self._replies.pop(kind, None)
        self._cmd.send(msg)
        end = time.monotonic() + timeout
        while kind not in self._replies and time.monotonic() < end and self.alive:
            time.sleep(0.05)
        reply = self._replies.pop(kind, None)
        if reply is None:
            raise ArmError(f"the control loop did not answer {msg[0]!r}")
        return reply

    def close(self, timeout: float = 10.0) -> None:
        """Stop the loop process (after a run's safe stop) and the job process."""
        self._alive = False
        try:
            self._cmd.send(("quit",))
        except (OSError, BrokenPipeError):
            pass
        for p in (self.loop, self.jobs):
            p.join(timeout if p is self.loop else 1.0)
            if p.is_alive():
                p.terminate()
                p.join(2.0)

    # -- threads ---------------------------------------------------------------------------

    def _read(self) -> None:
        while self._alive:
            try:
                if not self._cmd.poll(0.2):
                    continue
                msg = self._cmd.recv()
            except (EOFError, OSError):
                return
            kind = msg[0]
            run = self._run
            if kind == "done" and run is not None and run["no"] == msg[1]:
                summary = msg[2]
                if summary.get("aborted"):
                    self.aborted = summary["aborted"]
                if summary.get("report") is not None:
                    self.cell.loop_report(summary["report"])
                run["summary"] = summary
                run["done"].set()
                self.on_event("run", {"run": msg[1], "done": True})
            elif kind == "started":
                self.on_event("run", {"run": msg[1], "started_tick": msg[2]})
            elif kind == "estop":
                self.estops.append(msg[1])
                self.on_event("estop", msg[1])
            elif kind in ("reset", "recovered"):
                self._replies[kind] = msg
            elif kind == "aborted":
                self.aborted = msg[1]
                self.on_event("fault", {"code": "FLT526", "detail": msg[1], "idle": True})

    def _drain(self) -> None:
        start, last_report = 0, time.monotonic()
        while self._alive:
            time.sleep(DRAIN_PERIOD)
            rows, start, lost = self.ring.read_since(start)
            self.lost_rows += lost
            if len(rows):
                self.stats.add(rows)
                run = self._run
                if run is not None:
                    mine = rows[(rows[:, 4].astype(int) & F_RUN != 0) & (rows[:, 5] == run["no"])]
                    if len(mine):
                        run["rows"].append(mine)
                        run["step"] = int(mine[-1, 4]) >> STEP_SHIFT
                self._drained = int(rows[-1, 0])
                self.last_row = rows[-1].copy()
            if time.monotonic() - last_report >= 1.0:
                last_report = time.monotonic()
                self.on_event("ticks", self.stats.window())

    def _feed(self) -> None:
        cell = self.cell
        while self._alive:
            t0 = time.monotonic()
            scene = cell.perceive()
            if scene is not None:
                if cell.feeds_loop:
                    self.slot.put(scene)
                self.latest_scene = scene
            time.sleep(max(0.0, SCENE_PERIOD - (time.monotonic() - t0)))


def run_speed(chunks: list[np.ndarray]) -> dict[str, float | int | None]:
    """A run's commanded joint speed (rad/s; ``max_j |dq_j|`` per tick): ``dq_peak`` over its ticks before
    any stop and when it came (``peak_at_s``, s after the run's first tick), and where it stopped ``dq_at_stop`` (the last tick before the first brake tick) and
    ``brake_ticks`` (None and 0 otherwise)."""
    rows = np.concatenate(chunks) if chunks else np.empty((0, 26))
    brake = (rows[:, 4].astype(int) & F_BRAKE) != 0
    first = int(np.argmax(brake)) if brake.any() else len(rows)
    speed = np.max(np.abs(rows[:first, 13:20]), axis=1) if first else np.zeros(0)
    peak = int(np.argmax(speed)) if len(speed) else None
    return {"dq_peak": float(speed[peak]) if peak is not None else None,
            "peak_at_s": float(rows[peak, 1] - rows[0, 1]) if peak is not None else None,
            "dq_at_stop": float(speed[-1]) if brake.any() and len(speed) else None, "brake_ticks": int(brake.sum())}


def _result(summary: dict[str, Any], chunks: list[np.ndarray]) -> ExecutionResult:
    """An :class:`ExecutionResult` from the loop's summary and the run's tick rows."""
    if "error" in summary:
        raise ArmError(f"the control loop failed during the run: {summary['error']}")
    rows = np.concatenate(chunks) if chunks else np.empty((0, 26))
    rec = Recorder()
    rec.compute = rows[:, 3].tolist()
    rec.lateness = rows[:, 2].tolist()
    transit = (rows[:, 4].astype(int) & F_TRANSIT) != 0
    rec.tracking = np.linalg.norm(rows[transit, 20:23] - rows[transit, 23:26], axis=1).tolist()
    every = rows[:: rec.every]
    rec.t = (every[:, 1] - (rows[0, 1] if len(rows) else 0.0)).tolist()
    rec.q, rec.dq = list(every[:, 6:13]), list(every[:, 13:20])
    rec.tcp, rec.ref = list(every[:, 20:23]), list(every[:, 23:26])
    return ExecutionResult(completed=summary["completed"], steps_done=summary["steps_done"], faults=summary["faults"],
                           stop=summary["stop"], stop_violations=summary["stop_violations"],
                           missed_deadlines=summary["missed_deadlines"], duration_s=summary["duration_s"],
                           wall_s=summary["wall_s"], recorder=rec)
