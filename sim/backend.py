"""``MujocoPanda``: the simulated arm behind the robot interface.

It implements :class:`famhri_rt.robot.RobotBackend` on a :class:`~.world.World`;
the control loop reads states and writes commands and never touches MuJoCo.
One :meth:`MujocoPanda.step` advances the physics by ``dt = 1 ms``.

Joint command ``(q_r, dq_r, tau_ff)`` -> per joint torque
``tau = kp (q_r - q) + kv (dq_r - dq) + tau_ff + g(q)``, clamped to the Panda's
``tau_max`` (gravity ``g`` of the arm compensated by MuJoCo, inside the clamp);
see :mod:`.panda_model` for the gains and docs/sim.md for the tracking error.
The joint brakes (:class:`famhri_rt.robot.Brakes`) are dry friction of the
drives' rated torque on every arm joint while engaged, with the servos' gains
off.

Gripper command ``(width, force)``: the finger-distance reference moves towards
``width`` at ``GRIPPER_SPEED`` m/s (the hand's own speed), tracked by a
stiff servo whose force is capped at ``force`` (N), so that fingers closing on
an object stop there and squeeze with that force.
"""

from __future__ import annotations

import math

import numpy as np

from famhri_rt.robot import GRIPPER_MAX_WIDTH, GripperCommand, JointCommand, RobotState
from famhri_rt.safety.limits import GRIPPER_FORCE_MAX, PANDA

from .panda_model import set_position_gains
from .world import World

#: Speed (m/s) at which the gripper's width reference moves.
GRIPPER_SPEED: float = 0.1
#: Holding torque of an engaged joint brake (N m), modelled as dry friction on the joint: the drives' rated
#: torque, more than gravity ever asks of a joint (our model's figure, not a Franka datasheet value).
BRAKE_TORQUE: np.ndarray = PANDA.tau_max.copy()
#: How an engaged brake's friction is solved: MuJoCo ``solref`` (time constant s, damping ratio) and ``solimp``
#: (d0, dmax) stiffer than the default friction's (0.02 s; 0.9, 0.95), and no-slip iterations while engaged.
#: Measured on a joint 4 at 10 % torque (13 N m of gravity on the brake): the default creeps at 0.05 rad/s,
#: these at 3e-7 rad/s (and a 100 N push held on the hand at 7e-7 rad/s).
BRAKE_SOLREF: tuple[float, float] = (0.002, 1.0)
BRAKE_SOLIMP: tuple[float, float] = (0.99, 0.999)
BRAKE_NOSLIP: int = 20


class CommandError(ValueError):
    """A command the backend refuses (wrong shape, not finite, out of range)."""


def _vector7(name: str, x: np.ndarray | None) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.shape != (7,):
        raise CommandError(f"{name} must have shape (7,), got {a.shape}")
    values = a.tolist()
    if not all(map(math.isfinite, values)):  # cheaper than np.isfinite on 7 numbers, called every tick
        raise CommandError(f"{name} must be finite, got {values}")
    return a


