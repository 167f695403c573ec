"""Lost object: the held object is no longer between the fingers.

While a segment carries an object (a lift, a carry, a place, a pour) two
readings must agree with holding it:

- the finger distance ``w`` (m) measured every tick stays at the width the
  fingers settled at when they closed on it, ``w_g``: fingers squeezing
  with 70 N close further only when nothing is left between them, so
  ``w < w_g - width_margin`` is a lost object;
- the perceived object stays with the hand: at the grasp its centre sat
  ``r_g = |p_obj - p_tcp|`` (m) from the TCP, a rigid grip keeps that distance
  through any turn or tilt, so ``|p_obj - p_tcp| > r_g + offset_margin`` in a
  newer scene is a lost object (it slid out, or fell and perception saw it).

Either raises FLT524, with the object and where perception last saw it
(base frame, m) in the fault's values and detail.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from famhri_rt.safety.faults import FLT524_LOST_OBJECT, Fault

#: How much further (m) the fingers may close than at the grasp before the object counts as gone.
WIDTH_MARGIN: float = 0.005
#: How much further (m) the perceived object may sit from the TCP than at the grasp.
OFFSET_MARGIN: float = 0.03

Point = tuple[float, float, float]


@dataclass
class LostObjectMonitor:
    """Watches one held object: ``object_id``, grasp width ``grasp_width`` (m), grasp offset ``offset`` (m)."""

    object_id: str
    grasp_width: float
    offset: float
    last_seen: Point
    width_margin: float = WIDTH_MARGIN
    offset_margin: float = OFFSET_MARGIN

    def check_width(self, tick: int, width: float) -> Fault | None:
        """FLT524 when the measured finger distance ``width`` (m) fell below ``grasp_width - width_margin``."""
        if width >= self.grasp_width - self.width_margin:
            return None
        return self._fault(tick, "the fingers closed", {"width_m": width, "grasp_width_m": self.grasp_width})

    def check_perceived(self, tick: int, position: Point | None, tcp: Point) -> Fault | None:
        """FLT524 when the perceived centre ``position`` (m) left the hand at ``tcp`` (m); ``None`` = not seen."""
        if position is None:
            return None
        self.last_seen = position
        r = math.dist(position, tcp)
        if r <= self.offset + self.offset_margin:
            return None
        return self._fault(tick, "perception saw it leave the hand", {"offset_m": r, "grasp_offset_m": self.offset})

    def _fault(self, tick: int, how: str, values: dict[str, float]) -> Fault:
        x, y, z = self.last_seen
        values.update(last_seen_x=x, last_seen_y=y, last_seen_z=z)
        return Fault(FLT524_LOST_OBJECT, tick, values,
                     f"{self.object_id} is no longer between the fingers ({how}); last seen at ({x:.3f}, {y:.3f}, {z:.3f}) m")
