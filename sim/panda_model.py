"""The simulated Panda: ``panda.urdf`` compiled by MuJoCo, completed with MjSpec.

The URDF is the one Pinocchio loads (``famhri_rt.assets.panda_urdf``), so the
kinematics of the simulated arm and of the controller agree exactly. MuJoCo's
URDF importer merges bodies joined by fixed joints (``panda_link0`` into the
world, ``panda_link8``/``panda_hand``/``panda_hand_tcp`` into ``panda_link7``),
turns the finger ``mimic`` into one joint equality ``q_f2 = q_f1`` (kept, not
duplicated) and drops the visual meshes (the collision STLs are drawn).

What this module adds (see ``docs/sim.md`` for the measurements behind it):

* options: ``timestep`` 1 ms, ``implicitfast`` integrator (the servo damping is
  integrated implicitly, so stiff gains stay stable at 1 ms), elliptic friction
  cones, ``impratio`` 10;
* arm joints: armature ``ARMATURE`` (kg m^2), viscous damping ``DAMPING``
  (N m s/rad), gravity compensation of every arm body routed through the
  actuators (``actgravcomp``) and a joint-level clamp of the *total* actuator
  torque to the Panda's ``tau_max``;
* per joint ``i`` a position servo ``panda_joint{i}_servo``
  ``tau = kp (q_ref - q) + kv (dq_ref - dq)`` realised with MuJoCo's position
  actuator by the control ``u = q_ref + (kv / kp) dq_ref``, and a motor
  ``panda_joint{i}_ff`` for the feed-forward torque (N m);
* the gripper: a fixed tendon ``panda_gripper_width = q_f1 + q_f2`` (the finger
  distance, m) driven by one position actuator ``panda_gripper`` whose force is
  capped at the commanded grasp force (each finger presses with that force);
* the TCP site ``tcp`` on ``panda_link7`` where the URDF puts ``panda_hand_tcp``
  (0.107 m flange + 0.1034 m along z, rotated -45 deg about z);
* names for every robot geom (``panda_link0`` ... ``panda_link7``,
  ``panda_hand``, ``panda_leftfinger_<k>``, ``panda_rightfinger_<k>``) and
  finger pads with friction 1.5, ``condim`` 4 and stiffer contacts.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from famhri_rt.assets import panda_urdf, share_dir
from famhri_rt.robot import ARM_JOINTS, GRIPPER_MAX_WIDTH
from famhri_rt.safety.limits import GRIPPER_FORCE_CONTINUOUS, GRIPPER_FORCE_MAX, PANDA, TCP_OFFSET

#: Position gains (N m/rad) of the joint servos, Menagerie-like.
KP: np.ndarray = np.array([4500.0, 4500.0, 3500.0, 3500.0, 2000.0, 2000.0, 2000.0])
#: Velocity gains (N m s/rad); ``kv = 2 sqrt(kp)`` (see docs/sim.md for the choice).
KV: np.ndarray = 2.0 * np.sqrt(KP)
#: Rotor inertia added to each arm joint (kg m^2).
ARMATURE: float = 0.1
#: Viscous joint damping (N m s/rad).
DAMPING: float = 1.0

#: Gripper servo on the finger distance: stiffness (N/m) and damping (N s/m).
GRIPPER_KP: float = 5000.0
GRIPPER_KV: float = 100.0
#: Finger joint armature (kg) and damping (N s/m).
FINGER_ARMATURE: float = 0.05
FINGER_DAMPING: float = 5.0
#: Friction coefficients of the finger pads (sliding, torsional m, rolling m).
FINGER_FRICTION: tuple[float, float, float] = (1.5, 0.01, 0.0001)
#: Stiffer contacts on the finger pads (time constant s, damping ratio; solimp):
#: a 70 N squeeze sinks the pads 0.35 mm each into a cup instead of 1.6 mm.
FINGER_SOLREF: tuple[float, float] = (0.005, 1.0)
FINGER_SOLIMP: tuple[float, float, float, float, float] = (0.95, 0.99, 0.001, 0.5, 2.0)
#: Contact priority of the finger pads: their friction and stiffness win over the
#: other geom's (MuJoCo otherwise takes the larger friction and mixes the rest).
FINGER_PRIORITY: int = 2

#: Distance (m) from ``panda_link7``'s origin to the hand (URDF ``panda_joint8``).
FLANGE_OFFSET: float = 0.107

FINGER_JOINTS: tuple[str, str] = ("panda_finger_joint1", "panda_finger_joint2")
FINGER_BODIES: tuple[str, str] = ("panda_leftfinger", "panda_rightfinger")
ARM_BODIES: tuple[str, ...] = tuple(f"panda_link{i}" for i in range(1, 8))
GRIPPER_TENDON = "panda_gripper_width"
GRIPPER_ACTUATOR = "panda_gripper"
TCP_SITE = "tcp"

_LINK_RGBA = (0.92, 0.92, 0.90, 1.0)
_HAND_RGBA = (0.25, 0.25, 0.27, 1.0)


def servo_name(i: int) -> str:
    """Name of the position servo of arm joint ``i`` (0-based)."""
    return f"{ARM_JOINTS[i]}_servo"


def feedforward_name(i: int) -> str:
    """Name of the feed-forward torque motor of arm joint ``i`` (0-based)."""
    return f"{ARM_JOINTS[i]}_ff"


def set_position_gains(model: mujoco.MjModel, actuators: object, kp: object, kv: object) -> None:
    """Set the gains of compiled position actuators ``actuators`` (index or array): force
    ``kp (u - q) - kv dq``, MuJoCo's ``gainprm[0] = kp``, ``biasprm[1:3] = (-kp, -kv)``; 0 and 0 make
    them produce no servo force."""
    model.actuator_gainprm[actuators, 0] = kp
    model.actuator_biasprm[actuators, 1] = np.negative(kp)
    model.actuator_biasprm[actuators, 2] = np.negative(kv)


def _urdf_text() -> str:
    """``panda.urdf`` with ``package://`` URIs turned into absolute paths."""
    return panda_urdf().read_text().replace("package://", str(share_dir()) + "/")


