"""Hand yaw: the turn to an equivalent yaw (modulo pi) that keeps joint 7 away from the ends of its range."""

from __future__ import annotations

import numpy as np
import pytest

from famhri_rt.kinematics.ik import PandaIK
from famhri_rt.robot import READY_Q
from famhri_rt.skills.hand_yaw import WRIST_SLACK, wrist_turn
from famhri_rt.skills.segment import down_with_yaw

PLACES = [(0.5, 0.0), (0.4, -0.4), (0.3, 0.5), (0.6, 0.2), (0.35, -0.1)]


def _offset(yaw: float, xy: tuple[float, float]) -> float:
    return float((yaw - np.arctan2(xy[1], xy[0]) + np.pi) % (2 * np.pi) - np.pi)


@pytest.mark.parametrize("yaw", np.linspace(-4.0, 4.0, 17))
@pytest.mark.parametrize("current", np.linspace(-3.0, 3.0, 9))
@pytest.mark.parametrize("start,goal", [(PLACES[0], PLACES[1]), (PLACES[1], PLACES[2]), (PLACES[3], PLACES[4])])
def test_turn_reaches_the_same_grasp_and_keeps_the_wrist_offset_bounded(yaw: float, current: float, start, goal) -> None:
    o0 = _offset(current, start)
    d = wrist_turn(yaw, goal, current, start)
    k = (current + d - yaw) / np.pi
    assert k == pytest.approx(round(k), abs=1e-9)  # yaw + k pi: the same two-finger grasp
    a0, a1 = np.arctan2(start[1], start[0]), np.arctan2(goal[1], goal[0])
    assert abs(o0 + d - (a1 - a0)) <= np.pi / 2 + WRIST_SLACK + 1e-9
    for other in (d - np.pi, d + np.pi):  # a shorter turn to the same grasp would wind the wrist too far
        if abs(other) < abs(d) - 1e-9:
            assert abs(o0 + other - (a1 - a0)) > np.pi / 2 + WRIST_SLACK


def test_no_turn_when_the_current_yaw_is_comfortable() -> None:
    assert wrist_turn(0.1, (0.5, 0.05), 0.1, (0.5, 0.0)) == pytest.approx(0.0)


def test_turned_yaw_keeps_joint_7_inside_its_range() -> None:
    ik = PandaIK()
    for xy in PLACES:
        for yaw in np.deg2rad([-170.0, -100.0, -30.0, 60.0, 135.0, 179.0]):
            d = wrist_turn(yaw, xy, 0.0, (0.5, 0.0))  # from the ready pose's yaw
            r = ik.solve(np.array([xy[0], xy[1], 0.2]), down_with_yaw(d), [READY_Q])
            assert r.success
            assert abs(r.q[6] - READY_Q[6]) < np.pi / 2 + WRIST_SLACK + 0.35
