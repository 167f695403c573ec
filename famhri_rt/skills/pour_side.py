"""Which way to tilt a pour: toward the side where the swinging hand stays clear of the other objects.

A pour tilts the held cup by ``+a`` or ``-a`` about the horizontal radial axis
of the target; the hand and fingers swing down on the opposite side of the
cup's mouth, and the wrist (``panda_link6``) with them. For a TCP pose
``(p, R)`` the hand's collision points are ``p + R h_k``
(:func:`~famhri_rt.skills.hand_profile.hand_points`, TCP frame); the wrist,
which turns about the TCP's z axis with joint 7, is taken as its points
``(r_k, z_k)`` (:func:`~famhri_rt.skills.hand_profile.wrist_cylinder`) at every
eighth of a turn, ``(r cos phi, r sin phi, z)``. The clearance from an object is the distance from the nearest point to the
object's bounding box (centre ``c``, half-extents ``e``, yaw ignored, so the
box is the footprint's enclosing square when turned):

    clearance = min_k min_o || max(|p + R h_k - c_o| - e_o, 0) ||   (m).

The default side (``+a``, right-handed about the radial axis) is kept unless
its clearance at the full tilt is under ``tight`` and the other side's is
larger: the flip only serves the layouts where a neighbour stands in the
swing's way.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from functools import cache

import numpy as np

from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.state import PlanState

from .hand_profile import hand_points, wrist_cylinder

#: Clearance (m) under which the other side is considered.
TIGHT_CLEARANCE_M = 0.06


@cache
def swing_points() -> np.ndarray:
    """Hand points and the wrist's ring points (n, 3), TCP frame (m)."""
    rz = wrist_cylinder()
    phi = np.arange(8) * (np.pi / 4)
    ring = np.stack([np.outer(rz[:, 0], np.cos(phi)), np.outer(rz[:, 0], np.sin(phi)),
                     np.repeat(rz[:, 1:2], phi.size, axis=1)], axis=-1).reshape(-1, 3)
    return np.vstack([hand_points(), ring])


def hand_clearance(p: np.ndarray, R: np.ndarray, state: PlanState, scene: Scene, skip: Iterable[str]) -> float:
    """Distance (m) from the hand and wrist at TCP pose ``(p, R)`` to the nearest object's box, ``skip`` left out."""
    pts = np.asarray(p, dtype=float) + swing_points() @ np.asarray(R, dtype=float).T
    left_out = set(skip)
    best = float("inf")
    for oid, pose in state.objects.items():
        obj = scene.object(oid)
        if oid in left_out or obj is None:
            continue
        excess = np.maximum(np.abs(pts - np.asarray(pose.center, dtype=float)) - np.asarray(obj.size) / 2.0, 0.0)
        best = min(best, float(np.linalg.norm(excess, axis=1).min()))
    return best


def pour_sign(pose_for: Callable[[float], tuple[np.ndarray, np.ndarray]], state: PlanState, scene: Scene,
              skip: Iterable[str], tight: float = TIGHT_CLEARANCE_M) -> float:
    """``+1`` or ``-1``: the tilt side, given ``pose_for(sign) -> (p, R)``, the TCP pose at full tilt on that side.

    ``skip``: the held cup, the target and what it rests on (the pour height keeps the hand above those)."""
    left_out = tuple(skip)
    clear = {s: hand_clearance(*pose_for(s), state, scene, left_out) for s in (1.0, -1.0)}
    return -1.0 if clear[1.0] < tight and clear[-1.0] > clear[1.0] else 1.0
