"""The control-loop process: the executor's 1 kHz loop, for the daemon's whole life.

The daemon starts this process (:func:`main`, ``spawn``ed) and supervises it.
It is handed the robot cell's spec (:class:`~.cell.RobotCell`), builds the
cell's loop half in its loop thread (:class:`~.cell.LoopCell`: the robot
backend and the executor's channels) and one
:class:`~famhri_rt.executor.executor.Executor` over it, and does nothing but ticks:

- **idle** between plans, on a robot the loop paces (the simulation, where
  ``mj_step`` stands in for the hardware): hold the last commanded joint
  position (zero velocity), step the robot in lockstep, pace to the wall clock;
  on a robot that paces the loop (:class:`~famhri_rt.robot.RobotPaced`, the
  Franka): only read its state (``step`` blocks until the next one), command
  nothing;
- **a run**: :meth:`Executor.run` on a verified plan sent by the daemon; its
  slow work (compiling a step, the pre-segment IK and swept-mesh checks) goes
  to the job process through :class:`~famhri_rt.executor.offload.PipeOffload`
  while the arm holds still; perception is the cell's channel (in the
  simulation the newest scene the daemon publishes through the
  :class:`~.shared.SceneSlot`, computed there from a copy of the simulation
  state, never here).

One clock (:class:`~.loop_clock.LoopClock`) paces idle and run ticks alike, so time spent
between two ticks anywhere (a run's set-up included) shows as wake-up
lateness. Every tick writes a row to the :class:`~.shared.TickRing` (the
cell's time and TCP) and, every :data:`SNAPSHOT_PERIOD` ticks, the cell's
state (where it has one) to the :class:`~.shared.Snapshot`. Every tick reads the :class:`~.shared.StopLatch`: a
new request goes to :meth:`Executor.request_stop` (honoured within 2 ticks),
and the loop reports the tick the brake started (idle: the arm is already at
rest, the request is honoured on the tick it is seen).

A robot abort (FLT526, ``Executor.aborted``) ends a run like any fault; the
run's summary says so, and the loop commands no motion of its own after it:
``("recover",)`` (the daemon's ``POST /reset``) calls the cell's
:meth:`~.cell.LoopCell.recover`.

Messages on the command pipe, daemon to loop: ``("run", run_no, plan)``,
``("reset", payload)``, ``("recover",)``, ``("quit",)``; loop to daemon:
``("ready", info)`` or ``("failed", why)``, ``("started", run_no, tick)``,
``("done", run_no, summary)``, ``("estop", record)``, ``("reset", error,
info, report)``, ``("recovered", error)``, ``("aborted", why)`` (the robot
could not be read between plans).

Python's cyclic garbage collector is off in this process: a full collection
stops the interpreter for milliseconds. The objects made at start are frozen out of the collector, and the
idle loop collects the young generation every :data:`GC_PERIOD` ticks; the
per-tick objects are freed by reference counting as before.

The process asks the kernel to kill it when the daemon dies
(``PR_SET_PDEATHSIG``), tries ``SCHED_FIFO`` and falls back to a lower nice
value, and pins itself to the last CPU when the daemon asks for it; processes
the cell starts are told the other CPUs. The cell is closed when the loop ends.
"""

from __future__ import annotations

import gc
import os
import signal
import time
from collections.abc import Sequence
from multiprocessing.connection import Connection
from typing import Any

import numpy as np

from .loop_clock import LoopClock
from .realtime import die_with_parent, lock_memory, scheduling
from .shared import F_BRAKE, F_POUR, F_RUN, F_TRANSIT, REASONS, STEP_SHIFT, WIDTH, SceneSlot, Snapshot, StopLatch, TickRing

#: Ticks between two published simulation states (10 ms).
SNAPSHOT_PERIOD = 10
#: Idle ticks between two collections of the young generation (the loop runs with the collector off).
GC_PERIOD = 500


