"""Fault injection: break the simulated world on purpose, mid-run.

World faults (act on the physics; every call takes effect at the next step):

* :func:`drop_obstacle` / :func:`park_obstacle`: put a pre-allocated mocap box
  (see :mod:`.obstacles`) anywhere, e.g. into the arm's path, or back.
* :func:`push`: an external force (N) and torque (N m) on a robot link or an
  object, until :func:`clear_push` (a person bumping the arm). Only bodies
  that exist after MuJoCo merged the fixed joints take a push: the hand,
  ``panda_link8`` and the TCP frame are part of ``panda_link7`` (pushing
  ``panda_hand`` pushes ``panda_link7``, at its centre of mass).
* :func:`set_grip_friction`: change the finger pads' sliding friction (a wet or
  worn pad: the held object slips).
* :func:`weaken_joint`: scale a joint's torque limit (a weak or failing drive:
  tracking error grows).
* :func:`jam_gripper`: the fingers stop responding (drive gains set to 0).
* :func:`move_object`: teleport an object (the user moves it; perception must
  notice).

Sensor faults wrap the robot interface: :class:`FaultySensors` returns biased,
noisy or frozen (stale) states while passing commands through.

Faults of the loop itself (a failed QP, a non-finite command, scripted
compute times, a perception dropout) are in :mod:`.loop_faults`.
"""

from __future__ import annotations

import math
from dataclasses import replace

import mujoco
import numpy as np

from famhri_rt.robot import BrakesPassThrough, GripperCommand, JointCommand, RobotBackend, RobotState
from famhri_rt.safety.limits import PANDA

from . import panda_model
from .obstacles import park_position
from .world import World


def drop_obstacle(world: World, name: str, position: tuple[float, float, float], yaw: float = 0.0) -> None:
    """Place obstacle ``name`` with its centre at ``position`` (m) and ``yaw`` (rad)."""
    mid = world.obstacles[name]
    world.data.mocap_pos[mid] = position
    world.data.mocap_quat[mid] = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


def park_obstacle(world: World, name: str) -> None:
    """Send obstacle ``name`` back to its parking spot."""
    index = list(world.obstacles).index(name)
    drop_obstacle(world, name, park_position(index))


#: URDF bodies MuJoCo merged into ``panda_link7`` (fixed joints).
MERGED_INTO_LINK7 = frozenset({"panda_link8", "panda_hand", "panda_hand_tcp"})


def _body_id(world: World, target: str) -> int:
    if target in world.objects:
        return world.objects[target].body
    name = "panda_link7" if target in MERGED_INTO_LINK7 else target
    try:
        return world.model.body(name).id
    except KeyError:
        bodies = [world.model.body(b).name for b in range(1, world.model.nbody)]
        raise ValueError(f"push: no body {target!r} in the simulated world; robot links are "
                         f"{', '.join(b for b in bodies if b.startswith('panda_'))} (the hand is part of panda_link7), "
                         f"objects are {', '.join(world.objects)}") from None


def body_position(world: World, target: str) -> np.ndarray:
    """Base-frame position (m) of the body of ``target`` (an object, a Panda link, or a part merged into link 7)."""
    return world.data.xpos[_body_id(world, target)].copy()


def push(world: World, target: str, force: tuple[float, float, float],
         torque: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
    """Apply a base-frame force (N) and torque (N m) at the centre of mass of ``target`` until cleared."""
    b = _body_id(world, target)
    world.data.xfrc_applied[b, :3] = force
    world.data.xfrc_applied[b, 3:] = torque


def clear_push(world: World, target: str | None = None) -> None:
    """Remove the external wrench from ``target`` (or from every body)."""
    if target is None:
        world.data.xfrc_applied[:] = 0.0
    else:
        world.data.xfrc_applied[_body_id(world, target)] = 0.0


def _finger_geoms(world: World) -> np.ndarray:
    fingers = set(world.robot.finger_bodies)
    return np.array([g for g in range(world.model.ngeom) if int(world.model.geom_bodyid[g]) in fingers])


def set_grip_friction(world: World, mu: float) -> None:
    """Set the finger pads' sliding friction coefficient (default ``panda_model.FINGER_FRICTION[0]``)."""
    world.model.geom_friction[_finger_geoms(world), 0] = mu


def restore_grip_friction(world: World) -> None:
    """Undo :func:`set_grip_friction`."""
    set_grip_friction(world, panda_model.FINGER_FRICTION[0])


def weaken_joint(world: World, joint: int, scale: float) -> None:
    """Scale the torque limit of arm joint ``joint`` (0-based) to ``scale * tau_max`` (``scale`` 1 restores)."""
    jid = world.model.dof_jntid[world.robot.dof[joint]]
    limit = scale * PANDA.tau_max[joint]
    world.model.jnt_actfrcrange[jid] = (-limit, limit)


def jam_gripper(world: World, jammed: bool = True) -> None:
    """Make the finger drive produce no force (commands ignored), or restore its gains."""
    kp, kv = (0.0, 0.0) if jammed else (panda_model.GRIPPER_KP, panda_model.GRIPPER_KV)
    panda_model.set_position_gains(world.model, world.robot.gripper, kp, kv)


def move_object(world: World, object_id: str, position: tuple[float, float, float], yaw: float = 0.0) -> None:
    """Teleport an object (upright, at rest) to ``position`` (m) with ``yaw`` (rad)."""
    world.set_object_pose(object_id, position, yaw)
    mujoco.mj_forward(world.model, world.data)


class FaultySensors(BrakesPassThrough):
    """A robot interface whose readings lie: bias, noise, or a frozen (stale) state.

    ``q_bias`` (rad, 7) is added to every reading; ``q_noise`` (rad, standard
    deviation) adds seeded Gaussian noise; :meth:`freeze` repeats the last
    state (time included) until :meth:`unfreeze`. Commands pass through.
    """

    def __init__(self, inner: RobotBackend, q_bias: np.ndarray | None = None, q_noise: float = 0.0,
                 seed: int = 0) -> None:
        self.inner = inner
        self.q_bias = np.zeros(7) if q_bias is None else np.asarray(q_bias, dtype=float)
        self.q_noise = float(q_noise)
        self._rng = np.random.default_rng(seed)
        self._frozen: RobotState | None = None

    @property
    def dt(self) -> float:
        """The inner backend's period (s)."""
        return self.inner.dt

    def freeze(self) -> None:
        """From now on, return the state read at this moment."""
        self._frozen = self.read_state()

    def unfreeze(self) -> None:
        """Return live states again."""
        self._frozen = None

    def read_state(self) -> RobotState:
        """The inner state with bias and noise, or the frozen one."""
        if self._frozen is not None:
            return self._frozen
        s = self.inner.read_state()
        q = s.q + self.q_bias
        if self.q_noise > 0:
            q = q + self._rng.normal(0.0, self.q_noise, size=7)
        return replace(s, q=q)

    def write_command(self, cmd: JointCommand) -> None:
        """Pass through."""
        self.inner.write_command(cmd)

    def command_gripper(self, cmd: GripperCommand) -> None:
        """Pass through."""
        self.inner.command_gripper(cmd)

    def step(self) -> None:
        """Pass through."""
        self.inner.step()
