"""Scripted arm motions for the sim tests: IK waypoints, joint-space quintic segments.

No executor exists yet (issue 4), so the tests drive :class:`MujocoPanda`
with short hand-made joint trajectories: a few TCP waypoints are solved by a
damped-least-squares IK on MuJoCo's own site Jacobian (a scratch ``MjData``,
the world is not touched), then joined by quintic joint-space segments
``q(s) = q0 + (q1 - q0)(10 s^3 - 15 s^4 + 6 s^5)``, ``s = t / T``, which start
and end at rest.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import mujoco
import numpy as np

from famhri_rt.robot import GripperCommand, JointCommand
from famhri_rt.safety.limits import PANDA
from famhri_rt.sim.backend import MujocoPanda
from famhri_rt.sim.world import World


def down_rotation(psi: float = 0.0, tilt: float = 0.0,
                  tilt_axis: tuple[float, float, float] = (1.0, 0.0, 0.0)) -> np.ndarray:
    """TCP rotation pointing down, turned by ``psi`` about z, then tilted by ``tilt`` about a base axis (rad)."""
    c, s = math.cos(psi), math.sin(psi)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ np.diag([1.0, -1.0, -1.0])
    if tilt:
        q = np.zeros(4)
        mujoco.mju_axisAngle2Quat(q, np.asarray(tilt_axis, dtype=float), tilt)
        Rt = np.zeros(9)
        mujoco.mju_quat2Mat(Rt, q)
        R = Rt.reshape(3, 3) @ R
    return R


def solve_ik(world: World, p: np.ndarray, R: np.ndarray, q0: np.ndarray, iters: int = 300) -> np.ndarray:
    """Joint positions (rad) that put the TCP at ``p`` (m) with rotation ``R``; raises if it does not converge."""
    m = world.model
    d = mujoco.MjData(m)
    r = world.robot
    q = np.array(q0, dtype=float)
    jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    for _ in range(iters):
        d.qpos[r.qpos] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        x = d.site_xpos[r.tcp_site]
        Rc = d.site_xmat[r.tcp_site].reshape(3, 3)
        e_p = np.asarray(p) - x
        Re = R @ Rc.T
        e_r = 0.5 * np.array([Re[2, 1] - Re[1, 2], Re[0, 2] - Re[2, 0], Re[1, 0] - Re[0, 1]])
        err = np.concatenate([e_p, e_r])
        if np.linalg.norm(e_p) < 1e-5 and np.linalg.norm(e_r) < 1e-4:
            return q
        mujoco.mj_jacSite(m, d, jp, jr, r.tcp_site)
        J = np.vstack([jp[:, r.dof], jr[:, r.dof]])
        dq = J.T @ np.linalg.solve(J @ J.T + 1e-4 * np.eye(6), err)
        q = np.clip(q + np.clip(dq, -0.2, 0.2), PANDA.q_min + 0.01, PANDA.q_max - 0.01)
    raise RuntimeError(f"IK did not converge: position error {np.linalg.norm(e_p):.4f} m")


def quintic(q0: np.ndarray, q1: np.ndarray, duration: float, dt: float) -> Iterator[JointCommand]:
    """Joint commands of a rest-to-rest quintic from ``q0`` to ``q1`` over ``duration`` s."""
    n = max(1, int(round(duration / dt)))
    for k in range(1, n + 1):
        s = k / n
        blend = 10 * s**3 - 15 * s**4 + 6 * s**5
        rate = (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
        yield JointCommand(q=q0 + (q1 - q0) * blend, dq=(q1 - q0) * rate)


def run(robot: MujocoPanda, commands: Iterator[JointCommand]) -> float:
    """Send each command and step once; returns the largest joint tracking error seen (rad)."""
    worst = 0.0
    for cmd in commands:
        robot.write_command(cmd)
        robot.step()
        worst = max(worst, float(np.abs(robot.read_state().q - cmd.q).max()))
    return worst


def hold(robot: MujocoPanda, q: np.ndarray, seconds: float) -> float:
    """Hold ``q`` for ``seconds``; returns the largest tracking error (rad)."""
    zero = np.zeros(7)
    return run(robot, (JointCommand(q=q, dq=zero) for _ in range(int(round(seconds / robot.dt)))))


def move_through(robot: MujocoPanda, world: World, waypoints: list[tuple[np.ndarray, np.ndarray]],
                 seconds_each: float) -> np.ndarray:
    """Solve each TCP waypoint (p, R) from the current joints and move there; returns the final joints."""
    q = robot.read_state().q
    for p, R in waypoints:
        q1 = solve_ik(world, p, R, q)
        run(robot, quintic(q, q1, seconds_each, robot.dt))
        q = q1
    return q


def grasp(robot: MujocoPanda, force: float = 70.0, seconds: float = 0.8) -> None:
    """Close the fingers on whatever is between them and wait ``seconds``."""
    robot.command_gripper(GripperCommand(width=0.0, force=force))
    hold(robot, robot.world.data.ctrl[robot.world.robot.servo].copy(), seconds)


def approach_yaw(world: World, object_id: str) -> float:
    """TCP yaw (rad) that closes the fingers across the radial direction from the base."""
    p = world.object_pose(object_id)[0]
    return math.atan2(p[1], p[0])


def pick_up(robot: MujocoPanda, world: World, object_id: str, lift: float, below_top: float
            ) -> tuple[np.ndarray, np.ndarray, float]:
    """Top-down grasp ``below_top`` m under the object's top, then lift by ``lift`` m and stop.

    Returns the final joints, the TCP position and the grasp yaw. Timing: 1.5 s
    to the pre-grasp 10 cm above the top, 1 s down, 0.8 s to close, 1.5 s up.
    """
    p0, _ = world.object_pose(object_id)
    top = p0[2] + world.objects[object_id].kind.height / 2.0
    psi = approach_yaw(world, object_id)
    R = down_rotation(psi)
    above = np.array([p0[0], p0[1], top + 0.10])
    at = np.array([p0[0], p0[1], top - below_top])
    move_through(robot, world, [(above, R)], 1.5)
    move_through(robot, world, [(at, R)], 1.0)
    grasp(robot)
    up = at + np.array([0.0, 0.0, lift])
    q = move_through(robot, world, [(up, R)], 1.5)
    return q, up, psi


def tilt(robot: MujocoPanda, world: World, psi: float, tcp: np.ndarray, degrees: float,
         seconds: float = 2.4, steps: int = 6) -> np.ndarray:
    """Tilt the hand of grasp yaw ``psi`` to ``degrees`` about the horizontal axis across the closing line.

    The TCP stays at ``tcp``. Tilting about the closing line itself lets the
    held cup pivot between the pads; about the perpendicular axis the pads
    carry it and the mouth tips towards a finger: negative ``degrees`` towards
    the left finger (+y of the hand), which poured every sphere in 24 of 24
    S4 grasps (seeds 0-11, both cups); positive, towards the right finger,
    left up to 9 of 20 in the cup.
    """
    closing = down_rotation(psi)[:, 1]
    axis = np.cross(closing, [0.0, 0.0, 1.0])
    axis /= np.linalg.norm(axis)
    angles = np.linspace(degrees / steps, degrees, steps)
    wps = [(tcp, down_rotation(psi, math.radians(a), tuple(axis))) for a in angles]
    return move_through(robot, world, wps, seconds / steps)