class LoopChannels:
    """The executor's channels in the loop: scenes from the daemon's slot, contacts and the TCP from ``inner``
    (a channel object over the loop's own world: ``latest``, ``contacts``, ``tcp_position``)."""

    def __init__(self, slot: SceneSlot, inner: Any) -> None:
        self.slot, self.inner = slot, inner
        self._first = inner.latest()  # until the daemon publishes (computed once, before the loop starts)

    def latest(self) -> Any:
        """The newest scene the daemon published."""
        scene = self.slot.get()
        return self._first if scene is None else scene

    def contacts(self) -> list[Any]:
        """Contact pairs of the world now."""
        return self.inner.contacts()

    def tcp_position(self) -> np.ndarray:
        """The world's TCP site (m)."""
        return self.inner.tcp_position()


class ArmLoop:
    """The loop: the robot cell's loop half, the executor, idle ticks and runs (see the module docstring)."""

    def __init__(self, spec: Any, ring: TickRing, snapshot: Snapshot, slot: SceneSlot, latch: StopLatch,
                 cmd: Connection, jobs: Connection, hard_bound: float = 0.005, cpus: Sequence[int] = ()) -> None:
        self.ring, self.snapshot, self.slot, self.latch, self.cmd, self.jobs = ring, snapshot, slot, latch, cmd, jobs
        self.hard_bound = hard_bound
        ring.attach()
        snapshot.attach()
        self.row = np.zeros(WIDTH)
        self.run_no = 0
        self.tick = 0
        self.seen_stop = latch.read()[0]
        self.pending_estop: dict[str, Any] | None = None
        self.down: str | None = None  # the robot's abort while idle (its connection lost), until a recovery
        self.spec = spec
        self.cell = spec.loop(slot, cpus)  # in this thread: libfranka raises the thread that opens the robot
        self.build()

    def build(self) -> None:
        """An executor over the cell's robot backend and channels (between ticks: the clock restarts after it)."""
        from famhri_rt.executor.config import ExecutorConfig
        from famhri_rt.executor.executor import Executor
        from famhri_rt.executor.offload import PipeOffload
        from famhri_rt.robot import JointCommand, RobotPaced
        from famhri_rt.safety.limits import arm_model

        cell = self.cell
        self.robot = cell.robot
        self.robot_paced = isinstance(self.robot, RobotPaced)
        self.clock = LoopClock(self.robot.dt)
        cfg = ExecutorConfig(paced=True, cpu_time=True, hard_bound=self.hard_bound, arm=arm_model(self.spec.arm))
        ex = self.executor = Executor(self.robot, cell.perception, cell.contacts, cell.probe, cfg)
        ex.offload, ex.pace = PipeOffload(self.jobs), self.clock
        ex.on_tick.append(self._run_tick)
        ex.on_brake_tick.append(self._brake_tick)
        cell.attach(ex)
        ex.warm_up()
        self.hold = JointCommand(self.robot.read_state().q, np.zeros(7))
        self._state = np.zeros(cell.state_size)
        self._last_idle = time.perf_counter()
        self._publish_state()

    # -- per tick ----------------------------------------------------------------------------

    def _publish_state(self) -> None:
        if self._state.shape[0]:
            self.cell.write_state(self._state)
            self.snapshot.write(self._state)

    def _row(self, flags: int, q: np.ndarray, dq: np.ndarray, ref: np.ndarray, lateness: float, compute: float) -> None:
        r = self.row
        r[0], r[1], r[2], r[3], r[4], r[5] = self.tick, self.cell.time(), lateness, compute, flags, self.run_no
        r[6:13], r[13:20] = q, dq
        r[20:23] = self.cell.tcp()
        r[23:26] = ref
        self.ring.write(r)
        self.tick += 1
        if self.tick % SNAPSHOT_PERIOD == 0:
            self._publish_state()

    def _check_latch(self, running: bool) -> None:
        n, code, received = self.latch.read()
        if n == self.seen_stop:
            return
        self.seen_stop = n
        record = {"number": n, "reason": REASONS.get(code, "stop"), "received_tick": received, "seen_tick": self.tick}
        if running and self.executor.request_stop(record["reason"]):
            self.pending_estop = record  # the brake's first tick completes it
        else:
            self._report_stop(record, self.tick)

    def _report_stop(self, record: dict[str, Any], brake_tick: int) -> None:
        record.update(brake_tick=brake_tick, ticks=brake_tick - record["received_tick"])
        self.cmd.send(("estop", record))

    def _run_tick(self, k: int) -> None:
        ex = self.executor
        seg = ex.segment
        flags = F_RUN if seg is None else (F_RUN | (F_POUR if seg.name.startswith("pour") else 0)
                                           | (F_TRANSIT if seg.transit else 0) | (seg.step << STEP_SHIFT))
        c = ex.commanded
        self._row(flags, c.q, c.dq, ex.last.reference.p, ex.last_lateness, ex.last_compute)
        self._check_latch(True)

    def _brake_tick(self, k: int) -> None:
        ex = self.executor
        c = ex.commanded
        if self.pending_estop is not None:
            self._report_stop(self.pending_estop, self.tick)
            self.pending_estop = None
        ref = ex.last.reference.p if hasattr(ex, "last") else self.row[23:26].copy()
        self._row(F_RUN | F_BRAKE, c.q, c.dq, ref,
                  ex.last_lateness, ex.last_compute)
        self._check_latch(True)  # later requests change nothing (the arm is stopping) but are answered

    def _idle_tick(self) -> None:
        if self.robot_paced:
            self._idle_read()
            return
        t0 = time.thread_time()
        self.robot.write_command(self.hold)
        self._check_latch(False)
        compute = time.thread_time() - t0
        late = self.clock.wait()
        self.robot.step()
        self._row(0, self.hold.q, self.hold.dq, self.row[23:26].copy(), late, compute)

    def _idle_read(self) -> None:
        """An idle tick of a robot that paces the loop (the Franka): read its state, command nothing.

        ``step`` is libfranka's ``read_once``, which blocks until the robot's next state; the lateness is the
        time since the last idle tick beyond one period. A robot that cannot be read (its connection lost) is
        reported once, and the loop's clock paces it until a recovery."""
        from famhri_rt.robot import RobotAborted

        t0 = time.thread_time()
        self._check_latch(False)
        compute = time.thread_time() - t0
        if self.down is None:
            try:
                self.robot.step()
            except RobotAborted as exc:
                self.down = f"{exc.kind}: {exc.reason}"
                self.cmd.send(("aborted", self.down))
        else:
            self.clock.wait()
        now = time.perf_counter()
        late, self._last_idle = max(0.0, now - self._last_idle - self.robot.dt), now
        st = self.robot.read_state()
        q = st.q if st.q_commanded is None else st.q_commanded
        self._row(0, q, self.hold.dq, self.row[23:26].copy(), late, compute)

    # -- the loop ----------------------------------------------------------------------------

    def serve(self) -> None:
        """Tick until told to quit."""
        from famhri_rt.robot import JointCommand

        gc.collect()
        gc.freeze()  # what exists now is never scanned again
        gc.disable()  # no collection inside a tick: only the idle loop collects, the young generation, now and then
        self.clock.start()
        while True:
            self._idle_tick()
            if self.tick % GC_PERIOD == 0:
                gc.collect(0)
            if not self.cmd.poll():
                continue
            msg = self.cmd.recv()
            if msg[0] == "quit":
                return
            if msg[0] == "run":
                self.run_no = int(msg[1])
                self.cmd.send(("started", self.run_no, self.tick))
                try:
                    summary = _summary(self.executor.run(msg[2]), self.executor, self.tick)
                    summary["report"] = self.cell.report()
                except Exception as exc:  # a bug, not a fault: report it and keep holding the arm
                    summary = {"error": f"{type(exc).__name__}: {exc}", "last_tick": self.tick}
                commanded = getattr(self.executor, "commanded", None)
                if commanded is not None:
                    self.hold = JointCommand(np.array(commanded.q), np.zeros(7))
                if self.pending_estop is not None:  # the run ended (fault or completion) before the brake began
                    self._report_stop(self.pending_estop, self.tick)
                    self.pending_estop = None
                self._last_idle = time.perf_counter()
                self.cmd.send(("done", self.run_no, summary))
                self.run_no = 0
            elif msg[0] == "reset":
                error = None
                try:
                    if self.cell.reset(msg[1]):
                        self.build()
                except (ValueError, KeyError) as exc:
                    error = str(exc)
                self.clock.start()
                self._last_idle = time.perf_counter()
                self.cmd.send(("reset", error, self.cell.info(), self.cell.report()))
            elif msg[0] == "recover":
                error = None
                try:
                    self.cell.recover()
                    self.down = None
                except Exception as exc:  # the robot refused (RobotAborted) or is gone: the daemon says so
                    error = f"{type(exc).__name__}: {exc}"
                self.clock.start()
                self._last_idle = time.perf_counter()
                self.cmd.send(("recovered", error))


