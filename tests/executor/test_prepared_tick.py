"""A tick prepared ahead (``Controller.prepare``, the robot's slack time on the Franka) is the tick itself:
the same commands bit for bit. One taken back (``discard``) restores the commanded state exactly (what a
stop starts from) and leaves only the solvers' warm starts (the QP's, the distance bounds) where the
discarded computation put them: the commands that follow agree to the QP's tolerance, across a catch-up
after lost cycles and a new segment."""

from __future__ import annotations

import os

import numpy as np

from famhri_rt.dsl.scene_io import load_scene
from famhri_rt.executor.config import ExecutorConfig
from famhri_rt.executor.controller import Controller
from famhri_rt.motion import JointCommandState
from famhri_rt.robot import READY_Q
from famhri_rt.safety.limits import FR3_ARM

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _pair(kin):
    scene = load_scene(os.path.join(ROOT, "examples", "scene.json"))
    cfg = ExecutorConfig(arm=FR3_ARM)
    return Controller(kin, READY_Q, scene, cfg), Controller(kin, READY_Q, scene, cfg)


def _target(ctrl: Controller, shift: tuple[float, float, float]) -> None:
    pose = ctrl.kin.tcp_pose(READY_Q)
    ctrl.set_target(pose.translation + np.asarray(shift), pose.rotation)  # down toward the table: its dampers act


def _same(a: JointCommandState, b: JointCommandState) -> bool:
    return bool(np.array_equal(a.q, b.q) and np.array_equal(a.dq, b.dq) and np.array_equal(a.ddq, b.ddq))


#: rad, rad/s: how far commands after a discarded tick may differ (the QP's warm start; measured 1e-7 rad)
Q_TOL, DQ_TOL = 1e-6, 1e-4


def _close(a: JointCommandState, b: JointCommandState) -> bool:
    return float(np.max(np.abs(a.q - b.q))) <= Q_TOL and float(np.max(np.abs(a.dq - b.dq))) <= DQ_TOL


def test_prepared_ticks_are_the_ticks_bit_for_bit(kin) -> None:
    plain, ahead = _pair(kin)
    for c in (plain, ahead):
        _target(c, (0.12, -0.15, -0.33))
    rows = 0
    for k in range(1500):
        a = plain.tick(k)
        b = ahead.tick(k)
        assert not ahead.prepared
        assert _same(a.command, b.command), k
        assert a.min_distance == b.min_distance and (a.fault is None) == (b.fault is None)
        rows += a.min_distance < 0.1
        ahead.prepare(k + 1)  # in the slack after tick k's write
    assert rows > 100  # the damper rows were in play
    assert ahead.prepared


def test_a_discarded_tick_leaves_no_trace_before_a_stop_and_across_a_catch_up(kin) -> None:
    plain, ahead = _pair(kin)
    for c in (plain, ahead):
        _target(c, (0.0, 0.2, -0.2))
    for k in range(400):
        plain.tick(k)
        ahead.tick(k)
    before = plain.state
    ahead.prepare(400)
    assert not _same(ahead.filter.state, before)  # the prepared tick advanced the filter ...
    assert _same(ahead.state, before) and ahead.prepared  # ... and the state a stop starts from is the last sent
    # lost cycles: the robot extrapolated 3 cycles from our last command; both continue from its reference
    robot = JointCommandState(before.q + 3e-3 * before.dq, before.dq.copy(), before.ddq.copy())
    plain.catch_up(3, robot)
    ahead.catch_up(3, robot)  # discards the prepared tick, whose reference step counts as one of the three
    assert not ahead.prepared
    for k in range(400, 900):
        a, b = plain.tick(k), ahead.tick(k)
        assert _close(a.command, b.command), k
        np.testing.assert_array_equal(a.reference.p, b.reference.p)  # the reference's time agrees exactly
        ahead.prepare(k + 1)


def test_a_retarget_after_the_reference_stopped_takes_a_prepared_tick_back(kin) -> None:
    plain, ahead = _pair(kin)
    for c in (plain, ahead):
        _target(c, (0.05, 0.0, -0.05))
    k = 0
    while not plain.reference.finished or k < 50:
        plain.tick(k)
        ahead.tick(k)
        ahead.prepare(k + 1)
        k += 1
    for c in (plain, ahead):  # a new segment while a hold tick is prepared
        _target(c, (0.0, -0.1, -0.1))
    assert not ahead.prepared
    for j in range(k, k + 600):
        assert _close(plain.tick(j).command, ahead.tick(j).command), j
