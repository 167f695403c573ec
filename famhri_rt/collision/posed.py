"""Capsule proxies posed in the base frame for one configuration.

For a body with pose ``(R, t)`` (from Pinocchio FK) and a capsule ``[a, b]`` in
its frame, the world segment is ``[R a' + t, R b' + t]`` with ``a' = a`` (or
``a + sign * w/2 * e_y`` for a finger at opening ``w``). The bounding sphere
(centre = the segment midpoint, radius = half length + capsule radius) feeds
the cheap prefilter of :mod:`famhri_rt.collision.distances`.

Every body is rigidly attached to a joint ``j`` (``panda_link0`` to the
universe, the hand and fingers to joint 7), so the end points are stored once
in their joint's frame, ``a^J = jMf a'``, and posed from the joint placements
``oMi[j]`` alone. Pinocchio keeps ``data.oMi`` as one contiguous array of
``SE3`` (a column-major rotation followed by the translation, 12 doubles
each), so the poser reads it through a single strided ``(n_joints, 4, 3)``
view ``G_j = [R_j^T; t_j^T]``: a homogeneous row ``[p^T 1]`` maps to
``[p^T 1] G_j = (R_j p + t_j)^T``, and all end points of all capsules come out
of one product ``[a^J 1; b^J 1; m^J 1] G_j`` (``m`` the midpoint, the FCL
frame's origin), with no per-joint Python call. The same product poses the
FCL frame's rotation: a direction row ``[e^T 0]`` maps to ``(R_j e)^T``, so the
rows ``[x^J 0; y^J 0; z^J 0]`` (the capsule frame's axes in the joint frame,
the columns of ``L^J``) give ``(R_j L^J)^T``, the transpose of the rotation FCL
is handed (:meth:`CapsulePoser.place`). The six rows ``P_i`` of capsule ``i``
sit in one block matrix ``P`` (6 rows per capsule, 4 columns per joint, block
``(i, j_i)`` = ``P_i``, zeros elsewhere), so that ``P [G_0; G_1; ...]``, one
matrix product with the placements stacked as they lie in memory, gives every
row ``P_i G_{j_i}`` at once.
The layout is checked against ``oMi[j]`` at construction; a model whose data
does not match falls back to copying the placements joint by joint.
"""

from __future__ import annotations

from dataclasses import dataclass

import coal
import fcl
import numpy as np
import pinocchio as pin

from famhri_rt.collision.proxies import LinkProxy
from famhri_rt.kinematics.panda import PandaKinematics


def capsule_frame(a: np.ndarray, b: np.ndarray) -> pin.SE3:
    """Placement whose z axis runs along ``b - a`` and whose origin is the midpoint
    (FCL's capsules are centred, axis along z)."""
    d = b - a
    L = float(np.linalg.norm(d))
    z = d / L if L > 1e-12 else np.array([0.0, 0.0, 1.0])
    h = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(h, z)
    x /= np.linalg.norm(x)
    return pin.SE3(np.column_stack([x, np.cross(z, x), z]), 0.5 * (a + b))


@dataclass(frozen=True)
class PosedCapsules:
    """Arrays over the bodies: ends ``a``, ``b`` (n, 3), radii (n,), frame ids,
    bounding-sphere centres (n, 3) and radii (n,), all in m, base frame."""

    names: tuple[str, ...]
    frame_ids: tuple[int, ...]
    a: np.ndarray
    b: np.ndarray
    radius: np.ndarray
    centre: np.ndarray
    sphere_radius: np.ndarray


def _joint_placements_view(kin: PandaKinematics) -> np.ndarray | None:
    """A live ``(njoints, 4, 3)`` view ``[R_j^T; t_j^T]`` of ``data.oMi``, or ``None``
    when the memory layout is not the expected one."""
    oMi = kin.data.oMi
    n = len(oMi)
    R0 = oMi[0].rotation
    if R0.dtype != np.float64 or R0.strides != (8, 24):
        return None
    base = R0.__array_interface__["data"][0]
    for j in range(n):
        if (oMi[j].rotation.__array_interface__["data"][0] != base + 96 * j
                or oMi[j].translation.__array_interface__["data"][0] != base + 96 * j + 72):
            return None
    G = np.lib.stride_tricks.as_strided(R0, shape=(n, 4, 3), strides=(96, 24, 8), writeable=False)
    for j in range(n):  # the view must read what Pinocchio reports
        if not (np.array_equal(G[j, :3].T, oMi[j].rotation) and np.array_equal(G[j, 3], oMi[j].translation)):
            return None
    return G


