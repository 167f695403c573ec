"""Capsule proxies posed in the base frame for one configuration.

For a body with pose ``(R, t)`` (from Pinocchio FK) and a capsule ``[a, b]`` in
its frame, the world segment is ``[R a' + t, R b' + t]`` with ``a' = a`` (or
``a + sign * w/2 * e_y`` for a finger at opening ``w``). The bounding sphere
(centre = the segment midpoint, radius = half length + capsule radius) feeds
the cheap prefilter of :mod:`famhri_rt.collision.distances`.
"""

from __future__ import annotations

from dataclasses import dataclass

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


class CapsulePoser:
    """Poses a fixed set of proxies; call :meth:`pose` after ``kin.update(q)``."""

    def __init__(self, kin: PandaKinematics, proxies: tuple[LinkProxy, ...]) -> None:
        self.kin = kin
        self.names = tuple(p.frame for p in proxies)
        self.frame_ids = tuple(kin.frame_id(p.frame) for p in proxies)
        self._a = np.array([p.capsule.a for p in proxies])
        self._b = np.array([p.capsule.b for p in proxies])
        self._sign = np.array([p.finger_sign for p in proxies])
        self.radius = np.array([p.capsule.radius for p in proxies])
        self._local = [capsule_frame(p.capsule.a, p.capsule.b) for p in proxies]

    def fcl_placement(self, i: int, gripper_width: float = 0.08) -> tuple[np.ndarray, np.ndarray]:
        """Rotation and translation of capsule ``i``'s FCL frame in the base frame."""
        M = self.kin.data.oMf[self.frame_ids[i]] * self._local[i]
        if self._sign[i] != 0.0:
            R0 = self.kin.data.oMf[self.frame_ids[i]].rotation
            return M.rotation, M.translation + R0[:, 1] * (self._sign[i] * 0.5 * gripper_width)
        return M.rotation, M.translation

    def pose(self, gripper_width: float = 0.08) -> PosedCapsules:
        """World capsules at the configuration of the last ``kin.update`` (m)."""
        shift = np.zeros_like(self._a)
        shift[:, 1] = self._sign * 0.5 * gripper_width
        oMf = self.kin.data.oMf
        R = np.array([oMf[f].rotation for f in self.frame_ids])
        t = np.array([oMf[f].translation for f in self.frame_ids])
        a = np.einsum("nij,nj->ni", R, self._a + shift) + t
        b = np.einsum("nij,nj->ni", R, self._b + shift) + t
        centre = 0.5 * (a + b)
        sphere = 0.5 * np.linalg.norm(b - a, axis=1) + self.radius
        return PosedCapsules(self.names, self.frame_ids, a, b, self.radius, centre, sphere)
