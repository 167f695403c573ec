"""The Panda arm in Pinocchio: forward kinematics and TCP Jacobians.

The model is ``panda.urdf`` of ``example-robot-data`` (the same file MuJoCo
compiles), reduced to the 7 arm joints by locking both finger joints at 0 with
``pinocchio.buildReducedModel``; the finger frames stay in the model. Frames:

- ``panda_hand_tcp``: Franka's default end-effector frame, 0.1034 m along the
  hand's z axis, between the fingertips.
- Jacobians are ``LOCAL_WORLD_ALIGNED``: ``[v; w] = J(q) dq`` is the linear
  velocity (m/s) of the frame origin and the angular velocity (rad/s), both in
  base-frame axes.

One forward pass per configuration: :meth:`PandaKinematics.update` remembers
the ``q`` it was last called with (its bytes) and returns at once when called
again with the same values, and every query goes through it. A control tick
updates at the commanded ``q`` several times (distances, diff-IK, monitors,
and the next tick starts from the command the monitors checked), so only the
first call of each new ``q`` costs a Pinocchio pass. Anything that writes
``data`` with another configuration must call :meth:`invalidate`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from famhri_rt.assets import panda_urdf
from famhri_rt.kinematics.errors import KinematicsError
from famhri_rt.robot import ARM_JOINTS

TCP_FRAME = "panda_hand_tcp"
FINGER_JOINTS: tuple[str, ...] = ("panda_finger_joint1", "panda_finger_joint2")
LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def load_panda_model() -> pin.Model:
    """The arm-only (7 DoF) Pinocchio model of the Panda, fingers locked at 0."""
    full = pin.buildModelFromUrdf(str(panda_urdf()))
    lock = [full.getJointId(name) for name in FINGER_JOINTS]
    if any(j >= full.njoints for j in lock):
        raise KinematicsError("panda.urdf has no finger joints to lock")
    reduced = pin.buildReducedModel(full, lock, pin.neutral(full))
    if tuple(reduced.names[1:]) != ARM_JOINTS:
        raise KinematicsError(f"unexpected joints in the reduced model: {list(reduced.names[1:])}")
    return reduced


@dataclass
class PandaKinematics:
    """Pinocchio model + data of the arm with cached frame ids.

    Not thread-safe: one instance per control loop (the ``data`` is reused).
    """

    model: pin.Model = field(default_factory=load_panda_model)

    def __post_init__(self) -> None:
        self.data = self.model.createData()
        if not self.model.existFrame(TCP_FRAME):
            raise KinematicsError(f"frame {TCP_FRAME} missing from the model")
        self.tcp_id = self.model.getFrameId(TCP_FRAME)
        self.q_min = self.model.lowerPositionLimit.copy()
        self.q_max = self.model.upperPositionLimit.copy()
        self._q_key: bytes | None = None
        self._J_key: bytes | None = None
        self._J_tcp = np.zeros((6, self.model.nv))

    @property
    def nq(self) -> int:
        """Number of joints (7)."""
        return int(self.model.nq)

    def frame_id(self, name: str) -> int:
        """Id of a frame by name; raises :class:`KinematicsError` if unknown."""
        if not self.model.existFrame(name):
            raise KinematicsError(f"unknown frame {name!r}")
        return int(self.model.getFrameId(name))

    def update(self, q: np.ndarray) -> None:
        """Compute all joint and frame placements and joint Jacobians at ``q`` (rad).

        A no-op when ``q`` has the same values as at the last update.
        """
        if type(q) is not np.ndarray or q.dtype != np.float64:
            q = np.ascontiguousarray(q, dtype=float)
        key = q.tobytes()  # C-order bytes of the values, whatever the strides
        if key == self._q_key:
            return
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        self._q_key = key

    def invalidate(self) -> None:
        """Forget the last configuration (after writing ``data`` by other means)."""
        self._q_key = self._J_key = None

    def tcp_pose(self, q: np.ndarray) -> pin.SE3:
        """Pose of ``panda_hand_tcp`` in the base frame at ``q`` (a copy)."""
        self.update(q)
        return self.data.oMf[self.tcp_id].copy()

    def tcp_jacobian(self, q: np.ndarray) -> np.ndarray:
        """6x7 ``LOCAL_WORLD_ALIGNED`` Jacobian of the TCP at ``q``.

        Computed once per configuration and shared: do not modify the returned array.
        """
        self.update(q)
        if self._J_key != self._q_key:
            self._J_tcp = pin.getFrameJacobian(self.model, self.data, self.tcp_id, LWA)
            self._J_key = self._q_key
        return self._J_tcp

    def tcp_pose_and_jacobian(self, q: np.ndarray) -> tuple[pin.SE3, np.ndarray]:
        """Both at once, sharing one forward pass (the per-tick call of the diff-IK).

        The pose is a view into ``data`` (no copy): valid until the next update.
        """
        self.update(q)
        J = pin.getFrameJacobian(self.model, self.data, self.tcp_id, LWA)
        return self.data.oMf[self.tcp_id], J

    def world_jacobian(self) -> np.ndarray:
        """The 6x7 joint Jacobian in the ``WORLD`` convention after :meth:`update`.

        Column ``j`` is the motion axis of joint ``j + 1`` as a spatial velocity
        at the base origin: ``[o_j x z_j; z_j]`` for a revolute joint with axis
        ``z_j`` through ``o_j``. A point ``p`` rigidly attached to the body of
        joint ``j`` moves at ``dp/dt = sum_{i <= j} (v_i + w_i x p) dq_i``
        (see :meth:`point_jacobian`).
        """
        return self.data.J

    def frame_pose(self, frame: int) -> pin.SE3:
        """Pose of a frame after :meth:`update` (no recomputation)."""
        return self.data.oMf[frame]

    def point_jacobian(self, frame: int, point: np.ndarray) -> np.ndarray:
        """3x7 Jacobian of a base-frame ``point`` (m) rigidly attached to ``frame``.

        ``dp/dt = J_v dq + w x (p - o) = (J_v - [p - o]x J_w) dq``, with ``o`` the
        frame origin. Call :meth:`update` first.
        """
        J = pin.getFrameJacobian(self.model, self.data, frame, LWA)
        r = point - self.data.oMf[frame].translation
        Jv, Jw = J[:3], J[3:]
        # (w x r) per column, written out (np.cross is slow on small arrays)
        return np.vstack((Jv[0] + Jw[1] * r[2] - Jw[2] * r[1],
                          Jv[1] + Jw[2] * r[0] - Jw[0] * r[2],
                          Jv[2] + Jw[0] * r[1] - Jw[1] * r[0]))

    def manipulability(self, J: np.ndarray) -> float:
        """Yoshikawa's measure ``sqrt(det(J J^T))`` of a 6x7 Jacobian."""
        return float(np.sqrt(max(np.linalg.det(J @ J.T), 0.0)))