class CapsulePoser:
    """Poses a fixed set of proxies; call :meth:`pose` (or :meth:`pose_into`) after ``kin.update(q)``."""

    def __init__(self, kin: PandaKinematics, proxies: tuple[LinkProxy, ...]) -> None:
        self.kin = kin
        self.names = tuple(p.frame for p in proxies)
        self.frame_ids = tuple(kin.frame_id(p.frame) for p in proxies)
        self._a = np.array([p.capsule.a for p in proxies])
        self._b = np.array([p.capsule.b for p in proxies])
        self._sign = np.array([p.finger_sign for p in proxies])
        self.radius = np.array([p.capsule.radius for p in proxies])
        self._local = [capsule_frame(p.capsule.a, p.capsule.b) for p in proxies]
        n = len(proxies)
        frames = [kin.model.frames[f] for f in self.frame_ids]
        #: parent joint of each body (0 = universe), the index into the joint placements
        self.joint = np.array([int(f.parentJoint) for f in frames])
        jMf = [f.placement for f in frames]
        #: rotation of each FCL capsule frame relative to its joint frame
        self.local_rotation = np.array([M.rotation @ L.rotation for M, L in zip(jMf, self._local)])
        # rows in the joint frame at a zero opening: end points and midpoint [x y z 1], then the
        # FCL frame's axes [e 0] (the columns of local_rotation); and the finger axis (hand y) there
        self._P0 = np.zeros((n, 6, 4))
        self._P0[:, :3, 3] = 1.0
        self._P0[:, 0, :3] = [M.act(a) for M, a in zip(jMf, self._a)]
        self._P0[:, 1, :3] = [M.act(b) for M, b in zip(jMf, self._b)]
        self._P0[:, 2, :3] = 0.5 * (self._P0[:, 0, :3] + self._P0[:, 1, :3])
        self._P0[:, 3:, :3] = self.local_rotation.transpose(0, 2, 1)
        self._ey = np.array([M.rotation[:, 1] for M in jMf])
        self._P = self._P0.copy()
        self._width = 0.0
        self._G = _joint_placements_view(kin)
        nj = len(kin.data.oMi)
        self._Gcopy = np.zeros((nj, 4, 3))
        self._P_block = np.zeros((n, 6, nj, 4))  # P_i in block (i, j_i) (module doc), as (6 n, 4 nj)
        self._P_block[np.arange(n), :, self.joint] = self._P0
        self._P_rows = self._P_block.reshape(6 * n, 4 * nj)
        self._fingers = np.flatnonzero(self._sign)
        self._points = np.zeros((n, 6, 3))
        self._points_rows = self._points.reshape(6 * n, 3)
        #: posed end points ``a``, ``b`` and midpoints (views into one buffer, m, base frame)
        self.a, self.b, self.centre = self._points[:, 0], self._points[:, 1], self._points[:, 2]
        self._ends = self._points[:, :2]
        self._frames_T = self._points[:, 3:]  # (R_j L^J)^T per capsule: the FCL rotations, transposed
        self.half_length = 0.5 * np.linalg.norm(self._b - self._a, axis=1)
        self.sphere_radius = self.half_length + self.radius

    def _set_width(self, gripper_width: float) -> None:
        if gripper_width != self._width:
            shift = (0.5 * gripper_width * self._sign)[:, None] * self._ey
            self._P[:, :3, :3] = self._P0[:, :3, :3] + shift[:, None, :]  # points move, axes do not
            f = self._fingers
            self._P_block[f, :, self.joint[f]] = self._P[f]
            self._width = gripper_width

    def placements(self) -> np.ndarray:
        """The joint placements ``[R_j^T; t_j^T]`` (njoints, 4, 3) of the last update."""
        if self._G is not None:
            return self._G
        G = self._Gcopy
        for j, M in enumerate(self.kin.data.oMi):
            G[j, :3] = M.rotation.T
            G[j, 3] = M.translation
        return G

    def pose_into(self, gripper_width: float = 0.08) -> None:
        """Fill :attr:`a`, :attr:`b`, :attr:`centre` (m, base frame) and the FCL frames'
        rotations in place: one matrix product (module doc)."""
        if gripper_width != self._width:
            self._set_width(gripper_width)
        G = self.placements()
        np.dot(self._P_rows, G.reshape(4 * len(G), 3), out=self._points_rows)

    @property
    def axis(self) -> np.ndarray:
        """Axis vectors ``b - a`` (n, 3) of the last pose (m)."""
        return self.b - self.a

    def place(self, obj: fcl.CollisionObject, i: int) -> None:
        """Set ``obj`` (capsule ``i``'s FCL object) to its pose of the last :meth:`pose_into`."""
        obj.setRotation(self._frames_T[i].T)
        obj.setTranslation(self.centre[i])

    def place_transform(self, T: coal.Transform3s, i: int) -> None:
        """Set the coal pose ``T`` to capsule ``i``'s FCL frame of the last :meth:`pose_into`."""
        T.setRotation(self._frames_T[i].T)
        T.setTranslation(self.centre[i])

    def fcl_rotation(self, i: int) -> np.ndarray:
        """Rotation (3x3) of capsule ``i``'s FCL frame in the base frame, after :meth:`pose_into`."""
        return self._frames_T[i].T.copy()

    def fcl_placement(self, i: int, gripper_width: float = 0.08) -> tuple[np.ndarray, np.ndarray]:
        """Rotation and translation of capsule ``i``'s FCL frame in the base frame."""
        self.pose_into(gripper_width)
        return self.fcl_rotation(i), self.centre[i].copy()

    def pose(self, gripper_width: float = 0.08) -> PosedCapsules:
        """World capsules at the configuration of the last ``kin.update`` (m), as copies."""
        self.pose_into(gripper_width)
        return PosedCapsules(self.names, self.frame_ids, self.a.copy(), self.b.copy(), self.radius,
                             self.centre.copy(), self.sphere_radius.copy())
