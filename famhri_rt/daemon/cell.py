"""The robot cell the daemon is handed: what it needs of the robot, on either side of the process boundary.

The composition root (``famhri serve``, the tests) picks the robot and hands the daemon a
:class:`RobotCell`: a frozen, picklable spec (the loop process is ``spawn``ed, so the spec travels to it
as an argument). Nothing under ``famhri_rt/daemon/`` knows which robot it is; the simulation's cell is
:class:`famhri_rt.sim.daemon_cell.SimCell`, the Franka's :class:`famhri_rt.robots.franka_cell.FrankaCell`.

A spec builds two halves:

- :meth:`RobotCell.loop` runs *inside the loop process, in the loop thread* (libfranka raises the thread
  that opens the robot to ``SCHED_FIFO`` 99) and returns a :class:`LoopCell`: the robot backend and the
  executor's channels, the state snapshot the daemon copies (or none), the TCP (m, base frame) and the
  robot's time (s) of each tick row, the recovery after a robot abort, and the scene reset;
- :meth:`RobotCell.daemon` runs in the daemon and returns a :class:`DaemonCell`: the perceived scene at
  20 Hz (published to the loop through the :class:`~.shared.SceneSlot` where the loop reads it from
  there), the scene a submitted plan is verified against and its extra checks, the judge of a run's
  effects (or none), the interactions' world and answers (or why there are none), the scene reset.

Messages the two halves exchange go through the loop's command pipe (:mod:`.loop_process`): the reset
:meth:`DaemonCell.prepare_reset` prepares reaches :meth:`LoopCell.reset` as :meth:`DaemonCell.loop_payload`, and what
:meth:`LoopCell.report` returns after each run and reset reaches :meth:`DaemonCell.loop_report`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:
    from famhri_rt.dsl.scene import Scene
    from famhri_rt.executor.executor import Executor
    from famhri_rt.robot import RobotBackend

    from .shared import SceneSlot, Snapshot


@runtime_checkable
class LoopCell(Protocol):
    """The loop process's side of the robot (see the module docstring). Nothing here may block a tick but
    :meth:`RobotBackend.step`; :meth:`reset`, :meth:`recover` and :meth:`report` run between plans."""

    robot: RobotBackend
    perception: Any  # the executor's scene channel: ``latest() -> Scene``
    contacts: Any  # ``contacts() -> list[Contact]`` or None
    probe: Any  # ``tcp_position() -> np.ndarray`` or None
    #: Values of the state snapshot written every few ticks (0: none; then :meth:`write_state` is never called).
    state_size: int

    def attach(self, executor: Executor) -> None:
        """Told of the executor built over this cell (a scene feed may follow its held object)."""
        ...

    def write_state(self, out: np.ndarray) -> None:
        """Copy the robot's state (``state_size`` values) into ``out``."""
        ...

    def time(self) -> float:
        """The robot's time now (s)."""
        ...

    def tcp(self) -> np.ndarray:
        """The measured TCP now (m, base frame; 3 values)."""
        ...

    def reset(self, payload: Any) -> bool:
        """Apply a scene reset; True when the robot backend and channels were replaced (the loop then builds a
        new executor over them). ``ValueError``/``KeyError`` for a payload it cannot apply."""
        ...

    def recover(self) -> None:
        """Make the robot take motions again after it aborted one (:class:`~famhri_rt.robot.RobotAborted`
        when it refuses). Never moves the arm."""
        ...

    def report(self) -> Any:
        """What the daemon's half should know after a run or a reset (picklable), or None."""
        ...

    def info(self) -> dict[str, Any]:
        """Facts for ``GET /status`` (JSON values), sent once when the loop is ready."""
        ...

    def close(self) -> None:
        """Release the robot and any process the cell started."""
        ...


@runtime_checkable
class Interactions(Protocol):
    """What an interaction needs of the cell: the world the user, the frames and the judge see."""

    scenario: str
    seed: int
    world: Any

    def sync(self) -> Any:
        """Bring :attr:`world` up to the loop's newest state; returns it."""
        ...

    def object_ids(self) -> list[str]:
        """The ids of the scene's objects now (what a look may name)."""
        ...

    def confirmer(self, looks: list[Any]) -> Any:
        """The synthetic user's answers for ``looks`` (a :class:`~famhri_rt.interaction.interfaces.Confirmer`)."""
        ...


@runtime_checkable
class DaemonCell(Protocol):
    """The daemon's side of the robot (see the module docstring)."""

    #: Whether :meth:`perceive`'s scene goes to the loop through the scene slot.
    feeds_loop: bool
    #: Values the state snapshot must hold (the largest :attr:`LoopCell.state_size` to come; 0: none).
    snapshot_capacity: int
    #: Interactions on this cell, or None (then :attr:`no_interactions` says why).
    interactions: Interactions | None
    no_interactions: str

    def bind(self, snapshot: Snapshot, last_row: Callable[[], np.ndarray | None]) -> None:
        """Told where the loop's state snapshot and newest tick row are (before :meth:`perceive`)."""
        ...

    def sync(self) -> Any:
        """Bring the daemon's copy of the robot up to the loop's newest state (nothing without one)."""
        ...

    def perceive(self) -> Scene | None:
        """One perception step (20 Hz, the daemon's feed thread): the scene now, or None before there is one."""
        ...

    def plan_scene(self) -> Scene:
        """The scene a submitted plan is verified against, and compiled from at its start."""
        ...

    def checks(self) -> Sequence[Any]:
        """Extra verifier checks of ``POST /plans`` (e.g. reachability under the arm's limits)."""
        ...

    def judge(self) -> Any:
        """A judge of a run's intended effects, made before the run (``judge(effects, completed)`` after it),
        or None where effects cannot be judged (no ground truth)."""
        ...

    def prepare_reset(self, scenario: str | None, seed: int | None) -> Any:
        """Check a scene reset and prepare it (``ValueError`` naming the field when it cannot); nothing changes
        until :meth:`commit_reset`."""
        ...

    def loop_payload(self, prepared: Any) -> Any:
        """The picklable part of a prepared reset that :meth:`LoopCell.reset` receives."""
        ...

    def commit_reset(self, prepared: Any) -> None:
        """The loop applied the reset: take it on this side too."""
        ...

    def loop_report(self, report: Any) -> None:
        """What :meth:`LoopCell.report` returned (after each run and reset)."""
        ...

    def run_metrics(self) -> dict[str, Any]:
        """The robot's own figures of the last run (merged into the run's metrics; ``{}`` for none)."""
        ...

    def status(self) -> dict[str, Any]:
        """Fields of ``GET /status`` (``robot``, ``scenario``, ``seed``, ...); cheap, called at 100 Hz."""
        ...


@runtime_checkable
class RobotCell(Protocol):
    """The spec the composition root hands the daemon: frozen and picklable (see the module docstring)."""

    #: The arm model's name (``panda`` | ``fr3``): the job process's and the executor's limits.
    arm: str
    #: Whether the loop process starts processes of its own (a gripper process): it is then not a
    #: ``multiprocessing`` daemon process, which may have no children.
    loop_children: bool
    #: Whether the daemon half offers interactions (the composition root then loads the language agents).
    interactive: bool

    def loop(self, slot: SceneSlot, cpus: Sequence[int]) -> LoopCell:
        """Build the loop's half, in the loop thread; ``cpus``: where processes it starts may run (off the loop's)."""
        ...

    def daemon(self) -> DaemonCell:
        """Build the daemon's half (``ValueError`` for a spec that cannot be built, e.g. an unknown scenario)."""
        ...