def _set_options(spec: mujoco.MjSpec) -> None:
    spec.option.timestep = 0.001
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10.0
    spec.compiler.autolimits = True
    # The URDF importer sets discardvisual, which would drop the objects'
    # visual-only meshes (contype = conaffinity = 0) added later.
    spec.compiler.discardvisual = False


def _name_geoms(spec: mujoco.MjSpec) -> None:
    """Give every robot geom a stable name and a colour."""
    counts: dict[str, int] = {}
    for g in spec.geoms:
        body = g.parent.name
        g.castshadow = False  # self-shadowing of the coarse collision meshes renders as blotches
        if g.type == mujoco.mjtGeom.mjGEOM_MESH:
            g.name = "panda_hand" if g.meshname == "hand" else f"panda_{g.meshname}"
            g.rgba = _HAND_RGBA if g.meshname == "hand" else _LINK_RGBA
        else:
            k = counts.get(body, 0)
            counts[body] = k + 1
            g.name = f"{body}_{k}"
            g.rgba = _HAND_RGBA
        if body in FINGER_BODIES:
            g.friction = FINGER_FRICTION
            g.condim = 4
            g.solref = FINGER_SOLREF
            g.solimp = FINGER_SOLIMP
            g.priority = FINGER_PRIORITY


def _configure_arm(spec: mujoco.MjSpec) -> None:
    for i, name in enumerate(ARM_JOINTS):
        j = spec.joint(name)
        j.armature = ARMATURE
        j.damping = [DAMPING, 0.0, 0.0]
        j.actfrclimited = mujoco.mjtLimited.mjLIMITED_TRUE
        j.actfrcrange = [-PANDA.tau_max[i], PANDA.tau_max[i]]
        j.actgravcomp = True
    # Every URDF body, including those the compiler fuses into link 7 (hand),
    # so that the fused body's gravity is fully compensated.
    for body in spec.bodies:
        if body.name != "world":
            body.gravcomp = 1.0
    for name in FINGER_JOINTS:
        j = spec.joint(name)
        j.armature = FINGER_ARMATURE
        j.damping = [FINGER_DAMPING, 0.0, 0.0]
        j.actgravcomp = True


def _add_arm_actuators(spec: mujoco.MjSpec) -> None:
    for i, name in enumerate(ARM_JOINTS):
        servo = spec.add_actuator(name=servo_name(i), target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        servo.set_to_position(kp=float(KP[i]), kv=float(KV[i]))
        servo.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    for i, name in enumerate(ARM_JOINTS):
        ff = spec.add_actuator(name=feedforward_name(i), target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        ff.set_to_motor()
        ff.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        ff.ctrlrange = [-PANDA.tau_max[i], PANDA.tau_max[i]]


def _add_gripper(spec: mujoco.MjSpec) -> None:
    tendon = spec.add_tendon(name=GRIPPER_TENDON)
    for name in FINGER_JOINTS:
        tendon.wrap_joint(name, 1.0)
    act = spec.add_actuator(name=GRIPPER_ACTUATOR, target=GRIPPER_TENDON, trntype=mujoco.mjtTrn.mjTRN_TENDON)
    act.set_to_position(kp=GRIPPER_KP, kv=GRIPPER_KV)
    act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    act.ctrlrange = [0.0, GRIPPER_MAX_WIDTH]
    act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    act.forcerange = [-GRIPPER_FORCE_CONTINUOUS, GRIPPER_FORCE_CONTINUOUS]
    for name in FINGER_JOINTS:
        j = spec.joint(name)
        j.actfrclimited = mujoco.mjtLimited.mjLIMITED_TRUE
        j.actfrcrange = [-GRIPPER_FORCE_MAX, GRIPPER_FORCE_MAX]


def _add_tcp_site(spec: mujoco.MjSpec) -> None:
    """TCP site on link 7: ``p = (0, 0, 0.107 + 0.1034)`` m, ``R = Rz(-pi/4)``."""
    half = -math.pi / 8.0
    spec.body("panda_link7").add_site(
        name=TCP_SITE,
        pos=[0.0, 0.0, FLANGE_OFFSET + TCP_OFFSET],
        quat=[math.cos(half), 0.0, 0.0, math.sin(half)],
        size=[0.005, 0.005, 0.005],
        rgba=[1.0, 0.2, 0.2, 0.0],
    )


def panda_spec() -> mujoco.MjSpec:
    """A fresh MjSpec of the Panda with actuators, gripper and TCP site (not compiled)."""
    spec = mujoco.MjSpec.from_string(_urdf_text())
    spec.modelname = "famhri_panda"
    _set_options(spec)
    _name_geoms(spec)
    _configure_arm(spec)
    _add_arm_actuators(spec)
    _add_gripper(spec)
    _add_tcp_site(spec)
    return spec
