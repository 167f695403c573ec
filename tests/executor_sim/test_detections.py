"""The detections of the measured state, the scene and the loop, on the simulated Panda.

Each case injects one fault into a short run (a 15 cm move up on scenario S2)
at a chosen tick and checks the code, the tick it was raised at, and that the
arm then came to rest within the brake bound with no commanded limit broken
on the way. The slow cases run a pick and a carry.
"""

from __future__ import annotations

import json
import threading

import numpy as np
import pytest

from famhri_rt.appendix import COMMANDS
from famhri_rt.dsl.analysis import analyse
from famhri_rt.executor.executor import ExecutionResult, Executor
from famhri_rt.motion.brake import BRAKE_TIME_BOUND
from famhri_rt.safety.stale_sensor import STALE_TICKS
from famhri_rt.sim import faults, loop_faults
from famhri_rt.sim.backend import MujocoPanda
from famhri_rt.sim.executor_channels import SimChannels
from famhri_rt.sim.world import build_world

#: Pad friction that lets a held object slip out. The issue's 0.05 does not: the fingers squeeze with 70 N
#: each, so 2 x 70 N x 0.05 = 7 N of friction holds the 0.8 N fruit (a run with 0.05 completes); below
#: 0.8 / 140 = 0.006 the fruit's weight alone wins.
SLIP_FRICTION = 0.002
MOVE_UP = [{"action": "move", "offset": {"up": 0.15}}]
AT = 300  # tick of the injection: the arm is moving up


def _run(steps: list[dict[str, object]], scenario: str = "S2", seed: int = 1, sensors: bool = False,
         dropout: bool = False, setup=None) -> tuple[Executor, ExecutionResult, MujocoPanda]:  # type: ignore[no-untyped-def]
    world = build_world(scenario, seed)
    channels = SimChannels(world)
    robot = MujocoPanda(world)
    backend = faults.FaultySensors(robot) if sensors else robot
    perception = loop_faults.PerceptionDropout(channels) if dropout else channels
    ex = Executor(backend, perception, channels, channels)  # type: ignore[arg-type]
    scene = channels.latest()
    plan = analyse(json.dumps(steps), scene).plan
    assert plan is not None
    if setup is not None:
        setup(ex, world, backend, perception)
    return ex, ex.run(plan), robot


def _assert_stopped_at_rest(robot: MujocoPanda, result: ExecutionResult, measured: bool = True) -> None:
    """The command came to rest within the brake bound, within the limits (and, if ``measured``, the arm too)."""
    assert not result.completed
    assert result.stop is not None and result.stop.rest_tick is not None
    assert (result.stop.rest_tick - result.stop.start_tick) * robot.dt <= BRAKE_TIME_BOUND
    assert result.stop_violations == []
    if not measured:
        return
    for _ in range(50):
        robot.step()
    assert float(np.max(np.abs(robot.read_state().dq))) < 1e-3


def test_request_stop_from_an_on_tick_hook() -> None:
    def setup(ex, world, backend, perception):  # type: ignore[no-untyped-def]
        ex.on_tick.append(lambda k: ex.request_stop("operator e-stop") if k == AT else None)

    ex, result, robot = _run(MOVE_UP, setup=setup)
    assert [(f.code, f.tick) for f in result.faults] == [("FLT521", AT)]
    assert result.faults[0].detail == "operator e-stop"
    assert result.stop is not None and result.stop.fault.detail == "operator e-stop"
    _assert_stopped_at_rest(robot, result)
    assert not ex.request_stop("after the run")  # nothing to stop any more


def test_request_stop_from_another_thread() -> None:
    go = threading.Event()
    answer: list[tuple[bool, int]] = []

    def setup(ex, world, backend, perception):  # type: ignore[no-untyped-def]
        def stopper() -> None:
            go.wait(30.0)
            answer.append((ex.request_stop("cancelled by the daemon"), ex.k))
        threading.Thread(target=stopper, daemon=True).start()
        ex.on_tick.append(lambda k: go.set() if k == AT else None)

    ex, result, robot = _run(MOVE_UP, setup=setup)
    assert answer and answer[0][0], "the request came after the run"
    fault = result.faults[0]
    assert fault.code == "FLT521" and fault.detail == "cancelled by the daemon"
    assert fault.tick - int(fault.values["requested_tick"]) <= 2
    _assert_stopped_at_rest(robot, result)


def _freeze(ex, world, backend, perception):  # type: ignore[no-untyped-def]
    ex.on_tick.append(lambda k: backend.freeze() if k == AT else None)


def _freeze_at_rest(ex, world, backend, perception):  # type: ignore[no-untyped-def]
    ex.on_tick.append(lambda k: backend.freeze() if k == 1500 else None)  # the move is over: holding still