def _summary(result: Any, ex: Any, tick: int) -> dict[str, Any]:
    """What the daemon needs of a run (small: the per-tick traces come through the ring)."""
    return {"completed": result.completed, "steps_done": result.steps_done, "faults": result.faults,
            "stop": result.stop, "stop_violations": result.stop_violations,
            "missed_deadlines": result.missed_deadlines, "duration_s": result.duration_s, "wall_s": result.wall_s,
            "retargeted": list(ex.retargeted), "unplanned_contact": ex.unplanned_contact, "blocked_by": ex.blocked_by,
            "aborted": None if ex.aborted is None else f"{ex.aborted.kind}: {ex.aborted.reason}", "last_tick": tick}


def main(spec: Any, ring: TickRing, snapshot: Snapshot, slot: SceneSlot, latch: StopLatch,
         cmd: Connection, jobs: Connection, pin_cpu: int | None, hard_bound: float = 0.005) -> None:
    """Entry point of the loop process: ``spec`` is the daemon's :class:`~.cell.RobotCell` (``hard_bound``:
    FLT510's bound on one tick's compute, s). A cell that cannot be built is reported (``("failed", why)``)."""
    die_with_parent()
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the daemon decides when the loop stops
    cpus = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
    others = [c for c in cpus if c != pin_cpu]  # where processes the cell starts may run
    sched = scheduling(pin_cpu)
    try:
        loop = ArmLoop(spec, ring, snapshot, slot, latch, cmd, jobs, hard_bound, others)
    except Exception as exc:  # no robot, no world: the daemon says why and exits 2
        cmd.send(("failed", f"{type(exc).__name__}: {exc}"))
        raise SystemExit(1) from None
    sched["mlockall"] = lock_memory()
    info = loop.cell.info()
    sched.update(info.pop("scheduling", {}))  # what the robot's library granted the loop thread, if anything
    try:
        cmd.send(("ready", {"scheduling": sched, "pid": os.getpid(), **info}))
        loop.serve()
    except (EOFError, BrokenPipeError, KeyboardInterrupt):
        pass
    finally:
        loop.cell.close()


def jobs_main(conn: Connection, pin_cpu: int | None, arm: str = "panda") -> None:
    """Entry point of the job process (compiling and pre-segment checks for the loop, under ``arm``'s limits)."""
    from famhri_rt.executor.offload import serve_jobs

    die_with_parent()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if pin_cpu is not None:
        try:
            os.sched_setaffinity(0, {pin_cpu})
        except OSError:
            pass
    serve_jobs(conn, arm)
