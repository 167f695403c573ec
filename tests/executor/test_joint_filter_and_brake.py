"""The joint-space jerk filter and the Ruckig brake keep the Panda's limits."""

from __future__ import annotations

import numpy as np

from famhri_rt.motion import JointBrake, JointCommandState, JointFilter, ScaledJointLimits
from famhri_rt.robot import READY_Q
from famhri_rt.safety.limits import PANDA

DT = 0.001


def derivatives(dq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ddq = np.diff(dq, axis=0) / DT
    return ddq, np.diff(ddq, axis=0) / DT


def test_filter_passes_smooth_commands_unchanged() -> None:
    f = JointFilter(READY_Q, DT)
    t = np.arange(2000) * DT
    targets = 0.3 * (1.0 - np.cos(2.0 * np.pi * 0.5 * t))[:, None] * np.ones(7)  # starts at rest
    out = np.array([f.step(v).dq for v in targets])
    np.testing.assert_allclose(out, targets, atol=1e-12)


def test_filter_bounds_noisy_and_stepping_commands(rng: np.random.Generator) -> None:
    lim = ScaledJointLimits()
    f = JointFilter(READY_Q, DT, lim)
    targets = np.concatenate([np.zeros((50, 7)), np.full((400, 7), 1.5), rng.normal(0.0, 1.0, (500, 7)),
                              np.full((400, 7), -3.0)])  # steps, noise, beyond the velocity bound
    out = [f.step(v) for v in targets]
    dq = np.array([JointCommandState(READY_Q, np.zeros(7), np.zeros(7)).dq] + [s.dq for s in out])
    ddq, dddq = derivatives(dq)
    assert np.all(np.abs(dq) <= lim.dq_max * (1 + 1e-9))
    assert np.all(np.abs(ddq) <= lim.ddq_max * (1 + 1e-6))
    assert np.all(np.abs(dddq) <= lim.dddq_max * (1 + 1e-6))
    np.testing.assert_allclose(out[-1].dq, -lim.dq_max, atol=1e-6)  # reached the clipped target
    q = np.array([s.q for s in out])
    np.testing.assert_allclose(np.diff(q, axis=0), 0.5 * (dq[2:] + dq[1:-1]) * DT, atol=2e-7)


def test_brake_reaches_rest_within_limits() -> None:
    start = JointCommandState(READY_Q.copy(), 0.9 * PANDA.dq_max * np.array([1, -1, 1, -1, 1, -1, 1.0]),
                              0.5 * PANDA.ddq_max)
    brake = JointBrake(start, DT)
    states = [start]
    for _ in range(3000):
        states.append(brake.step())
        if brake.at_rest:
            break
    assert brake.at_rest
    dq = np.array([s.dq for s in states])
    ddq, dddq = derivatives(dq)
    assert np.max(np.abs(dq[-1])) < 1e-3
    assert np.all(np.abs(dq) <= PANDA.dq_max * (1 + 1e-9))
    assert np.all(np.abs(ddq) <= PANDA.ddq_max * (1 + 1e-6))
    assert np.all(np.abs(dddq[1:]) <= PANDA.dddq_max * (1 + 1e-6))
    held = brake.step()
    np.testing.assert_array_equal(held.dq, np.zeros(7))
    np.testing.assert_array_equal(held.q, states[-1].q)
    assert brake.duration < 0.6
