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

A two-finger grasp looks the same turned by 180 degrees, so a yaw is only
chosen modulo pi, and the representative decides how joint 7 winds up. For a
down-pointing hand at azimuth ``a = atan2(y, x)`` with yaw ``psi``, joint 7
sits about ``q7_ready - o`` with the wrist offset ``o = psi - a`` (0 in the
ready pose: the hand faces the base the way it does there). A move from
``(psi_0, a_0)`` that turns the hand by ``delta`` (the actual, unwrapped turn)
ends at ``o_1 = o_0 + delta - (a_1 - a_0)``. :func:`wrist_turn` picks, among
the turns to the representatives ``psi + k pi``, the shortest whose ``o_1`` stays
within ``pi/2 + WRIST_SLACK`` (joint 7 within about 110 degrees of its ready
angle, clear of the ends of its +-166 degree range); one always does. The
turn can exceed 180 degrees (the hand unwinds the long way round); the caller
then splits it so each segment's shortest rotation is the intended one.
"""

from __future__ import annotations

import numpy as np

from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.state import PlanState

#: Half the hand's length across the fingers (m), and the turn penalty (m of clearance per rad).
HAND_HALF_SPAN = 0.105
TURN_PENALTY = 0.01
#: How far (rad) past +-90 degrees from the azimuth a yaw may stay before it is flipped by pi.
WRIST_SLACK = float(np.deg2rad(20.0))


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    d = b - a
    t = float(np.clip((p - a) @ d / (d @ d), 0.0, 1.0))
    return float(np.hypot(*(p - a - t * d)))


def _wrap(x: float) -> float:
    return float((x + np.pi) % (2 * np.pi) - np.pi)


def wrist_turn(yaw: float, xy: tuple[float, float], current: float, xy_now: tuple[float, float]) -> float:
    """The turn (rad, unwrapped, may exceed pi) from yaw ``current`` at ``xy_now`` to a yaw ``yaw + k pi`` at
    ``xy`` that keeps the wrist offset within ``pi/2 + WRIST_SLACK``: the shortest such turn."""
    a0, a1 = float(np.arctan2(xy_now[1], xy_now[0])), float(np.arctan2(xy[1], xy[0]))
    o0 = _wrap(current - a0)
    d0 = _wrap(yaw - current)
    turns = [d0 + k * np.pi for k in range(-3, 4)]
    ok = [d for d in turns if abs(o0 + d - (a1 - a0)) <= np.pi / 2 + WRIST_SLACK]  # never empty: the window is wider than pi
    return float(min(ok, key=abs))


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
