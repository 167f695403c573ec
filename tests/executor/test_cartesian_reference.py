"""Ruckig on the path parameter: the speed magnitude is bounded on any
direction, orientation follows the same parameter, re-planning does not jump."""

from __future__ import annotations

import numpy as np
import pytest

from famhri_rt.kinematics.so3 import exp3, log3
from famhri_rt.motion import CartesianReference, CartesianState, MotionError, MotionLimits

DT = 0.001
DOWN = np.diag([1.0, -1.0, -1.0])


def run(ref: CartesianReference, max_steps: int = 20000) -> list[CartesianState]:
    out = [ref.state]
    while not ref.finished and len(out) < max_steps:
        out.append(ref.step())
    assert ref.finished and not ref.failed
    return out


def test_diagonal_move_bounds_the_speed_magnitude() -> None:
    lim = MotionLimits()
    ref = CartesianReference(CartesianState.at_rest(np.array([0.3, 0.0, 0.5]), DOWN), DT, lim)
    goal = np.array([0.6, 0.3, 0.2])  # (1, 1, -1) direction: per-axis limits would give sqrt(3) v_max
    ref.set_target(goal, DOWN)
    states = run(ref)
    speeds = np.array([np.linalg.norm(s.v) for s in states])
    assert speeds.max() <= lim.v_max + 1e-9
    assert speeds.max() > 0.99 * lim.v_max  # long enough to cruise
    np.testing.assert_allclose(states[-1].p, goal, atol=1e-9)
    assert np.linalg.norm(states[-1].v) < 1e-9
    P = np.array([s.p for s in states])
    u = (goal - P[0]) / np.linalg.norm(goal - P[0])
    off_line = (P - P[0]) - np.outer((P - P[0]) @ u, u)
    assert np.abs(off_line).max() < 1e-9  # straight


def test_orientation_is_slerped_on_the_same_parameter() -> None:
    R1 = exp3(np.array([0.0, 0.3, 0.6])) @ DOWN
    ref = CartesianReference(CartesianState.at_rest(np.array([0.3, 0.0, 0.5]), DOWN), DT)
    ref.set_target(np.array([0.5, 0.1, 0.4]), R1)
    states = run(ref)
    L = np.linalg.norm(states[-1].p - states[0].p)
    theta = np.linalg.norm(log3(R1 @ DOWN.T))
    for s in states[::50]:
        sigma = np.linalg.norm(s.p - states[0].p) / L
        angle = np.linalg.norm(log3(s.R @ DOWN.T))
        assert abs(angle / theta - sigma) < 1e-6
    np.testing.assert_allclose(states[-1].R, R1, atol=1e-9)


def test_pure_rotation_bounds_the_angular_speed() -> None:
    lim = MotionLimits(w_max=0.5)
    ref = CartesianReference(CartesianState.at_rest(np.array([0.3, 0.0, 0.5]), DOWN), DT, lim)
    R1 = exp3(np.array([0.0, 0.0, 1.5])) @ DOWN
    ref.set_target(np.array([0.3, 0.0, 0.5]), R1)
    states = run(ref)
    w = np.array([np.linalg.norm(s.w) for s in states])
    assert w.max() <= lim.w_max + 1e-9 and w.max() > 0.99 * lim.w_max
    assert max(np.linalg.norm(s.v) for s in states) == 0.0
    np.testing.assert_allclose(states[-1].R, R1, atol=1e-9)


@pytest.mark.parametrize("switch_at", [150, 600, 1100])
def test_replan_mid_motion_has_no_jump(switch_at: int) -> None:
    lim = MotionLimits()
    ref = CartesianReference(CartesianState.at_rest(np.array([0.3, 0.0, 0.5]), DOWN), DT, lim)
    ref.set_target(np.array([0.6, 0.0, 0.5]), DOWN)
    states = [ref.state] + [ref.step() for _ in range(switch_at)]
    new_goal, R1 = np.array([0.4, 0.3, 0.3]), exp3(np.array([0.2, 0.0, 0.5])) @ DOWN
    ref.set_target(new_goal, R1)  # a new direction while moving at speed
    states += run(ref)[1:]
    P = np.array([s.p for s in states])
    V = np.array([s.v for s in states])
    W = np.array([s.w for s in states])
    # velocity is the derivative of position (no position jump) ...
    dv_max = np.sqrt(2.0) * lim.a_max * DT
    assert np.abs(np.diff(P, axis=0) - 0.5 * (V[1:] + V[:-1]) * DT).max() < 1e-6
    # ... and velocity changes by at most a bounded acceleration per tick (no velocity jump)
    assert np.linalg.norm(np.diff(V, axis=0), axis=1).max() <= dv_max * 1.0001
    assert np.linalg.norm(np.diff(W, axis=0), axis=1).max() <= np.sqrt(2.0) * lim.alpha_max * DT * 1.0001
    speeds = np.linalg.norm(V, axis=1)
    assert speeds.max() <= lim.v_max * 1.02  # the blend keeps the magnitude bound (2 % from acceleration overshoot)
    np.testing.assert_allclose(P[-1], new_goal, atol=1e-9)
    np.testing.assert_allclose(states[-1].R, R1, atol=1e-9)


def test_replan_to_the_opposite_direction_reverses_smoothly() -> None:
    ref = CartesianReference(CartesianState.at_rest(np.array([0.3, 0.0, 0.5]), DOWN), DT)
    ref.set_target(np.array([0.6, 0.0, 0.5]), DOWN)
    states = [ref.state] + [ref.step() for _ in range(800)]
    ref.set_target(np.array([0.3, 0.0, 0.5]), DOWN)
    states += run(ref)[1:]
    V = np.array([s.v for s in states])
    assert np.linalg.norm(np.diff(V, axis=0), axis=1).max() <= MotionLimits().a_max * DT * 1.0001
    assert np.abs(V[:, 1:]).max() < 1e-12  # stays on the x line


def test_limits_must_be_below_the_panda() -> None:
    with pytest.raises(MotionError):
        MotionLimits(v_max=2.0).validate()
    with pytest.raises(MotionError):
        MotionLimits(a_max=0.0).validate()
    ref = CartesianReference(CartesianState.at_rest(np.zeros(3), np.eye(3)), DT)
    with pytest.raises(MotionError):
        ref.set_target(np.array([np.nan, 0.0, 0.0]), np.eye(3))


def test_per_plan_speed_limit() -> None:
    ref = CartesianReference(CartesianState.at_rest(np.array([0.3, 0.0, 0.5]), DOWN), DT)
    ref.set_target(np.array([0.5, -0.2, 0.4]), DOWN, MotionLimits(v_max=0.1))
    assert max(np.linalg.norm(s.v) for s in run(ref)) <= 0.1 + 1e-9
