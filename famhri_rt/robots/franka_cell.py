"""A Franka Research 3 as the daemon's robot cell (:class:`~famhri_rt.daemon.cell.RobotCell`).

:class:`FrankaCell` (host, scene file) is the spec ``famhri serve --robot franka:HOST --arm fr3 --scene
SCENE.json`` hands the daemon. The pieces are :mod:`.franka_session`'s, composed for a long-running loop:

- the loop's half (:class:`FrankaLoop`) is built in the loop process's loop thread: the gripper process
  (:class:`~.franka_gripper.FrankaGripper`, moved off the loop's CPU and out of its real-time class, which
  a child inherits), then the arm (:class:`~.franka.FrankaArm`: libfranka raises this thread to
  ``SCHED_FIFO`` 99), then, unless the arm is there already, the verified joint move to the ready pose
  (:mod:`.joint_move`). The executor's scenes are the scene file's, republished at 20 Hz with a held object
  following the measured TCP (:class:`~.scene_feed.SceneFileFeed`); there are no contacts and no TCP probe.
  Between plans :meth:`FrankaArm.step` only reads the state (``read_once``): nothing is commanded. The TCP
  of a tick row is the forward kinematics of the measured ``q`` (m, base frame), recomputed every
  :data:`TCP_EVERY` ticks (one evaluation costs about 20 us here, a tenth of libfranka's budget); its time
  is the robot's (s). A robot abort (a reflex: FLT526) is undone only by :meth:`FrankaLoop.recover`
  (libfranka's ``automatic_error_recovery``), which the daemon calls on ``POST /reset``; nothing here
  retries a motion. A scene reset starts the feed again from the reloaded file.
- the daemon's half (:class:`FrankaDaemon`) has no ground truth and no robot camera: the scene it
  verifies plans against and serves on ``GET /scene`` is the feed's scene as the loop last reported it
  (after each run and reset; the file's at the start) with the TCP of the newest tick row. Plans are
  verified with the FR3's reachability (:class:`~famhri_rt.skills.reachability.ReachabilityCheck` under
  the arm's limits, from the commanded joint position now), as ``famhri run-plan --robot franka`` does.
  Effects are not judged, and interactions are refused (:attr:`FrankaDaemon.no_interactions`). A run's
  libfranka figures (:func:`~.franka_session.franka_metrics`) come from its cycle log, which the loop
  hands over after the run and then clears (it grows by every cycle of a motion).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

#: Ticks between two forward-kinematics evaluations of the measured TCP in the tick rows.
TCP_EVERY = 10
#: The fields of :class:`~.franka.TickLog` a run's report carries to the daemon.
CYCLE_FIELDS = ("compute", "period", "success_rate", "motion_cycle", "q", "q_d")
#: Why ``POST /interactions`` is refused on this cell (409).
NO_INTERACTIONS = "interactions need a robot camera, and none is configured on this path"


@dataclass(frozen=True)
class FrankaCell:
    """An FR3 at ``host`` through libfranka, its scene from the file ``scene`` (see the module docstring).

    ``realtime``: libfranka's ``RealtimeConfig`` (``ignore`` | ``enforce``); ``go_ready``: make the
    verified move to the ready pose when the loop starts; ``gripper``: connect the Franka Hand."""

    host: str
    scene: str
    realtime: str = "ignore"
    go_ready: bool = True
    gripper: bool = True
    arm: str = "fr3"
    loop_children: bool = True
    interactive: ClassVar[bool] = False

    def loop(self, slot: Any, cpus: Sequence[int] = ()) -> FrankaLoop:
        """The loop's half (in the loop thread: the arm is opened here)."""
        return FrankaLoop(self, cpus)

    def daemon(self) -> FrankaDaemon:
        """The daemon's half; ``ValueError`` (:class:`~famhri_rt.dsl.scene_io.SceneError`) for a bad scene file."""
        return FrankaDaemon(self)


