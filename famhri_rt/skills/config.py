"""Settings of the skills (m, m/s, s, N, rad); the clearance margin matches the verifier's."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.dsl.state import Geometry


@dataclass(frozen=True)
class SkillConfig:
    """How primitives become motion.

    Heights follow :class:`famhri_rt.dsl.state.Geometry` (margin above the
    tallest object, fingertips below the TCP, cups grasped ``grasp_below_top``
    below the rim, other objects at their centre); an object is released
    ``place_gap`` above its support. Pouring: TCP ``pour_offset`` before the
    target's centre (towards the base), tilt ``pour_tilt``, the hand reaching
    ``hand_reach`` from the TCP, kept ``pour_lift`` above the target's top.
    """

    margin: float = 0.05
    finger_below_tcp: float = 0.01
    descend_speed: float = 0.08
    place_gap: float = 0.004
    open_width: float = 0.08
    grasp_force: float = 60.0
    pour_tilt: float = float(np.deg2rad(135.0))
    pour_offset: float = 0.0
    pour_lift: float = 0.09
    hand_reach: float = 0.22
    pour_hold: float = 1.5
    grasp_below_top: float = 0.02
    slot_radius: float = 0.045
    free_spot_gap: float = 0.03

    @property
    def geometry(self) -> Geometry:
        """The verifier's height conventions for these settings."""
        return Geometry(margin=self.margin, finger_below_tcp=self.finger_below_tcp, grasp_below_top=self.grasp_below_top)
