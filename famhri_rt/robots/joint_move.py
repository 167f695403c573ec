"""A verified, jerk-limited joint move (the Franka's way to the ready pose before the first plan).

franka-sim starts at ``q = (0, 0, 0, -1.57, 0, 1.57, 0.785)``, a real FR3 wherever it was left; the loop's
plans start from the ready pose. :func:`plan_joint_move` computes one time-optimal Ruckig trajectory from
the commanded position at rest to ``q_goal`` at rest, under the arm's table times ``factor`` (velocity,
acceleration and jerk), samples it every ``dt`` and *verifies the whole command stream before anything
moves*: every sample inside the position ranges less ``margin`` and through the arm's
:class:`~famhri_rt.safety.monitors.JointMonitor` (finite differences of velocity, acceleration and jerk, and the
FR3's position-dependent speed bound). :func:`run_joint_move` then streams it through the backend's motion
lifecycle, one sample per robot cycle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import ruckig

from famhri_rt.robot import JointCommand, MotionLifecycle, RobotBackend, RobotPaced
from famhri_rt.safety.limits import ArmModel
from famhri_rt.safety.monitors import JointMonitor


class JointMoveRefused(ValueError):
    """The move's command stream would break a limit (nothing was sent)."""


@dataclass(frozen=True)
class JointMove:
    """Sampled commands ``q`` (n, 7) rad and ``dq`` (n, 7) rad/s, one per period ``dt`` (s)."""

    q: np.ndarray
    dq: np.ndarray
    dt: float

    @property
    def duration(self) -> float:
        """Seconds."""
        return len(self.q) * self.dt


def plan_joint_move(q_start: np.ndarray, q_goal: np.ndarray, arm: ArmModel, dt: float = 0.001, factor: float = 0.2,
                    margin: float = 0.05) -> JointMove:
    """The verified move from ``q_start`` to ``q_goal`` (rad), both at rest; :class:`JointMoveRefused` otherwise."""
    lim = arm.joints
    q0, q1 = np.asarray(q_start, dtype=float), np.asarray(q_goal, dtype=float)
    for name, q in (("start", q0), ("goal", q1)):
        bad = np.flatnonzero((q < lim.q_min + margin) | (q > lim.q_max - margin))
        if bad.size:
            j = int(bad[0])
            raise JointMoveRefused(f"{name} joint {j + 1} at {q[j]:.4f} rad is outside "
                                   f"[{lim.q_min[j] + margin:.4f}, {lim.q_max[j] - margin:.4f}] ({arm.name})")
    inp = ruckig.InputParameter(7)
    inp.current_position, inp.target_position = q0.tolist(), q1.tolist()
    inp.current_velocity = inp.current_acceleration = inp.target_velocity = inp.target_acceleration = [0.0] * 7
    inp.max_velocity = (factor * lim.dq_max).tolist()
    inp.max_acceleration = (factor * lim.ddq_max).tolist()
    inp.max_jerk = (factor * lim.dddq_max).tolist()
    traj = ruckig.Trajectory(7)
    if ruckig.Ruckig(7).calculate(inp, traj) not in (ruckig.Result.Working, ruckig.Result.Finished):
        raise JointMoveRefused("Ruckig found no trajectory for the joint move")
    n = int(np.ceil(traj.duration / dt)) + 1
    qs, dqs = np.zeros((n, 7)), np.zeros((n, 7))
    for k in range(n):
        p, v, _ = traj.at_time(min(k * dt, traj.duration))
        qs[k], dqs[k] = p, v
    qs[-1], dqs[-1] = q1, 0.0
    monitor = JointMonitor(dt, lim, envelope=arm.envelope)
    monitor.seed(np.zeros(7), np.zeros(7))
    for k in range(n):
        fault = monitor.check(k, qs[k], dqs[k])
        if fault is not None:
            raise JointMoveRefused(f"sample {k} of the joint move breaks {fault.code} {fault.values}")
    return JointMove(qs, dqs, dt)


def run_joint_move(robot: RobotBackend, move: JointMove) -> None:
    """Stream ``move`` to ``robot``, one sample per ``step`` (per robot cycle on a robot that paces the loop);
    opens and closes the motion where it has one."""
    lifecycle = isinstance(robot, MotionLifecycle)
    paced = isinstance(robot, RobotPaced)
    if lifecycle:
        robot.begin_motion()
    k, last = 0, len(move.q) - 1
    while True:
        robot.write_command(JointCommand(move.q[k], move.dq[k]))
        robot.step()
        if k == last:  # the goal at rest is always the last command
            break
        # the robot's clock: after cycles it extrapolated (Duration > 1 period), go on at the sample of now
        k = min(last, k + (max(1, int(round(robot.period_s / move.dt))) if paced else 1))
    if lifecycle:
        robot.end_motion()