def off_loop(pid: int, cpus: Sequence[int]) -> None:
    """Move every thread of process ``pid`` to ``SCHED_OTHER`` and onto ``cpus`` (none: keep the affinity).

    A process started from the loop inherits its real-time class and its CPU; the main thread goes first, so
    a thread it starts meanwhile inherits the new settings, and every thread listed after is set too."""
    tids = [pid] + [int(t) for t in os.listdir(f"/proc/{pid}/task") if int(t) != pid]
    for tid in tids:
        try:
            os.sched_setscheduler(tid, os.SCHED_OTHER, os.sched_param(0))
            if cpus:
                os.sched_setaffinity(tid, set(cpus))
        except (OSError, AttributeError):  # the thread ended meanwhile, or no such call here
            pass


class FrankaLoop:
    """The arm, its gripper process and the scene-file feed, in the loop thread (see the module docstring)."""

    contacts = None
    probe = None
    state_size = 0

    def __init__(self, spec: FrankaCell, cpus: Sequence[int] = ()) -> None:
        from famhri_rt.dsl.scene_io import load_scene
        from famhri_rt.robot import READY_Q
        from famhri_rt.safety.limits import arm_model

        from .franka import FrankaArm
        from .franka_gripper import FrankaGripper
        from .franka_session import collector_off
        from .joint_move import plan_joint_move, run_joint_move
        from .scene_feed import SceneFileFeed

        scene = load_scene(spec.scene)
        gripper = FrankaGripper(spec.host) if spec.gripper else None
        if gripper is not None:
            off_loop(int(gripper.process.pid), cpus)
        try:
            self.robot = FrankaArm(spec.host, spec.realtime, gripper)
        except BaseException:
            if gripper is not None:
                gripper.close()
            raise
        self.ready_move_s = 0.0
        try:
            if spec.go_ready:
                st = self.robot.read_state()
                start = st.q_commanded if st.q_commanded is not None else st.q
                if float(np.max(np.abs(start - READY_Q))) > 1e-3:
                    move = plan_joint_move(start, READY_Q, arm_model(spec.arm))
                    with collector_off():
                        run_joint_move(self.robot, move)
                    self.ready_move_s = move.duration
        except BaseException:
            self.close()
            raise
        self.robot.ticks.clear()
        self.perception = self.feed = SceneFileFeed(scene, self.robot)
        self.host = spec.host
        self._n = 0
        self._tcp = self.feed.kin.tcp_pose(self.robot.read_state().q).translation.copy()

    def attach(self, executor: Any) -> None:
        """The feed's held object is the executor's."""
        self.feed.executor = executor

    def write_state(self, out: np.ndarray) -> None:
        """Never called: there is no snapshot (``state_size`` 0)."""

    def time(self) -> float:
        """The robot's time (s)."""
        return float(self.robot.read_state().t)

    def tcp(self) -> np.ndarray:
        """The measured TCP (m), recomputed every :data:`TCP_EVERY` calls."""
        self._n += 1
        if self._n >= TCP_EVERY:
            self._n = 0
            self._tcp = self.feed.kin.tcp_pose(self.robot.read_state().q).translation.copy()
        return self._tcp

    def reset(self, payload: Any) -> bool:
        """Start the feed again from ``payload`` (the reloaded scene file); the arm and executor stay."""
        self.feed.reset(payload)
        return False

    def recover(self) -> None:
        """``automatic_error_recovery`` (:class:`~famhri_rt.robot.RobotAborted` when the robot refuses)."""
        self.robot.recover()

    def report(self) -> dict[str, Any]:
        """The feed's scene now (objects where the loop last saw them, the held one included) and the last
        run's cycle log as arrays (``cycles``: :class:`~.franka.TickLog`'s fields), which is then cleared: the
        log grows by every cycle of a motion, and its figures are computed in the daemon, not here."""
        log = self.robot.ticks
        cycles = {f: np.asarray(getattr(log, f)) for f in CYCLE_FIELDS if hasattr(log, f)}
        log.clear()
        return {"scene": self.feed.latest(), "cycles": cycles}

    def info(self) -> dict[str, Any]:
        """The robot, what libfranka granted the loop thread (``scheduling.robot_thread``), and the ready move's
        duration (s)."""
        return {"robot": f"franka:{self.host}", "scheduling": {"robot_thread": self.robot.scheduling},
                "ready_move_s": round(self.ready_move_s, 3)}

    def close(self) -> None:
        """Drop the connection and end the gripper process."""
        self.robot.close()


