"""Per-tick distances between the arm's capsules and the world (python-fcl).

Pairs: every capsule against every obstacle (the table only against bodies
above ``panda_link1``, which stands on it), and the self pairs of
:func:`self_collision_pairs`. A pair is sent to FCL only when a cheap lower
bound of its distance, computed in numpy for all capsules at once, is below the
influence distance: for an object, the distance from its bounding-sphere
centre to the capsule's axis segment minus both radii; for the table, the
capsule's lowest point ``min(a_z, b_z) - r`` above its top; for a self pair,
the gap between the two capsules' bounding spheres. Each is a lower bound of
the true distance, so no pair within the influence distance is missed. FCL runs with signed distance enabled, so penetration gives
``d < 0`` instead of FCL's default ``-1``.

Each result carries the witness points (base frame, m) and the unit normal
``n`` pointing from the other body to the robot point, ``n = sign(d) (p_r - p_o)
/ |p_r - p_o|``, and converts into a :class:`CollisionRow` for the dampers with
the point Jacobians of :meth:`PandaKinematics.point_jacobian`.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import fcl
import numpy as np

from famhri_rt.collision.obstacles import Obstacle
from famhri_rt.collision.posed import CapsulePoser, PosedCapsules
from famhri_rt.collision.proxies import LinkProxy, srdf_disabled_pairs
from famhri_rt.ik.dampers import CollisionRow
from famhri_rt.kinematics.panda import PandaKinematics
from famhri_rt.kinematics.so3 import cross

ON_TABLE = frozenset({"panda_link0", "panda_link1"})


@dataclass(frozen=True)
class Witness:
    """One pair's signed distance (m), witness points and normal (base frame)."""

    robot: str
    other: str
    distance: float
    p_robot: np.ndarray
    p_other: np.ndarray
    normal: np.ndarray
    robot_frame: int
    other_frame: int | None


def self_collision_pairs(poser: CapsulePoser, posed_ready: PosedCapsules) -> list[tuple[int, int]]:
    """Index pairs not disabled by the SRDF and not already touching at the ready pose."""
    disabled = srdf_disabled_pairs()
    out = []
    for i, j in itertools.combinations(range(len(poser.names)), 2):
        if frozenset((poser.names[i], poser.names[j])) in disabled:
            continue
        if _capsule_distance(posed_ready, i, j) <= 0.0:
            continue
        out.append((i, j))
    return out


def _capsule_distance(pc: PosedCapsules, i: int, j: int) -> float:
    return _fcl_pair(_capsule_object(pc, i), _capsule_object(pc, j))[0]


def _capsule_transform(a: np.ndarray, b: np.ndarray) -> fcl.Transform:
    """FCL capsules are centred with their axis along z: rotate z onto ``b - a``."""
    d = b - a
    L = float(np.linalg.norm(d))
    z = d / L if L > 1e-12 else np.array([0.0, 0.0, 1.0])
    h = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = cross(h, z)
    x /= math.sqrt(float(x @ x))
    R = np.empty((3, 3))
    R[:, 0], R[:, 1], R[:, 2] = x, cross(z, x), z
    return fcl.Transform(R, 0.5 * (a + b))


def _capsule_object(pc: PosedCapsules, i: int) -> fcl.CollisionObject:
    L = float(np.linalg.norm(pc.b[i] - pc.a[i]))
    return fcl.CollisionObject(fcl.Capsule(float(pc.radius[i]), L), _capsule_transform(pc.a[i], pc.b[i]))


_REQUEST = fcl.DistanceRequest(enable_nearest_points=True, enable_signed_distance=True)


def _fcl_pair(o1: fcl.CollisionObject, o2: fcl.CollisionObject) -> tuple[float, np.ndarray, np.ndarray]:
    res = fcl.DistanceResult()
    d = fcl.distance(o1, o2, _REQUEST, res)
    return float(d), np.asarray(res.nearest_points[0]), np.asarray(res.nearest_points[1])


