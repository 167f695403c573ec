"""Stale scene: perception has stopped delivering while the plan relies on it.

A perception channel delivers a new scene by handing the executor a new
:class:`~famhri_rt.dsl.scene.Scene` object; handing back the same object
means nothing new arrived. The executor polls every ``scene_period`` ticks
and tells this monitor whether the poll brought a new scene. The plan
depends on the scene while an arm motion runs (the collision dampers and
monitors use its obstacles, a carry its held object) and when a step is
compiled (the targets' positions); then a scene older than ``max_age`` (s)
is FLT525. Gripper events and waits do not depend on it.

``max_age`` = 0.3 s: the simulation delivers a scene at every poll (20 Hz),
a camera pipeline at 10-30 Hz; 0.3 s is several missed frames, and the arm
at its 0.25 m/s transit speed covers 7.5 cm in that time, about the
collision dampers' 10 cm influence distance.
"""

from __future__ import annotations

from dataclasses import dataclass

from famhri_rt.safety.faults import FLT525_STALE_SCENE, Fault

#: Largest age (s) of the newest scene while the plan depends on it.
SCENE_MAX_AGE: float = 0.3


@dataclass
class SceneFreshness:
    """Age of the newest scene in ticks of ``dt`` (s); FLT525 beyond ``max_age`` (s)."""

    dt: float = 0.001
    max_age: float = SCENE_MAX_AGE
    last_new: int = 0

    def delivered(self, tick: int) -> None:
        """A new scene arrived at ``tick``."""
        self.last_new = tick

    def age(self, tick: int) -> float:
        """Seconds since the last new scene."""
        return (tick - self.last_new) * self.dt

    def check(self, tick: int, depends: bool) -> Fault | None:
        """FLT525 when the plan ``depends`` on the scene and it is older than ``max_age``."""
        age = self.age(tick)
        if not depends or age <= self.max_age:
            return None
        return Fault(FLT525_STALE_SCENE, tick, {"age_s": age, "max_age_s": self.max_age},
                     f"no new scene for {age:.3f} s (bound {self.max_age:.3f} s)")
