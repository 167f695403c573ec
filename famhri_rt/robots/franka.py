"""A Franka Research 3 behind :class:`~famhri_rt.robot.RobotBackend`, through pylibfranka's active control.

libfranka runs the arm at 1 kHz and leaves the user's code about 300 us per cycle. Its rules, which the
robot enforces with a reflex that aborts the motion:

- a motion starts and ends at rest, and its commanded positions have continuous velocity, acceleration
  and jerk within the arm's limits (the executor's jerk filter and monitors keep them, on the FR3's
  table: ``--arm fr3``);
- a command must arrive every cycle: the robot extrapolates a lost one, 20 lost in a row abort with
  ``communication_constraints_violation``.

So this backend paces the loop (:class:`~famhri_rt.robot.RobotPaced`): :meth:`step` is ``writeOnce`` of the
command the executor wrote, then ``readOnce``, which blocks until the robot's next state; nothing else
waits. Work that need not delay the command (the executor's scene poll) runs between the two, in the time
the loop would otherwise wait. ``readOnce``'s ``Duration`` is :attr:`period_s`: above 1 ms the robot sent states the loop never read.
A motion is opened and closed around every run (:class:`~famhri_rt.robot.MotionLifecycle`):
``start_joint_position_control(JointImpedance)`` opens it, the last command again with ``motion_finished``
closes it. Between runs :meth:`step` only reads the state (``read_once``), commanding nothing: the robot holds
its last commanded pose.

Any pylibfranka exception during a motion (``ControlException`` for a reflex, ``CommandException``,
``NetworkException``, ``RealtimeException``, ``InvalidOperationException``, a ``RuntimeError`` of the
bindings) is raised as :class:`~famhri_rt.robot.RobotAborted` with libfranka's message: the executor ends the
run with FLT526 and commands nothing more; :meth:`recover` (``automatic_error_recovery``) must run before the
next motion. Nothing here retries a motion.

Construct it in the thread that runs the loop: libfranka raises the calling thread to the top SCHED_FIFO
priority (even with ``RealtimeConfig.kIgnore``); :attr:`scheduling` records what was granted, with the CPU
latency request that keeps the CPUs out of sleep states while the connection is open
(:mod:`~famhri_rt.robots.cpu_latency`).

Timing (all measured here, none assumed): :attr:`ticks` holds, per active cycle, our compute time from
``readOnce`` returning to ``writeOnce`` being called (s), ``Duration`` (s), and libfranka's
``control_command_success_rate``.
"""

from __future__ import annotations

import functools
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from famhri_rt.robot import GRIPPER_MAX_WIDTH, GripperCommand, JointCommand, RobotAborted, RobotState
from famhri_rt.robots.cpu_latency import CpuLatencyRequest

#: Exception classes of pylibfranka that end a motion (looked up by name: the module is optional).
ABORTS = ("ControlException", "CommandException", "NetworkException", "RealtimeException",
          "InvalidOperationException", "FrankaException")


class FrankaUnavailable(RuntimeError):
    """pylibfranka is not installed, or the robot cannot be reached or opened."""


@dataclass
class TickLog:
    """Per active cycle: compute (s, ``readOnce`` return to ``writeOnce`` call), ``Duration`` (s), success rate,
    and the state's measured ``q`` and commanded ``q_d`` (rad; for the tracking figure, computed after the run)."""

    compute: list[float] = field(default_factory=list)
    period: list[float] = field(default_factory=list)
    success_rate: list[float] = field(default_factory=list)
    motion_cycle: list[int] = field(default_factory=list)  # the cycle's index within its motion (0 = first)
    q: list[np.ndarray] = field(default_factory=list)
    q_d: list[np.ndarray] = field(default_factory=list)

    def clear(self) -> None:
        """Forget every cycle."""
        for xs in (self.compute, self.period, self.success_rate, self.motion_cycle, self.q, self.q_d):
            xs.clear()


def _pylibfranka() -> Any:
    try:
        import pylibfranka
    except ImportError as exc:
        raise FrankaUnavailable("pylibfranka is not installed: pip install -e '.[franka]' "
                                "(scripts/install.sh installs it)") from exc
    return pylibfranka


