"""The pour's geometry: how far the tilted hand reaches down, and where the stream lands."""

from __future__ import annotations

import numpy as np
import pytest

from famhri_rt.collision.proxies import FINGER_SIGN, body_vertices
from famhri_rt.kinematics.panda import PandaKinematics
from famhri_rt.safety.limits import PANDA
from famhri_rt.skills.hand_profile import HAND_BODIES, WRIST_BODY, hand_drop
from famhri_rt.skills.pour_aim import landing_offset
from famhri_rt.skills.segment import down_with_yaw, rot_axis

KIN = PandaKinematics()
VERTS = body_vertices()


def _lowest_below_tcp(q: np.ndarray, opening: float) -> float:
    """Depth (m) below the TCP of the lowest mesh point of the hand, fingers, link 7 and link 6 at ``q``."""
    KIN.update(q)
    tcp_z = KIN.frame_pose(KIN.tcp_id).translation[2]
    low = np.inf
    for name in (*HAND_BODIES, WRIST_BODY):
        M = KIN.frame_pose(KIN.frame_id(name))
        pts = VERTS[name] + np.array([0.0, FINGER_SIGN.get(name, 0.0) * opening / 2, 0.0])
        low = min(low, float((pts @ M.rotation.T + M.translation)[:, 2].min()))
    return tcp_z - low


def test_upright_hand_reaches_only_the_fingertips_below_the_tcp() -> None:
    for yaw in np.linspace(-np.pi, np.pi, 7):
        assert hand_drop(down_with_yaw(yaw)) == pytest.approx(0.0095, abs=0.002)


def test_drop_grows_as_the_hand_tilts_past_the_horizontal() -> None:
    R = down_with_yaw(0.3)
    drops = [hand_drop(rot_axis(np.array([0.6, 0.8, 0.0]), np.deg2rad(a)) @ R) for a in (60, 90, 105, 120, 135)]
    assert all(b > a for a, b in zip(drops, drops[1:]))


def test_drop_bounds_the_real_meshes_at_any_configuration() -> None:
    rng = np.random.default_rng(7)
    for _ in range(200):
        q = rng.uniform(PANDA.q_min, PANDA.q_max)
        KIN.update(q)
        R = KIN.frame_pose(KIN.tcp_id).rotation.copy()
        for opening in (0.0, 0.04, 0.08):
            assert _lowest_below_tcp(q, opening) <= hand_drop(R) + 1e-9


def test_stream_leaves_over_the_lowest_rim_point_and_flies_on_the_way_the_mouth_tips() -> None:
    for tilt in (75.0, 105.0, 135.0):
        R = rot_axis(np.array([0.8, -0.6, 0.0]), np.deg2rad(tilt)) @ down_with_yaw(0.7)
        u = -R[:, 2]
        e1 = np.cross(u, [0.0, 0.0, 1.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(u, e1)
        phi = np.linspace(0.0, 2 * np.pi, 20001)
        rim = 0.02 * u + 0.03 * (np.outer(np.cos(phi), e1) + np.outer(np.sin(phi), e2))
        lowest = rim[np.argmin(rim[:, 2])]
        assert landing_offset(R, 0.02, 0.03, 0.0) == pytest.approx(lowest[:2], abs=1e-6)
        h = u[:2] / np.linalg.norm(u[:2])
        assert landing_offset(R, 0.02, 0.03, 0.05) - landing_offset(R, 0.02, 0.03, 0.0) == pytest.approx(0.05 * h)
    upright = down_with_yaw(0.4)
    assert landing_offset(upright, 0.02, 0.03, 0.05) == pytest.approx(np.zeros(2), abs=1e-12)
