"""The simulated Panda as the daemon's robot cell (:class:`~famhri_rt.daemon.cell.RobotCell`).

:class:`SimCell` (scenario, seed) is the spec ``famhri serve --robot sim`` hands the daemon:

- the loop's half (:class:`SimLoop`) builds the scenario's :class:`~.world.World` in the loop process and
  drives it through :class:`~.backend.MujocoPanda` (``mj_step`` stands in for the hardware, the loop's
  clock paces it). The executor's scenes are the daemon's, read from the scene slot
  (:class:`~famhri_rt.daemon.loop_process.LoopChannels`, the world's own scene until the first arrives);
  contacts and the TCP (the world's TCP site, m) come from the world. Its state snapshot is MuJoCo's
  integration state (``mj_getState`` with ``mjSTATE_INTEGRATION``); its time is ``MjData.time`` (s). A
  scene reset builds a new world (the loop then builds a new executor). Nothing aborts here: recovery
  does nothing.
- the daemon's half (:class:`SimDaemon`) keeps a replica world of the same scenario and seed, brought up
  to the loop's newest snapshot for renders, the synthetic user and the judge (:meth:`SimDaemon.sync`),
  and a second copy for the perception feed: the ground-truth scene (:class:`~.executor_channels.SimChannels`)
  of the newest snapshot, at 20 Hz, published to the loop. Plans are verified against the scene of the
  replica now; effects are judged on the replica (:class:`~.judge.Judge`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

#: Snapshot capacity as a multiple of the first scene's state size (a rebuilt scene may have more objects).
SNAPSHOT_ROOM = 4


@dataclass(frozen=True)
class SimCell:
    """The MuJoCo Panda in scenario ``scenario`` (S1..S4), layout ``seed``."""

    scenario: str = "S3"
    seed: int = 1
    arm: str = "panda"
    loop_children: bool = False
    interactive: ClassVar[bool] = True

    def loop(self, slot: Any, cpus: Sequence[int] = ()) -> SimLoop:
        """The loop's half (in the loop process)."""
        return SimLoop(self.scenario, self.seed, slot)

    def daemon(self) -> SimDaemon:
        """The daemon's half; ``ValueError`` for an unknown scenario."""
        return SimDaemon(self.scenario, self.seed)


def _state_spec() -> Any:
    import mujoco

    return mujoco.mjtState.mjSTATE_INTEGRATION


class SimLoop:
    """The world, its backend and the executor's channels, in the loop process (see the module docstring)."""

    def __init__(self, scenario: str, seed: int, slot: Any) -> None:
        self.slot = slot
        self._build(scenario, seed)

    def _build(self, scenario: str, seed: int) -> None:
        import mujoco

        from famhri_rt.daemon.loop_process import LoopChannels

        from .backend import MujocoPanda
        from .executor_channels import SimChannels
        from .world import build_world

        self.world = build_world(scenario, seed)
        self.robot = MujocoPanda(self.world)
        self.perception = self.contacts = self.probe = LoopChannels(self.slot, SimChannels(self.world))
        self._mj, self._spec = mujoco, _state_spec()
        self.state_size = int(mujoco.mj_stateSize(self.world.model, self._spec))
        self.scenario, self.seed = scenario, seed

    def attach(self, executor: Any) -> None:
        """Nothing to attach: the scenes come from the daemon."""

    def write_state(self, out: np.ndarray) -> None:
        """MuJoCo's integration state into ``out``."""
        self._mj.mj_getState(self.world.model, self.world.data, out, self._spec)

    def time(self) -> float:
        """Simulated time (s)."""
        return float(self.world.data.time)

    def tcp(self) -> np.ndarray:
        """The TCP site (m)."""
        return self.world.data.site_xpos[self.world.robot.tcp_site]

    def reset(self, payload: tuple[str, int]) -> bool:
        """A new world of ``(scenario, seed)``; always True (a new backend and channels)."""
        scenario, seed = payload
        self._build(scenario, int(seed))
        return True

    def recover(self) -> None:
        """Nothing: the simulated arm never aborts a motion."""

    def report(self) -> None:
        """Nothing: the daemon's half reads the snapshot."""
        return None

    def info(self) -> dict[str, Any]:
        """The scenario and seed the loop built."""
        return {"scenario": self.scenario, "seed": self.seed}

    def close(self) -> None:
        """Nothing to release."""


