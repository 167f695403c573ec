"""The robot interface: what the control loop reads from and writes to an arm.

The loop never knows whether MuJoCo or hardware is behind it. A backend is
driven once per control period ``dt`` (s): the loop reads a :class:`RobotState`,
writes one :class:`JointCommand` (and, when it changes, a
:class:`GripperCommand`), then calls :meth:`RobotBackend.step` (simulated time:
advance physics by ``dt``) or lets the backend pace to the wall clock.

Units: joint positions rad, velocities rad/s, torques Nm, gripper width m (the
distance between the fingers, 0-0.08 m), gripper force N, time s.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

#: Franka "ready" pose (rad).
READY_Q: np.ndarray = np.array([0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])

#: Joint names of the arm, base to flange, as in ``panda.urdf``.
ARM_JOINTS: tuple[str, ...] = tuple(f"panda_joint{i}" for i in range(1, 8))

#: Gripper opening range (m, distance between the fingers).
GRIPPER_MAX_WIDTH: float = 0.08


@dataclass(frozen=True)
class RobotState:
    """Measured state at time ``t`` (s): ``q`` (rad), ``dq`` (rad/s), gripper width (m)."""

    t: float
    q: np.ndarray
    dq: np.ndarray
    gripper_width: float
    tau: np.ndarray = field(default_factory=lambda: np.zeros(7))
    #: The position the robot was last commanded (rad; libfranka's ``q_d``), where the robot reports it: a run
    #: starts its command stream there, so the first command continues the last one without a jump.
    q_commanded: np.ndarray | None = None
    #: The robot's commanded velocity (rad/s) and acceleration (rad/s^2), libfranka's ``dq_d`` and ``ddq_d``:
    #: after a cycle the loop missed, what the robot extrapolated (see ``Controller.catch_up``).
    dq_commanded: np.ndarray | None = None
    ddq_commanded: np.ndarray | None = None


@dataclass(frozen=True)
class JointCommand:
    """Joint-space set-point for one control period.

    ``q`` (rad) and ``dq`` (rad/s) are tracked by the backend's joint servo;
    ``tau_ff`` (Nm) is an optional feed-forward torque added on top.
    """

    q: np.ndarray
    dq: np.ndarray
    tau_ff: np.ndarray | None = None


@dataclass(frozen=True)
class GripperCommand:
    """Drive the fingers towards ``width`` (m) with at most ``force`` (N) of squeeze."""

    width: float
    force: float = 70.0


@runtime_checkable
class Brakes(Protocol):
    """The joints' holding brakes, which a backend may offer besides :class:`RobotBackend`.

    The executor engages them once a stop for a fault of the drive chain (the
    joints cannot follow, or their readings went stale) has brought the command
    to rest: a servo that cannot be trusted to hold must not be the only thing
    holding the arm. A run releases them before it starts.
    """

    @property
    def brakes_engaged(self) -> bool:
        """Whether the brakes hold the joints."""
        ...

    def engage_brakes(self) -> None:
        """Lock every arm joint where it is."""
        ...

    def release_brakes(self) -> None:
        """Free the joints again."""
        ...


class BrakesPassThrough:
    """For a backend that wraps another (``self.inner``): its :class:`Brakes`, passed through."""

    inner: object

    @property
    def brakes_engaged(self) -> bool:
        """The inner backend's brakes (False without any)."""
        return isinstance(self.inner, Brakes) and self.inner.brakes_engaged

    def engage_brakes(self) -> None:
        """Pass through (nothing without brakes)."""
        if isinstance(self.inner, Brakes):
            self.inner.engage_brakes()

    def release_brakes(self) -> None:
        """Pass through (nothing without brakes)."""
        if isinstance(self.inner, Brakes):
            self.inner.release_brakes()


class RobotAborted(RuntimeError):
    """The robot refused or aborted the motion (a Franka reflex, a lost connection, a libfranka error).

    Raised by a backend's :meth:`RobotBackend.step` (or ``begin_motion``); ``kind`` is the exception class of
    the robot's library (``ControlException``, ``NetworkException``, ...), ``reason`` its message (libfranka
    names the reflex, e.g. ``communication_constraints_violation``). After it the robot takes no commands
    until it is recovered: the executor ends the run with FLT526 and commands no stop.
    """

    def __init__(self, kind: str, reason: str) -> None:
        super().__init__(f"{kind}: {reason}")
        self.kind, self.reason = kind, reason


@runtime_checkable
class MotionLifecycle(Protocol):
    """A backend that must be told where a motion starts and ends (libfranka's active control).

    :meth:`begin_motion` opens the robot's joint-position control before a run's first command;
    :meth:`end_motion` closes it after the last (the last command again, with ``motion_finished``). The
    executor calls both around every run, safe stop included; a backend without them needs neither.
    """

    def begin_motion(self) -> None:
        """Open the motion; the next :meth:`RobotBackend.read_state` is its first state."""
        ...

    def end_motion(self) -> None:
        """Close the motion with the last command (the arm is at rest)."""
        ...


@runtime_checkable
class RobotPaced(Protocol):
    """A backend whose :meth:`RobotBackend.step` blocks until the robot's next state (the Franka at 1 kHz).

    The executor's clock then never waits (a second wall-clock grid would delay the command against the
    robot's cycle); ``period_s`` is the time the robot says passed between the last two states it read
    (libfranka's ``Duration``): above ``dt``, states were sent that the loop never read.

    ``step(between)`` runs ``between()`` after the command is sent and before the next state is awaited:
    the loop's work that need not delay the command (the scene poll) goes there, into the time the loop
    would otherwise wait, so the strict part of a tick (state in, command out) stays short. Whatever
    ``between`` raises is raised once the cycle is complete.
    """

    @property
    def period_s(self) -> float:
        """Robot time between the last two states read (s)."""
        ...

    def step(self, between: Callable[[], None] | None = None) -> None:
        """Send the command, run ``between``, wait for the robot's next state."""
        ...


@runtime_checkable
class RobotBackend(Protocol):
    """What a robot (simulated or real) offers the control loop."""

    @property
    def dt(self) -> float:
        """Control period (s); 0.001 for the Panda."""
        ...

    def read_state(self) -> RobotState:
        """The latest measured state."""
        ...

    def write_command(self, cmd: JointCommand) -> None:
        """Set the joint command applied until the next one."""
        ...

    def command_gripper(self, cmd: GripperCommand) -> None:
        """Start moving the gripper; it keeps the command until the next one."""
        ...

    def step(self) -> None:
        """Advance by one control period (simulated time) or wait for it (hardware)."""
        ...