def _granted_scheduling() -> dict[str, Any]:
    """The calling thread's scheduling policy and priority (libfranka may have raised them)."""
    try:
        policy = os.sched_getscheduler(0)
        names = {os.SCHED_OTHER: "SCHED_OTHER", os.SCHED_FIFO: "SCHED_FIFO", os.SCHED_RR: "SCHED_RR"}
        return {"policy": names.get(policy, str(policy)), "priority": os.sched_getparam(0).sched_priority}
    except (OSError, AttributeError) as exc:
        return {"policy": "unknown", "error": str(exc)}


class FrankaArm:
    """The FR3 through pylibfranka (see the module docstring); ``gripper`` is a :class:`FrankaGripper` or None."""

    dt = 0.001

    def __init__(self, host: str, realtime: str = "ignore", gripper: Any = None) -> None:
        plf = self._plf = _pylibfranka()
        self._aborts = tuple(getattr(plf, name) for name in ABORTS if hasattr(plf, name)) + (RuntimeError,)
        config = {"ignore": plf.RealtimeConfig.kIgnore, "enforce": plf.RealtimeConfig.kEnforce}.get(realtime)
        if config is None:
            raise ValueError(f"realtime must be 'ignore' or 'enforce', got {realtime!r}")
        self.host, self.realtime, self.gripper = host, realtime, gripper
        try:
            self.robot = plf.Robot(host, config)
        except self._aborts as exc:
            raise FrankaUnavailable(f"cannot connect to the robot at {host} ({type(exc).__name__}: {exc})") from exc
        self.scheduling = _granted_scheduling()
        self._latency = CpuLatencyRequest()  # no CPU sleep states while the robot is driven (cpu_latency.py)
        self.scheduling["cpu_dma_latency"] = self._latency.describe()
        self._ctrl: Any = None
        self._cmd: list[float] | None = None
        self._t_read = 0.0
        self._cycle = 0
        self.period_s = self.dt
        self.ticks = TickLog()
        self.motions = 0
        self._stall = 0.0
        self._state = self._convert(self._read_idle())

    # -- RobotBackend ------------------------------------------------------------------------

    def read_state(self) -> RobotState:
        """The latest state read (a motion's ``readOnce`` or, between motions, ``read_once``)."""
        return self._state

    def write_command(self, cmd: JointCommand) -> None:
        """Keep ``cmd.q`` for the next :meth:`step` (ignored between motions: the robot holds its pose)."""
        if self._ctrl is not None:
            self._cmd = cmd.q.tolist()

    def command_gripper(self, cmd: GripperCommand) -> None:
        """Hand the gripper command to the gripper process (never blocks)."""
        if self.gripper is None:
            raise FrankaUnavailable("no gripper connected")
        self.gripper.command(cmd)

    def step(self, between: Callable[[], None] | None = None) -> None:
        """One robot cycle: ``writeOnce`` then ``readOnce`` during a motion, ``read_once`` between motions.

        ``between`` runs after ``writeOnce`` and before ``readOnce``, in the robot's slack time
        (:class:`~famhri_rt.robot.RobotPaced`); whatever it raises is raised after ``readOnce``, so a cycle
        is never left half done."""
        if self._ctrl is None:
            self._state = self._convert(self._read_idle())
            if between is not None:
                between()
            return
        plf, ctrl = self._plf, self._ctrl
        t_write = time.perf_counter()
        compute = t_write - self._t_read
        pending: BaseException | None = None
        try:
            ctrl.writeOnce(plf.JointPositions(self._cmd))
            if self._stall:
                time.sleep(self._stall)
                self._stall = 0.0
            if between is not None:
                try:
                    between()
                except Exception as exc:  # noqa: BLE001 - raised again once the cycle is complete
                    pending = exc
            state, duration = ctrl.readOnce()
        except self._aborts as exc:
            self._ctrl = ctrl = None  # released (see begin_motion), so the next motion can take the lock
            self._state = self._convert(self._read_idle(quiet=True))
            raise RobotAborted(type(exc).__name__, str(exc)) from exc
        self._t_read = time.perf_counter()
        log = self.ticks
        log.compute.append(compute)
        self.period_s = duration.to_sec()
        log.period.append(self.period_s)
        log.success_rate.append(float(state.control_command_success_rate))
        self._cycle += 1
        log.motion_cycle.append(self._cycle)
        self._state = st = self._convert(state)
        log.q.append(st.q)
        log.q_d.append(st.q_commanded)
        if pending is not None:
            raise pending

    def stall_after_write(self, seconds: float) -> None:
        """Fault injection: sleep ``seconds`` between the next ``writeOnce`` and its ``readOnce``."""
        self._stall = float(seconds)

    # -- MotionLifecycle ---------------------------------------------------------------------

    def begin_motion(self) -> None:
        """Open joint-position control (joint impedance); the first command continues ``q_d``."""
        if self._ctrl is not None:
            return
        plf = self._plf
        try:
            ctrl = self.robot.start_joint_position_control(plf.ControllerMode.JointImpedance)
            state, duration = ctrl.readOnce()
        except self._aborts as exc:
            ctrl = None  # noqa: F841 - the traceback keeps this frame: an ActiveControl kept alive holds libfranka's control lock
            raise RobotAborted(type(exc).__name__, str(exc)) from exc
        self._t_read, self._cycle = time.perf_counter(), 0
        self._ctrl, self.period_s = ctrl, duration.to_sec()
        self._cmd = list(state.q_d)
        self._state = self._convert(state)
        self.motions += 1

    def end_motion(self) -> None:
        """Close the motion: the last command again, with ``motion_finished``."""
        ctrl, self._ctrl = self._ctrl, None
        if ctrl is None:
            return
        plf = self._plf
        try:
            last = plf.JointPositions(self._cmd)
            last.motion_finished = True
            ctrl.writeOnce(last)
        except self._aborts as exc:
            ctrl = None  # noqa: F841 - released (see begin_motion)
            raise RobotAborted(type(exc).__name__, str(exc)) from exc
        self._state = self._convert(self._read_idle())

    @property
    def in_motion(self) -> bool:
        """Whether a motion is open."""
        return self._ctrl is not None

    # -- recovery ----------------------------------------------------------------------------

    def recover(self) -> None:
        """``automatic_error_recovery()`` after a reflex; :class:`RobotAborted` when the robot refuses."""
        self._ctrl = None
        try:
            self.robot.automatic_error_recovery()
        except self._aborts as exc:
            raise RobotAborted(type(exc).__name__, str(exc)) from exc
        self._state = self._convert(self._read_idle())

    def close(self) -> None:
        """Drop the connection (and the gripper process)."""
        self._ctrl = None
        if self.gripper is not None:
            self.gripper.close()
        self.robot = None
        self._latency.release()

    # -- helpers -----------------------------------------------------------------------------

    def _read_idle(self, quiet: bool = False) -> Any:
        try:
            return self.robot.read_once()
        except self._aborts as exc:
            if quiet:
                return None
            raise RobotAborted(type(exc).__name__, str(exc)) from exc

    def _convert(self, state: Any) -> RobotState:
        """pylibfranka's state as ours (``q_commanded`` is libfranka's ``q_d``); the last one if ``None``."""
        if state is None:
            return self._state
        width = self.gripper.width if self.gripper is not None else GRIPPER_MAX_WIDTH
        return FrankaState(state, width)


