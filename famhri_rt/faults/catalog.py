"""The fault types of the campaign: where each applies and how it is injected.

A :class:`FaultType` names its injection (:mod:`.injectors`), the moments
(:mod:`.moments`) at which it makes sense, an optional readiness test (an
obstacle is only dropped ahead of a moving reference) and whether the tick
within the moment is drawn at random (the external stop). The moment's tick:
``OFFSET_TICKS[moment]`` control periods after the moment began (a random
one in ``1 .. 2 * OFFSET_TICKS[moment]`` when ``random_tick``), so the fault
lands inside the moment, not on its first tick.

Where a fault applies:

- only while the arm moves: the obstacle (approach, carry: horizontal or
  vertical travel it can be put ahead of), the perception dropout (the scene
  only matters to moves and step compilation);
- only while holding: the slipping pads (carry, pour);
- once per plan: the jammed gripper (grasp), the moved and the unreachable
  target (approach, before the grasp), the sensor noise (from the start, at
  rest, for the whole run);
- everywhere else: every moment.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from . import injectors as inj
from .context import FaultContext
from .moments import MOMENTS

#: Ticks into a moment at which its faults fire.
OFFSET_TICKS: dict[str, int] = {"rest": 50, "approach": 300, "grasp": 50, "carry": 300, "place": 300, "pour": 300}

_MOVING = ("approach", "carry", "place", "pour")


@dataclass(frozen=True)
class FaultType:
    """One row of the campaign: name, moments, injection, readiness test, random tick."""

    name: str
    moments: tuple[str, ...]
    inject: Callable[[FaultContext], None]
    ready: Callable[[FaultContext], bool] | None = None
    random_tick: bool = False


_TYPES: tuple[FaultType, ...] = (
    FaultType("obstacle", ("approach", "carry"), inj.obstacle, inj.moving),
    FaultType("push_light", MOMENTS, inj.push_light),
    FaultType("push_hard", MOMENTS, inj.push_hard),
    FaultType("slip", ("carry", "pour"), inj.slip),
    FaultType("weak_joint", ("rest", *_MOVING), inj.weak_joint),
    FaultType("jammed_gripper", ("grasp",), inj.jammed_gripper),
    FaultType("moved_target", ("approach",), inj.moved_target),
    FaultType("target_out_of_reach", ("approach",), inj.target_out_of_reach),
    FaultType("sensor_bias", MOMENTS, inj.sensor_bias),
    FaultType("sensor_noise", ("rest",), inj.sensor_noise),
    FaultType("sensor_frozen", MOMENTS, inj.sensor_frozen),
    FaultType("single_overrun", MOMENTS, inj.single_overrun),
    FaultType("consecutive_misses", MOMENTS, inj.consecutive_misses),
    FaultType("hard_overrun", MOMENTS, inj.hard_overrun),
    FaultType("qp_failure", MOMENTS, inj.qp_failure),
    FaultType("non_finite", MOMENTS, inj.non_finite),
    FaultType("perception_dropout", _MOVING, inj.perception_dropout),
    FaultType("request_stop", MOMENTS, inj.request_stop, random_tick=True),
)

#: name -> fault type, in the order of the issue's table.
FAULT_TYPES: dict[str, FaultType] = {t.name: t for t in _TYPES}