class FrankaDaemon:
    """The scene file as the loop reports it, the FR3's reachability check, no judge, no interactions."""

    feeds_loop = False
    snapshot_capacity = 0
    interactions = None
    no_interactions = NO_INTERACTIONS

    def __init__(self, spec: FrankaCell) -> None:
        from famhri_rt.dsl.scene_io import load_scene
        from famhri_rt.safety.limits import arm_model

        self.spec, self.arm = spec, arm_model(spec.arm)
        self._reported = self._scene = load_scene(spec.scene)  # SceneError (a ValueError) names the file
        self._tcp: np.ndarray | None = None
        self._cycles: dict[str, np.ndarray] = {}
        self._last_row: Callable[[], np.ndarray | None] = lambda: None
        self._status = {"robot": f"franka:{spec.host}", "scenario": None, "seed": None, "scene_file": spec.scene}

    def bind(self, snapshot: Any, last_row: Callable[[], np.ndarray | None]) -> None:
        """The newest tick row gives the TCP (there is no snapshot)."""
        self._last_row = last_row

    def sync(self) -> None:
        """Nothing: there is no copy of the robot on this side."""

    def perceive(self) -> Any:
        """The last reported scene with the newest row's TCP (a new scene only when the TCP moved 0.1 mm)."""
        row = self._last_row()
        if row is None:
            return self._scene
        tcp = row[20:23]
        if self._tcp is None or float(np.max(np.abs(tcp - self._tcp))) > 1e-4:
            self._tcp = tcp.copy()
            self._scene = self._reported.model_copy(update={"tcp": tuple(float(v) for v in tcp)})
        return self._scene

    def plan_scene(self) -> Any:
        """The scene now (:meth:`perceive`)."""
        return self.perceive()

    def checks(self) -> Sequence[Any]:
        """The FR3's reachability from the commanded joint position now (a new check per plan)."""
        from famhri_rt.executor.config import ExecutorConfig
        from famhri_rt.robot import READY_Q
        from famhri_rt.skills.reachability import ReachabilityCheck

        row = self._last_row()
        start = READY_Q if row is None else row[6:13].copy()
        return [ReachabilityCheck(ExecutorConfig(arm=self.arm).skills, start_q=start, arm=self.arm)]

    def judge(self) -> None:
        """None: a real cell has no ground truth to judge effects on."""
        return None

    def prepare_reset(self, scenario: str | None, seed: int | None) -> Any:
        """The scene file reloaded; ``ValueError`` for a scenario or seed (the scene is the file's)."""
        from famhri_rt.dsl.scene_io import load_scene

        if scenario is not None or seed is not None:
            field = "scenario" if scenario is not None else "seed"
            raise ValueError(f"{field}: on the Franka the scene is the file {self.spec.scene}; "
                             "POST /scene/reset without a body reloads it")
        return load_scene(self.spec.scene)

    def loop_payload(self, prepared: Any) -> Any:
        """The reloaded scene."""
        return prepared

    def commit_reset(self, prepared: Any) -> None:
        """Serve the reloaded scene (the TCP is filled in again from the next row)."""
        self._reported = self._scene = prepared
        self._tcp = None

    def loop_report(self, report: dict[str, Any] | None) -> None:
        """The feed's scene and the cycle log after a run or a reset."""
        if report is not None:
            self._reported, self._tcp = report["scene"], None
            self._cycles = report["cycles"]

    def run_metrics(self) -> dict[str, Any]:
        """libfranka's figures of the last run (:func:`~.franka_session.franka_metrics` of its cycle log:
        ``success_rate_min``, ``missed_states``, our tick from ``readOnce`` to ``writeOnce``,
        ``tracking_max_mm``), computed here in the daemon; then forgotten."""
        from .franka import TickLog
        from .franka_session import franka_metrics

        cycles, self._cycles = self._cycles, {}
        log = TickLog(**{f: list(v) for f, v in cycles.items()})
        return franka_metrics(log)

    def status(self) -> dict[str, Any]:
        """``robot``, ``scenario`` and ``seed`` (None), ``scene_file``."""
        return self._status
