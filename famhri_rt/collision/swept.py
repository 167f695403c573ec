"""Plan-time check of a segment's sampled path against the exact meshes.

In the loop the arm is a set of conservative capsules; before a segment runs,
its sampled joint path ``q_0 .. q_K`` (rad) is checked with the collision
meshes themselves: every body's STL as a python-fcl ``BVHModel`` (the fingers'
collision boxes as ``Box``), posed by Pinocchio FK at each sample, against the
obstacles (scene objects and the table; the table only for bodies above
``panda_link1``). One mesh-box distance costs tens of microseconds, fine at
plan time and far too slow per tick. Samples should be dense enough that a
body moves less than ``clearance`` between two of them.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import fcl
import numpy as np
import pinocchio as pin

from famhri_rt.assets import panda_urdf, share_dir
from famhri_rt.collision.distances import ON_TABLE
from famhri_rt.collision.obstacles import Obstacle
from famhri_rt.collision.proxies import BODIES, FINGER_SIGN
from famhri_rt.collision.stl import read_binary_stl
from famhri_rt.kinematics.panda import PandaKinematics

_REQ = fcl.DistanceRequest(enable_nearest_points=False)


@dataclass(frozen=True)
class SweptResult:
    """``clear`` when every sample keeps ``distance > clearance`` (m) to every obstacle.

    ``min_distance`` is 0 for meshes in contact (no penetration depth for
    meshes); ``sample``, ``body`` and ``obstacle`` name where it occurred.
    """

    clear: bool
    min_distance: float
    sample: int | None
    body: str | None
    obstacle: str | None


@dataclass(frozen=True)
class _Part:
    body: str
    geom: fcl.CollisionGeometry
    placement: pin.SE3  # in the body frame


@cache
def _mesh_parts() -> tuple[_Part, ...]:
    model = pin.buildModelFromUrdf(str(panda_urdf()))
    geom = pin.buildGeomFromUrdf(model, str(panda_urdf()), pin.GeometryType.COLLISION,
                                 package_dirs=[str(share_dir())])
    parts = []
    for g in geom.geometryObjects:
        frame = model.frames[g.parentFrame]
        if frame.name not in BODIES:
            continue
        M = frame.placement.inverse() * g.placement
        if g.meshPath and str(g.meshPath).lower().endswith(".stl"):
            tris = read_binary_stl(g.meshPath) * np.asarray(g.meshScale)
            bvh = fcl.BVHModel()
            verts = tris.reshape(-1, 3)
            bvh.beginModel(len(verts), len(tris))
            bvh.addSubModel(verts, np.arange(len(verts)).reshape(-1, 3))
            bvh.endModel()
            parts.append(_Part(frame.name, bvh, M))
        else:
            h = np.asarray(g.geometry.halfSide)
            parts.append(_Part(frame.name, fcl.Box(*(2.0 * h)), M))
    return tuple(parts)


class SweptChecker:
    """Mesh-exact clearance of sampled joint paths."""

    def __init__(self, kin: PandaKinematics) -> None:
        self.kin = kin
        self.parts = _mesh_parts()
        self._objs = [fcl.CollisionObject(p.geom, fcl.Transform()) for p in self.parts]
        self._fids = [kin.frame_id(p.body) for p in self.parts]

    def check(self, path: list[np.ndarray], obstacles: list[Obstacle], clearance: float = 0.0,
              gripper_width: float = 0.08, exclude: frozenset[str] = frozenset()) -> SweptResult:
        """Smallest mesh distance (m) along ``path``; stops at the first sample at or below ``clearance``."""
        best = (float("inf"), None, None, None)
        for k, q in enumerate(path):
            self.kin.update(q)
            for part, obj, fid in zip(self.parts, self._objs, self._fids):
                shift = pin.SE3(np.eye(3), np.array([0.0, FINGER_SIGN.get(part.body, 0.0) * gripper_width / 2, 0.0]))
                M = self.kin.data.oMf[fid] * shift * part.placement
                obj.setTransform(fcl.Transform(M.rotation, M.translation))
                for ob in obstacles:
                    if ob.id in exclude or (ob.is_table and part.body in ON_TABLE):
                        continue
                    res = fcl.DistanceResult()
                    d = max(float(fcl.distance(obj, ob.obj, _REQ, res)), 0.0)  # FCL: -1 on mesh overlap
                    if d < best[0]:
                        best = (d, k, part.body, ob.id)
            if best[0] <= clearance:
                return SweptResult(False, best[0], best[1], best[2], best[3])
        return SweptResult(True, best[0], best[1], best[2], best[3])
