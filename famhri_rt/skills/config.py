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
    ``place_gap`` above its support. Pouring (see ``compile._pour``): tilt
    ``pour_tilt`` (rad), quickly to ``pour_start`` and then at
    ``pour_turn_speed`` (rad/s); the TCP at least ``pour_lift`` above the
    target's top and the tilted hand ``pour_table_clearance`` above the table;
    the stream aimed with a throw of ``pour_throw`` beyond the rim (measured
    in the simulation at the default tilt: the spheres land 5-6 cm beyond the
    lip); held ``pour_hold`` s.
    """

    margin: float = 0.05
    finger_below_tcp: float = 0.01
    descend_speed: float = 0.08
    place_gap: float = 0.004
    open_width: float = 0.08
    grasp_force: float = 60.0
    pour_tilt: float = float(np.deg2rad(105.0))
    pour_start: float = float(np.deg2rad(60.0))
    pour_turn_speed: float = 0.25
    pour_throw: float = 0.05
    pour_lift: float = 0.09
    pour_table_clearance: float = 0.02
    pour_hold: float = 1.5
    grasp_below_top: float = 0.02
    slot_radius: float = 0.045
    free_spot_gap: float = 0.03

    @property
    def geometry(self) -> Geometry:
        """The verifier's height conventions for these settings."""
        return Geometry(margin=self.margin, finger_below_tcp=self.finger_below_tcp, grasp_below_top=self.grasp_below_top)