class DistanceField:
    """Distances of the posed capsules to obstacles and between links, each tick."""

    def __init__(self, kin: PandaKinematics, proxies: tuple[LinkProxy, ...], influence: float = 0.10,
                 ready_q: np.ndarray | None = None) -> None:
        from famhri_rt.robot import READY_Q

        self.kin, self.influence = kin, influence
        self.poser = CapsulePoser(kin, proxies)
        kin.update(READY_Q if ready_q is None else ready_q)
        self.self_pairs = self_collision_pairs(self.poser, self.poser.pose())
        self._pi = np.array([i for i, _ in self.self_pairs], dtype=int)
        self._pj = np.array([j for _, j in self.self_pairs], dtype=int)
        pc = self.poser.pose()
        self._caps = [_capsule_object(pc, i) for i in range(len(pc.names))]
        self._len2 = np.maximum(np.einsum("ij,ij->i", pc.b - pc.a, pc.b - pc.a), 1e-18)
        self._above_table = np.array([n not in ON_TABLE for n in pc.names])

    def witnesses(self, obstacles: list[Obstacle], gripper_width: float = 0.08,
                  exclude: frozenset[str] = frozenset()) -> list[Witness]:
        """All pairs within the influence distance at the configuration of the last
        ``kin.update``; obstacles whose id is in ``exclude`` (held object, target on
        the final approach) are skipped."""
        pc = self.poser.pose(gripper_width)
        out: list[Witness] = []
        placed: set[int] = set()

        def cap(i: int) -> fcl.CollisionObject:
            if i not in placed:
                R, t = self.poser.fcl_placement(i, gripper_width)
                self._caps[i].setTransform(fcl.Transform(R, t))
                placed.add(i)
            return self._caps[i]

        low = np.minimum(pc.a[:, 2], pc.b[:, 2]) - pc.radius
        objs = [ob for ob in obstacles if ob.id not in exclude and not ob.is_table]
        if objs:
            # distance from each obstacle's bounding-sphere centre to each capsule axis, all at once (n_obs, n_caps)
            c = np.array([ob.centre for ob in objs])
            r = np.array([ob.radius for ob in objs])
            d_ab = pc.b - pc.a
            t = np.clip(np.einsum("okj,kj->ok", c[:, None, :] - pc.a[None], d_ab) / self._len2, 0.0, 1.0)
            foot = pc.a[None] + t[..., None] * d_ab[None]
            gap = np.sqrt(np.einsum("okj,okj->ok", foot - c[:, None, :], foot - c[:, None, :])) - pc.radius[None] - r[:, None]
            for o_idx, i in zip(*np.nonzero(gap < self.influence)):
                ob = objs[o_idx]
                d, p_r, p_o = _fcl_pair(cap(i), ob.obj)
                if d < self.influence:
                    out.append(Witness(pc.names[i], ob.id, d, p_r, p_o, _normal(d, p_r, p_o, pc.centre[i] - ob.centre),
                                       pc.frame_ids[i], None))
        for ob in obstacles:
            if not ob.is_table or ob.id in exclude:
                continue
            top = ob.centre[2] + 0.01
            for i in np.flatnonzero((low - top < self.influence) & self._above_table).tolist():
                d, p_r, p_o = _fcl_pair(cap(i), ob.obj)
                if d < self.influence:
                    out.append(Witness(pc.names[i], ob.id, d, p_r, p_o, _normal(d, p_r, p_o, pc.centre[i] - ob.centre),
                                       pc.frame_ids[i], None))
        gaps = (np.linalg.norm(pc.centre[self._pi] - pc.centre[self._pj], axis=1)
                - pc.sphere_radius[self._pi] - pc.sphere_radius[self._pj])
        for k in np.flatnonzero(gaps < self.influence).tolist():
            i, j = self.self_pairs[k]
            d, p_i, p_j = _fcl_pair(cap(i), cap(j))
            if d < self.influence:
                out.append(Witness(pc.names[i], pc.names[j], d, p_i, p_j, _normal(d, p_i, p_j, pc.centre[i] - pc.centre[j]),
                                   pc.frame_ids[i], pc.frame_ids[j]))
        return out

    def rows(self, witnesses: list[Witness]) -> list[CollisionRow]:
        """Damper rows (distance, normal, point Jacobians) of the witnesses."""
        rows = []
        for w in witnesses:
            Ja = self.kin.point_jacobian(w.robot_frame, w.p_robot)
            Jb = None if w.other_frame is None else self.kin.point_jacobian(w.other_frame, w.p_other)
            rows.append(CollisionRow(w.distance, w.normal, Ja, Jb))
        return rows


def _normal(d: float, p_r: np.ndarray, p_o: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    v = (p_r - p_o) * (1.0 if d >= 0.0 else -1.0)
    n = float(np.linalg.norm(v))
    if n < 1e-9:
        v, n = fallback, float(np.linalg.norm(fallback))
    return v / n if n > 1e-12 else np.array([0.0, 0.0, 1.0])


def minimum_distance(witnesses: list[Witness]) -> float:
    """Smallest distance (m) among the witnesses, ``inf`` when none is near."""
    return min((w.distance for w in witnesses), default=float("inf"))
