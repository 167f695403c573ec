"""Stale sensor: the measured joint state stops changing (its clock, or its joints under commanded motion).

A live encoder reading changes every tick while the joints move: at the
smallest commanded speed this rule looks at, ``motion_speed`` (rad/s), a
joint moves ``motion_speed * dt`` = 1e-5 rad per 1 ms tick, far above the
resolution of the Panda's joint readings, and the simulation's readings
change in every bit. A frozen driver or a dead bus repeats the last reading
exactly. The monitor counts consecutive ticks in which the measured ``q``
(rad) is bit-for-bit the previous one while some commanded joint speed
``|dq_c|`` exceeds ``motion_speed``; at ``K`` ticks (``stale_ticks``) it raises
FLT523. A reading carries its time ``t`` (s): a reading whose ``t`` has not
advanced on ``K`` consecutive ticks is stale whatever is commanded, so a
driver that freezes the whole state is caught even while the arm rests; a
driver that keeps stamping fresh times on frozen joints is caught once
motion is commanded (then within ``K`` ticks).

K = 5 (5 ms at 1 kHz): long enough that a reading merely repeated once or
twice by a jittery bus is not a fault, short enough that the commanded motion
has not yet drifted measurably from the frozen reading (at 0.5 rad/s, 2.5
mrad in 5 ms, below the tracking bound), so a freeze is named as what it
is rather than as a tracking error.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.safety.faults import FLT523_STALE_SENSOR, Fault

#: Consecutive unchanged readings under commanded motion that make a stale sensor.
STALE_TICKS: int = 5
#: Commanded joint speed (rad/s) above which a joint counts as moving.
MOTION_SPEED: float = 0.01


@dataclass
class StaleSensorMonitor:
    """FLT523 after ``stale_ticks`` readings with the same time, or the same ``q`` while ``max |dq_c| > motion_speed``."""

    stale_ticks: int = STALE_TICKS
    motion_speed: float = MOTION_SPEED
    unchanged: int = 0
    same_time: int = 0
    _last: list[float] | None = None
    _last_t: float | None = None

    def check(self, tick: int, q_measured: np.ndarray, dq_commanded: np.ndarray,
              t_measured: float | None = None) -> Fault | None:
        """The fault of this tick, or ``None`` (a changed reading costs one list comparison)."""
        if t_measured is not None:
            if t_measured == self._last_t:
                self.same_time += 1
                if self.same_time >= self.stale_ticks:
                    return Fault(FLT523_STALE_SENSOR, tick, {"unchanged_ticks": float(self.same_time),
                                                             "stale_ticks": float(self.stale_ticks),
                                                             "reading_time_s": t_measured},
                                 f"the joint reading's time stayed at {t_measured:.3f} s")
            else:
                self._last_t, self.same_time = t_measured, 0
        q = q_measured.tolist()  # 7 floats: exact comparison as Python floats is cheaper than numpy here
        if q != self._last:
            self._last, self.unchanged = q, 0
            return None
        speed = max(map(abs, dq_commanded.tolist()))
        if not speed > self.motion_speed:
            self.unchanged = 0
            return None
        self.unchanged += 1
        if self.unchanged < self.stale_ticks:
            return None
        return Fault(FLT523_STALE_SENSOR, tick, {"unchanged_ticks": float(self.unchanged),
                                                 "stale_ticks": float(self.stale_ticks),
                                                 "commanded_speed": speed},
                     "the joint reading stopped changing while the arm was told to move")