def _bias(ex, world, backend, perception):  # type: ignore[no-untyped-def]
    def hook(k: int) -> None:
        if k == AT:
            backend.q_bias = np.array([0.0, 0.0, 0.0, 0.05, 0.0, 0.0, 0.0])
    ex.on_tick.append(hook)


def _push(force: float, link: str = "panda_link7"):  # type: ignore[no-untyped-def]
    def setup(ex, world, backend, perception):  # type: ignore[no-untyped-def]
        def hook(k: int) -> None:
            if k == AT:
                faults.push(world, link, (0.0, force, 0.0))
            elif k == AT + 200:
                faults.clear_push(world)
        ex.on_tick.append(hook)
    return setup


def _weaken(joint: int):  # type: ignore[no-untyped-def]
    def setup(ex, world, backend, perception):  # type: ignore[no-untyped-def]
        ex.on_tick.append(lambda k: faults.weaken_joint(world, joint - 1, 0.1) if k == AT else None)
    return setup


def _drop(ex, world, backend, perception):  # type: ignore[no-untyped-def]
    ex.on_tick.append(lambda k: perception.drop() if k == 100 else None)


@pytest.mark.parametrize(("name", "setup", "code", "ticks"), [
    ("frozen sensor", _freeze, "FLT523", (AT + 1, AT + STALE_TICKS + 1)),
    ("frozen sensor at rest", _freeze_at_rest, "FLT523", (1501, 1500 + STALE_TICKS + 1)),
    ("sensor bias 0.05 rad", _bias, "FLT522", (AT + 1, AT + 2)),
    ("push 100 N on the hand", _push(100.0, "panda_hand"), "FLT522", (AT + 1, AT + 200)),
    ("joint 4 at 10 % torque", _weaken(4), "FLT522", (AT + 1, AT + 200)),
    ("QP failure", lambda ex, *_: loop_faults.fail_qp(ex, AT), "FLT511", (AT, AT)),
    ("non-finite command", lambda ex, *_: loop_faults.non_finite_command(ex, AT), "FLT512", (AT, AT)),
    ("single overrun", lambda ex, *_: loop_faults.script_overrun(ex, "single", AT), "FLT508", (AT + 1, AT + 1)),
    ("consecutive misses", lambda ex, *_: loop_faults.script_overrun(ex, "consecutive", AT), "FLT509", (AT + 19, AT + 19)),
    ("hard overrun", lambda ex, *_: loop_faults.script_overrun(ex, "hard", AT), "FLT510", (AT, AT)),
    ("perception dropout", _drop, "FLT525", (400, 451)),
])
def test_injected_fault_is_detected_and_stopped(name: str, setup, code: str, ticks: tuple[int, int]) -> None:  # type: ignore[no-untyped-def]
    ex, result, robot = _run(MOVE_UP, sensors=name.startswith("s") or name.startswith("f"),
                             dropout=name.startswith("perception"), setup=setup)
    assert [f.code for f in result.faults] == [code], (name, result.faults)
    assert ticks[0] <= result.faults[0].tick <= ticks[1], (name, result.faults[0])
    _assert_stopped_at_rest(robot, result)  # a weak elbow too: the brakes hold it (test below)
    assert robot.brakes_engaged == (code in ("FLT522", "FLT523")), (name, code)


def test_a_weak_joint_stop_ends_on_the_brakes_and_the_next_run_lets_them_go() -> None:
    ex, result, robot = _run(MOVE_UP, setup=_weaken(4))
    assert [f.code for f in result.faults] == ["FLT522"], result.faults
    assert robot.brakes_engaged
    q = robot.read_state().q
    for _ in range(500):  # joint 4 at 10 % cannot hold the arm up; the brakes do
        robot.step()
    assert float(np.max(np.abs(robot.read_state().q - q))) < 2e-3
    faults.weaken_joint(robot.world, 3, 1.0)
    ex.on_tick.clear()  # the setup's hook would weaken the joint again at its tick
    plan = analyse(json.dumps([{"action": "open_gripper"}]), SimChannels(robot.world).latest()).plan
    assert plan is not None
    again = ex.run(plan)
    assert again.completed and not robot.brakes_engaged


def test_a_jammed_gripper_at_the_grasp_is_a_missed_grasp() -> None:
    steps = [{"action": "open_gripper"}, {"action": "pick", "target": "fruit_1"}, {"action": "close_gripper"}]

    def setup(ex, world, backend, perception):  # type: ignore[no-untyped-def]
        ex.on_tick.append(lambda k: faults.jam_gripper(world) if ex.segment is not None and ex.segment.name == "grasp"
                          else None)

    ex, result, robot = _run(steps, setup=setup)
    assert [f.code for f in result.faults] == ["FLT516"], result.faults
    fault = result.faults[0]
    assert "did not close onto fruit_1" in fault.detail
    assert fault.values["gripper_width"] > fault.values["object_width"] + ex.cfg.grasp_width_margin
    _assert_stopped_at_rest(robot, result)


