"""The robot side of an interaction: its scene, its camera frame, and an executor that runs plans.

:class:`ExecutorCell` owns one :class:`~famhri_rt.executor.executor.Executor`
over a robot backend and the perception, contact and TCP channels (MuJoCo in
the simulation, the arm later); every plan, a hover or the command's, runs
through it, from the state the arm is in. ``frame`` is a callable that gives
the robot camera's current :class:`~.interfaces.Frame`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from famhri_rt.dsl.primitives import Plan
from famhri_rt.dsl.scene import Scene
from famhri_rt.executor.config import ExecutorConfig
from famhri_rt.executor.executor import ExecutionResult, Executor

from .interfaces import Frame


class ExecutorCell:
    """Scene, robot frame and plan execution over one executor."""

    def __init__(self, robot: Any, channels: Any, frame: Callable[[], Frame], config: ExecutorConfig | None = None) -> None:
        self.channels = channels
        self._frame = frame
        self.executor = Executor(robot, channels, channels, channels, config or ExecutorConfig())
        self.runs: list[ExecutionResult] = []

    @property
    def config(self) -> ExecutorConfig:
        """The executor's configuration (its skills' geometry is the verifier's too)."""
        return self.executor.cfg

    def scene(self) -> Scene:
        """The scene perception gives now."""
        return self.channels.latest()

    def frame(self) -> Frame:
        """The robot camera's frame now."""
        return self._frame()

    def execute(self, plan: Plan) -> ExecutionResult:
        """Run ``plan`` (verified) to its end or a safe stop."""
        result = self.executor.run(plan)
        self.runs.append(result)
        return result
