"""How far the hand reaches below the TCP in a given orientation (for the pour height).

The bodies rigidly attached to the flange (``panda_link7``, the hand and the
fingers) keep fixed collision-geometry points ``p_k`` in the TCP frame (the
fingers taken both closed and fully open, so any opening lies between). For
a TCP rotation ``R`` (base frame) the hand's lowest point lies

    drop(R) = max_k ( -(R p_k)_z )      (m, below the TCP)

below the TCP. Upright (hand pointing down) the hand is above the TCP and
``drop`` is negative; tilted past the horizontal it swings down beside it.

Link 6 turns about joint 7's axis relative to the flange, and that axis is
the TCP's z axis. Its points, in cylindrical coordinates ``(r_k, z_k)`` about
that axis, are counted at their worst turn:

    min_phi (R (r cos phi, r sin phi, z))_z = R_zz z - r sqrt(R_zx^2 + R_zy^2),

so ``drop`` holds for any joint-7 angle. Link 5 and above are left to the
exact-mesh sweep that checks the whole arm before the segment runs.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from famhri_rt.collision.proxies import FINGER_SIGN, body_vertices
from famhri_rt.kinematics.panda import PandaKinematics
from famhri_rt.robot import READY_Q

#: Bodies fixed to the flange (the fingers slide along the hand's y axis).
HAND_BODIES: tuple[str, ...] = ("panda_link7", "panda_hand", "panda_leftfinger", "panda_rightfinger")
#: The body that turns about the TCP's z axis relative to the flange.
WRIST_BODY = "panda_link6"
#: Largest finger opening (m): each finger moves up to half of it.
MAX_OPENING = 0.08


def _in_tcp_frame(names: tuple[str, ...]) -> np.ndarray:
    """Collision-geometry points (n, 3) of the bodies ``names`` in the TCP frame at the ready pose (m)."""
    kin = PandaKinematics()
    kin.update(np.asarray(READY_Q, dtype=float))
    tcp_inv = kin.frame_pose(kin.tcp_id).inverse()
    verts = body_vertices()
    out = []
    for name in names:
        M = tcp_inv * kin.frame_pose(kin.frame_id(name))
        sign = FINGER_SIGN.get(name, 0.0)
        for shift in ((0.0, MAX_OPENING / 2) if sign else (0.0,)):
            out.append((verts[name] + np.array([0.0, sign * shift, 0.0])) @ M.rotation.T + M.translation)
    return np.vstack(out)


@cache
def hand_points() -> np.ndarray:
    """Points (n, 3) of :data:`HAND_BODIES` in the TCP frame (m), fingers closed and open."""
    return _in_tcp_frame(HAND_BODIES)


@cache
def wrist_cylinder() -> np.ndarray:
    """Points of :data:`WRIST_BODY` as ``(r, z)`` (n, 2) about the TCP's z axis (m)."""
    p = _in_tcp_frame((WRIST_BODY,))
    return np.column_stack([np.hypot(p[:, 0], p[:, 1]), p[:, 2]])


def hand_drop(R: np.ndarray) -> float:
    """Depth (m) of the lowest point of the hand and wrist below the TCP when the TCP has rotation ``R`` (base frame)."""
    row = np.asarray(R, dtype=float)[2]
    hand = float(-(hand_points() @ row).min())
    rz = wrist_cylinder()
    wrist = float((rz[:, 0] * np.hypot(row[0], row[1]) - rz[:, 1] * row[2]).max())
    return max(hand, wrist)
