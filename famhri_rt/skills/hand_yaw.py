"""Which way the hand points when it goes down among objects.

The Panda's hand is long across the fingers' closing direction (the TCP's y
axis, about ``HAND_HALF_SPAN`` m to each side) and narrow along x. Going down
next to a neighbour, the hand's long side can touch it even when the fingers
are clear. For an object whose grasp does not fix the yaw (a cylinder, a
square box: any yaw modulo 90 or 180 degrees grips it), the yaw is chosen from
candidates every 15 degrees within +-90 degrees of the current one to
maximise the clearance

    c(psi) = min_i ( dist(o_i, segment xy +- HAND_HALF_SPAN e_y(psi)) - r_i )

between the hand's long axis and every other object ``i`` (centre ``o_i``,
footprint radius ``r_i``) that reaches the hand's height; a small penalty on
the turn keeps the current yaw when nothing is close.
"""

from __future__ import annotations

import numpy as np

from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.state import PlanState

#: Half the hand's length across the fingers (m), and the turn penalty (m of clearance per rad).
HAND_HALF_SPAN = 0.105
TURN_PENALTY = 0.01


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    d = b - a
    t = float(np.clip((p - a) @ d / (d @ d), 0.0, 1.0))
    return float(np.hypot(*(p - a - t * d)))


def clear_yaw(state: PlanState, scene: Scene, xy: tuple[float, float], current: float, hand_bottom_z: float,
              exclude: frozenset[str], step_deg: float = 15.0) -> float:
    """The yaw (rad) near ``current`` that keeps the hand's long axis farthest from the objects around ``xy``."""
    c = np.asarray(xy, dtype=float)
    others = []
    for oid, pose in state.objects.items():
        o = scene.object(oid)
        if o is None or oid in exclude or pose.support == "gripper":
            continue
        if pose.center[2] + o.size[2] / 2.0 < hand_bottom_z - 0.05:
            continue  # far below the hand: cannot touch it
        others.append((np.asarray(pose.center[:2]), 0.5 * max(o.size[0], o.size[1])))
    if not others:
        return current
    best, best_score = current, -np.inf
    for off in np.deg2rad(np.arange(-90.0, 90.0 + 1e-9, step_deg)):
        psi = current + off
        e = np.array([-np.sin(psi), np.cos(psi)])  # the TCP's y axis for a down-pointing hand with yaw psi
        a, b = c - HAND_HALF_SPAN * e, c + HAND_HALF_SPAN * e
        score = min(_segment_distance(p, a, b) - r for p, r in others) - TURN_PENALTY * abs(off)
        if score > best_score:
            best, best_score = psi, score
    return float(best)
