"""Fault injection on the simulated Panda: each case ends in a safe stop or a refusal with the right code.

After a stop the arm is at rest (measured joint speeds under 1e-3 rad/s) and
the brake broke no limit (the joint monitor checked every commanded state of
the stop). A refusal happens before anything moves: the arm is where it started.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from famhri_rt.appendix import COMMANDS
from famhri_rt.dsl.analysis import analyse
from famhri_rt.executor.executor import Executor
from famhri_rt.robot import READY_Q
from famhri_rt.sim import faults
from famhri_rt.sim.backend import MujocoPanda
from famhri_rt.sim.executor_channels import SimChannels
from famhri_rt.sim.world import build_world
from famhri_rt.skills.reachability import ReachabilityCheck


def _setup(scenario: str = "S3", seed: int = 1):  # type: ignore[no-untyped-def]
    world = build_world(scenario, seed)
    channels = SimChannels(world)
    robot = MujocoPanda(world)
    return world, channels, robot, Executor(robot, channels, channels, channels)


def _assert_stopped_at_rest(robot: MujocoPanda, result) -> None:  # type: ignore[no-untyped-def]
    assert not result.completed
    assert result.stop is not None and result.stop.rest_tick is not None
    assert result.stop_violations == []
    for _ in range(50):  # the servo settles on the held command
        robot.step()
    assert float(np.max(np.abs(robot.read_state().dq))) < 1e-3


@pytest.mark.slow
def test_obstacle_dropped_into_the_path_stops_the_arm() -> None:
    world, channels, robot, ex = _setup()
    scene = channels.latest()
    plan = analyse(json.dumps(COMMANDS["put_on_plate"][1](scene)), scene).plan
    dropped: list[int] = []

    def drop(k: int) -> None:
        seg = ex.segment
        if not dropped and seg is not None and seg.name == "carry" and ex.ctrl.reference.state.v @ ex.ctrl.reference.state.v > 0.01:
            ref = ex.ctrl.reference.state
            ahead = ref.p + 0.12 * ref.v / np.linalg.norm(ref.v)
            faults.drop_obstacle(world, "obstacle_1", (float(ahead[0]), float(ahead[1]), float(ahead[2])))
            dropped.append(k)

    ex.on_tick.append(drop)
    result = ex.run(plan)
    assert dropped, "the carry segment never ran"
    assert [f.code for f in result.faults] in (["FLT520"], ["FLT507"], ["FLT514"])
    _assert_stopped_at_rest(robot, result)
    assert ex.kin is not None


@pytest.mark.slow
def test_injected_tick_overrun_is_a_deadline_fault() -> None:
    world, channels, robot, ex = _setup()
    scene = channels.latest()
    plan = analyse(json.dumps(COMMANDS["put_on_plate"][1](scene)), scene).plan
    ex.overrun_ticks = {1500}
    result = ex.run(plan)
    assert [f.code for f in result.faults] == ["FLT508"]
    assert result.faults[0].tick == 1500
    _assert_stopped_at_rest(robot, result)


def test_target_beyond_the_joint_limits_is_refused() -> None:
    world, channels, robot, ex = _setup("S2", 1)
    scene = channels.latest()
    text = json.dumps([{"OpenGripper": []}, {"pick": "cup_1"}, {"CloseGripper": []}, {"Rotate": [[180]]}, {"Rotate": [[180]]}])
    a = analyse(text, scene, extra_checks=[ReachabilityCheck()])
    assert not a.ok
    assert "FAM403" in [d.code for d in a.diagnostics if d.is_error]
    assert robot.read_state().t == 0.0  # nothing moved


def test_move_into_the_table_is_refused_before_anything_moves() -> None:
    world, channels, robot, ex = _setup("S3", 1)
    scene = channels.latest()
    text = json.dumps([{"OpenGripper": []}, {"pick": "fruit_1"}, {"CloseGripper": []}, {"MoveXYZ": [[-0.5, 0, 0]]}])
    a = analyse(text, scene, extra_checks=[ReachabilityCheck()])
    errors = [(d.code, d.step) for d in a.diagnostics if d.is_error]
    assert ("FAM302", 3) in errors
    assert np.allclose(robot.read_state().q, READY_Q)
