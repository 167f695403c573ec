"""The robot side of an interaction when the arm runs in the daemon's loop process.

The same interface as :class:`~famhri_rt.interaction.cell.ExecutorCell`
(``scene``, ``frame``, ``execute``, ``config``, ``runs``), so the pipeline
cannot tell: the scene and the robot camera's frame come from the cell's
world brought up to the loop's newest state (:meth:`~.cell.DaemonCell.sync`), and plans run
in the loop (:meth:`Arm.execute`). ``check`` is called before every plan
(the orchestrator raises there when the interaction was cancelled or the arm
e-stopped).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from famhri_rt.dsl.primitives import Plan
from famhri_rt.dsl.scene import Scene
from famhri_rt.executor.config import ExecutorConfig
from famhri_rt.executor.executor import ExecutionResult
from famhri_rt.interaction.interfaces import Frame

from .arm import Arm


class RemoteCell:
    """Scene, robot frame and plan execution over the daemon's :class:`Arm`."""

    def __init__(self, arm: Arm, frames: Any, check: Callable[[], None] = lambda: None,
                 on_run: Callable[[ExecutionResult], None] = lambda r: None) -> None:
        self.arm, self.frames, self.check, self.on_run = arm, frames, check, on_run
        self.config = ExecutorConfig(paced=True)
        self.runs: list[ExecutionResult] = []

    def scene(self) -> Scene:
        """The cell's scene of the loop's newest state."""
        return self.arm.cell.plan_scene()

    def frame(self) -> Frame:
        """The robot camera's frame of the loop's newest state (rendered from the cell's world)."""
        self.arm.cell.sync()
        return self.frames.robot_frame()

    def execute(self, plan: Plan) -> ExecutionResult:
        """Run ``plan`` in the loop, then bring the cell's world up to date."""
        self.check()
        result = self.arm.execute(plan)
        self.arm.cell.sync()
        self.runs.append(result)
        self.on_run(result)
        return result