class MujocoPanda:
    """The robot interface over a simulated world (``dt = world.model.opt.timestep``)."""

    def __init__(self, world: World) -> None:
        self.world = world
        m = world.model
        r = world.robot
        self._kp = m.actuator_gainprm[r.servo, 0].copy()
        self._kv = -m.actuator_biasprm[r.servo, 2].copy()
        self._kv_over_kp = self._kv / self._kp
        self._width_target = float(world.data.ctrl[r.gripper])
        self._width_ref = self._width_target
        self._force = float(m.actuator_forcerange[r.gripper, 1])
        self._free = (m.dof_frictionloss[r.dof].copy(), m.dof_solref[r.dof].copy(), m.dof_solimp[r.dof].copy(),
                      int(m.opt.noslip_iterations))
        self._braked = False

    @property
    def dt(self) -> float:
        """Control period (s): one physics step."""
        return float(self.world.model.opt.timestep)

    def read_state(self) -> RobotState:
        """Joint positions (rad), velocities (rad/s), joint torques (N m), gripper width (m), time (s)."""
        d, r = self.world.data, self.world.robot
        return RobotState(
            t=float(d.time),
            q=d.qpos[r.qpos].copy(),
            dq=d.qvel[r.dof].copy(),
            gripper_width=float(d.ten_length[r.tendon]),
            tau=d.qfrc_actuator[r.dof].copy(),
        )

    def write_command(self, cmd: JointCommand) -> None:
        """Set the servo references ``u = q_r + (kv/kp) dq_r`` and the feed-forward torques (checked, then
        ignored while the brakes hold)."""
        q = _vector7("q", cmd.q)
        dq = _vector7("dq", cmd.dq)
        if self._braked:
            return
        d, r = self.world.data, self.world.robot
        d.ctrl[r.servo] = q + self._kv_over_kp * dq
        if cmd.tau_ff is None:
            d.ctrl[r.ff] = 0.0
        else:
            d.ctrl[r.ff] = np.clip(_vector7("tau_ff", cmd.tau_ff), -PANDA.tau_max, PANDA.tau_max)

    def command_gripper(self, cmd: GripperCommand) -> None:
        """Move the fingers towards ``width`` (m, 0-0.08) squeezing with at most ``force`` (N)."""
        if not (math.isfinite(cmd.width) and math.isfinite(cmd.force)):
            raise CommandError("gripper width and force must be finite")
        if not 0.0 <= cmd.force <= GRIPPER_FORCE_MAX:
            raise CommandError(f"gripper force {cmd.force} N outside [0, {GRIPPER_FORCE_MAX}]")
        self._width_target = float(np.clip(cmd.width, 0.0, GRIPPER_MAX_WIDTH))
        self._force = float(cmd.force)
        m, r = self.world.model, self.world.robot
        m.actuator_forcerange[r.gripper] = (-self._force, self._force)

    def step(self) -> None:
        """Advance the gripper reference and the physics by one period."""
        delta = self._width_target - self._width_ref
        max_step = GRIPPER_SPEED * self.dt
        self._width_ref += float(np.clip(delta, -max_step, max_step))
        self.world.data.ctrl[self.world.robot.gripper] = self._width_ref
        self.world.step(1)

    @property
    def brakes_engaged(self) -> bool:
        """Whether the joint brakes hold the arm (:class:`famhri_rt.robot.Brakes`)."""
        return self._braked

    def engage_brakes(self) -> None:
        """Lock the arm joints where they are: dry friction of ``BRAKE_TORQUE`` on each joint (MuJoCo
        ``dof_frictionloss``, made stiff and slip-free by ``BRAKE_SOLREF``, ``BRAKE_SOLIMP`` and
        ``BRAKE_NOSLIP``), the servos' gains off (the drives keep compensating gravity and no longer push
        against the brakes), joint commands ignored until :meth:`release_brakes`."""
        m, r = self.world.model, self.world.robot
        m.dof_frictionloss[r.dof] = BRAKE_TORQUE
        m.dof_solref[r.dof] = BRAKE_SOLREF
        m.dof_solimp[r.dof, :2] = BRAKE_SOLIMP
        m.opt.noslip_iterations = max(self._free[3], BRAKE_NOSLIP)
        set_position_gains(m, r.servo, 0.0, 0.0)
        self.world.data.ctrl[r.ff] = 0.0
        self._braked = True

    def release_brakes(self) -> None:
        """Free the arm joints: their own friction and the servos' gains restored, the servos holding the joints
        where the brakes left them until the next command."""
        m, r = self.world.model, self.world.robot
        self.world.data.ctrl[r.servo] = self.world.data.qpos[r.qpos]
        m.dof_frictionloss[r.dof], m.dof_solref[r.dof], m.dof_solimp[r.dof], m.opt.noslip_iterations = self._free
        set_position_gains(m, r.servo, self._kp, self._kv)
        self._braked = False

    @property
    def gripper_target(self) -> tuple[float, float]:
        """The last gripper command: width (m) and force (N)."""
        return self._width_target, self._force