class FrankaState(RobotState):
    """A :class:`RobotState` over one pylibfranka state: ``t``, ``q``, ``dq`` and ``q_commanded`` (libfranka's
    ``q_d``) are read at once, as every tick needs them; ``tau`` (``tau_J``), ``dq_commanded`` (``dq_d``) and
    ``ddq_commanded`` (``ddq_d``), which only a missed cycle or a stop reads, when first asked for (each
    field of the bindings' state is a new list, and the tick has about 300 us)."""

    def __init__(self, state: Any, gripper_width: float) -> None:
        put = object.__setattr__
        put(self, "t", state.time.to_sec())
        put(self, "q", np.array(state.q))
        put(self, "dq", np.array(state.dq))
        put(self, "gripper_width", gripper_width)
        put(self, "q_commanded", np.array(state.q_d))
        put(self, "_raw", state)

    @functools.cached_property
    def tau(self) -> np.ndarray:  # type: ignore[override]
        return np.array(self._raw.tau_J)

    @functools.cached_property
    def dq_commanded(self) -> np.ndarray:  # type: ignore[override]
        return np.array(self._raw.dq_d)

    @functools.cached_property
    def ddq_commanded(self) -> np.ndarray:  # type: ignore[override]
        return np.array(self._raw.ddq_d)
