"""Fixtures of the alignment tests: a synthetic textured image, and one simulator render pair at 90 degrees.

Rendering runs offscreen through Mesa's EGL, so ``MUJOCO_GL`` is set before
anything imports MuJoCo.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from dataclasses import dataclass  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402


def textured_image(height: int = 480, width: int = 640, seed: int = 3) -> np.ndarray:
    """A gray image ``(H, W)`` uint8 of random blobs on a grain: texture everywhere, nothing repeated."""
    rng = np.random.default_rng(seed)
    img = np.full((height, width), 140, np.uint8)
    for _ in range(height * width // 150):
        centre = (int(rng.integers(0, width)), int(rng.integers(0, height)))
        axes = (int(rng.integers(2, 9)), int(rng.integers(1, 9)))
        cv2.ellipse(img, centre, axes, float(rng.uniform(0, 180)), 0, 360, int(rng.integers(30, 240)), -1,
                    cv2.LINE_AA)
    noise = rng.normal(0.0, 6.0, img.shape)
    return np.clip(img + noise, 0, 255).astype(np.uint8)


@pytest.fixture(scope="module")
def texture() -> np.ndarray:
    """A 480 x 640 random-blob gray image."""
    return textured_image()


@dataclass(frozen=True)
class SimPair:
    """Glasses and robot renders of S2 seed 0 with the glasses at 90 deg, and the ground-truth detections."""

    human_rgb: np.ndarray
    robot_rgb: np.ndarray
    human: dict  # id -> Detection
    robot: dict  # id -> Detection


@pytest.fixture(scope="module")
def sim_pair_90() -> SimPair:
    """One render pair (about 2-4 s): robot camera, and the glasses 0.7 m out, 0.5 m up, 45 deg down, yaw 90 deg."""
    from famhri_rt.sim.cameras import HeadPose
    from famhri_rt.sim.perception import detect
    from famhri_rt.sim.render import Renderer, place_glasses
    from famhri_rt.sim.world import build_world

    world = build_world("S2", 0)
    with Renderer(world) as r:
        robot_rgb = r.rgb("robot")
        robot = {d.id: d for d in detect(world, r.segmentation("robot"))}
        place_glasses(world, HeadPose(distance=0.7, height=0.5, pitch_deg=45.0, yaw_deg=90.0))
        human_rgb = r.rgb("glasses")
        human = {d.id: d for d in detect(world, r.segmentation("glasses"))}
    return SimPair(human_rgb, robot_rgb, human, robot)