def test_sensor_noise_of_1_mrad_and_a_40_N_push_are_no_fault() -> None:
    def setup(ex, world, backend, perception):  # type: ignore[no-untyped-def]
        backend.q_noise = 0.001
        _push(40.0)(ex, world, backend, perception)

    ex, result, robot = _run(MOVE_UP, sensors=True, setup=setup)
    assert result.completed and result.faults == []
    assert 0.003 < ex.tracking.worst < ex.cfg.tracking_bound  # the push showed, below the bound


def test_pushes_act_on_bodies_that_exist() -> None:
    world = build_world("S2", 1)
    link7 = world.model.body("panda_link7").id
    faults.push(world, "panda_hand", (0.0, 10.0, 0.0))  # merged into panda_link7 by the URDF import
    assert world.data.xfrc_applied[link7, 1] == 10.0
    faults.clear_push(world)
    with pytest.raises(ValueError, match="panda_link7"):
        faults.push(world, "panda_wrist", (1.0, 0.0, 0.0))


def _move_target_at_approach(offset: tuple[float, float, float]):  # type: ignore[no-untyped-def]
    def setup(ex, world, backend, perception):  # type: ignore[no-untyped-def]
        done: list[int] = []

        def hook(k: int) -> None:
            seg = ex.segment
            if not done and seg is not None and seg.step == 1 and seg.kind == "move":
                p = world.data.xpos[world.objects["fruit_1"].body]
                faults.move_object(world, "fruit_1", (float(p[0] + offset[0]), float(p[1] + offset[1]), float(p[2] + offset[2])))
                done.append(k)
        ex.on_tick.append(hook)
    return setup


@pytest.mark.slow
def test_target_moved_5_cm_before_the_grasp_is_retargeted() -> None:
    steps = [{"action": "open_gripper"}, {"action": "pick", "target": "fruit_1"}, {"action": "close_gripper"}]
    ex, result, robot = _run(steps, setup=_move_target_at_approach((0.0, 0.05, 0.0)))
    assert result.completed and result.faults == [], result.faults
    assert ex.retargeted and ex.retargeted[0][1] == "fruit_1"
    assert ex.held == "fruit_1"


@pytest.mark.slow
def test_target_moved_while_the_fingers_wait_around_it_is_picked_again() -> None:
    """Moved after the descend (along the hand's x axis, clear of the open fingers): the pick runs again."""
    def setup(ex, world, backend, perception):  # type: ignore[no-untyped-def]
        done: list[int] = []

        def hook(k: int) -> None:
            seg = ex.segment
            if not done and seg is not None and seg.name == "descend" and ex.ctrl.reference.finished:
                p = world.data.xpos[world.objects["fruit_1"].body]
                d = 0.05 * ex.ctrl.reference.state.R[:, 0]
                faults.move_object(world, "fruit_1", (float(p[0] + d[0]), float(p[1] + d[1]), float(p[2])))
                done.append(k)
        ex.on_tick.append(hook)

    steps = [{"action": "open_gripper"}, {"action": "pick", "target": "fruit_1"}, {"action": "close_gripper"}]
    ex, result, robot = _run(steps, setup=setup)
    assert result.completed and result.faults == [], result.faults
    assert ex.retargeted == [(1, "fruit_1")]
    assert ex.held == "fruit_1"


@pytest.mark.slow
def test_target_moved_out_of_reach_is_refused() -> None:
    steps = [{"action": "open_gripper"}, {"action": "pick", "target": "fruit_1"}, {"action": "close_gripper"}]
    ex, result, robot = _run(steps, setup=_move_target_at_approach((0.6, 0.0, 0.0)))
    assert [f.code for f in result.faults] in (["FLT519"], ["FLT517"]), result.faults
    assert ex.retargeted
    _assert_stopped_at_rest(robot, result)


@pytest.mark.slow
def test_pads_without_friction_during_a_carry_lose_the_object() -> None:
    def setup(ex, world, backend, perception):  # type: ignore[no-untyped-def]
        def hook(k: int) -> None:
            seg = ex.segment
            if seg is not None and seg.name == "carry":
                faults.set_grip_friction(world, SLIP_FRICTION)
        ex.on_tick.append(hook)

    scene = SimChannels(build_world("S3", 1)).latest()
    ex, result, robot = _run(COMMANDS["put_on_plate"][1](scene), scenario="S3", setup=setup)
    assert [f.code for f in result.faults] == ["FLT524"], result.faults
    fault = result.faults[0]
    assert "fruit_1" in fault.detail and "last seen at" in fault.detail
    _assert_stopped_at_rest(robot, result)