class SimDaemon:
    """The replica world, the ground-truth perception feed, the judge and the synthetic user's answers."""

    feeds_loop = True
    no_interactions = ""

    def __init__(self, scenario: str, seed: int) -> None:
        self._spec = _state_spec()
        self.snapshot: Any = None
        self._take(self._replica(scenario, seed))
        self.interactions = self
        self.snapshot_capacity = SNAPSHOT_ROOM * len(self._feed[1])

    # -- the worlds ------------------------------------------------------------------------

    @staticmethod
    def _replica(scenario: str, seed: int) -> tuple[str, int, Any]:
        from .world import build_world

        return scenario, seed, build_world(scenario, seed)  # ValueError for an unknown scenario

    def _take(self, built: tuple[str, int, Any]) -> None:
        import mujoco

        self.scenario, self.seed, self.world = built
        feed_world = dataclasses.replace(self.world, data=mujoco.MjData(self.world.model))
        self._feed = (feed_world, np.zeros(mujoco.mj_stateSize(self.world.model, self._spec)))  # swapped as one

    def bind(self, snapshot: Any, last_row: Callable[[], np.ndarray | None]) -> None:
        """The loop's state snapshot (the tick rows are not needed)."""
        self.snapshot = snapshot

    def sync(self, world: Any = None) -> Any:
        """Copy the newest simulation state into ``world`` (the replica by default) and return it."""
        import mujoco

        w = self.world if world is None else world
        state = np.zeros(mujoco.mj_stateSize(w.model, self._spec))
        if self.snapshot is not None and self.snapshot.read(state):
            mujoco.mj_setState(w.model, w.data, state, self._spec)
            mujoco.mj_forward(w.model, w.data)
        return w

    # -- DaemonCell ------------------------------------------------------------------------

    def perceive(self) -> Any:
        """The ground-truth scene of the newest snapshot (None until the loop published one)."""
        import mujoco

        from .executor_channels import SimChannels

        world, state = self._feed
        if self.snapshot is None or not self.snapshot.read(state):
            return None
        mujoco.mj_setState(world.model, world.data, state, self._spec)
        mujoco.mj_forward(world.model, world.data)
        return SimChannels(world).latest()

    def plan_scene(self) -> Any:
        """The ground-truth scene of the replica brought up to date."""
        from .executor_channels import SimChannels

        return SimChannels(self.sync()).latest()

    def checks(self) -> Sequence[Any]:
        """None beyond the linter's own (its kinematic pass included)."""
        return ()

    def judge(self) -> Any:
        """A :class:`~.judge.Judge` over the replica, its starting places recorded now."""
        from .judge import Judge

        return Judge(self.sync())

    def prepare_reset(self, scenario: str | None, seed: int | None) -> tuple[str, int, Any]:
        """The new replica (built now: ``ValueError`` for an unknown scenario, before the loop is asked)."""
        return self._replica(scenario or self.scenario, self.seed if seed is None else int(seed))

    def loop_payload(self, prepared: tuple[str, int, Any]) -> tuple[str, int]:
        """What the loop needs of a prepared reset: ``(scenario, seed)``."""
        return prepared[0], prepared[1]

    def commit_reset(self, prepared: tuple[str, int, Any]) -> None:
        """Take the new replica."""
        self._take(prepared)

    def loop_report(self, report: Any) -> None:
        """Nothing is reported: the snapshot says it all."""

    def run_metrics(self) -> dict[str, Any]:
        """None beyond the executor's."""
        return {}

    def status(self) -> dict[str, Any]:
        """``robot``, ``scenario``, ``seed``."""
        return {"robot": "sim", "scenario": self.scenario, "seed": self.seed}

    # -- Interactions ----------------------------------------------------------------------

    def object_ids(self) -> list[str]:
        """The replica's object ids."""
        from .executor_channels import SimChannels

        return SimChannels(self.world).latest().ids

    def confirmer(self, looks: list[Any]) -> Any:
        """The synthetic user's truthful answers, hovering at the replica's TCP."""
        from .user.confirmer import SimConfirmer

        world = self.world
        return SimConfirmer(looks, hover=lambda: world.tcp_pose()[0])
