"""The moments of a plan at which a fault is injected, read from the executor's current segment.

A moment is a phase of a pick-and-place plan, named as the issue names them:

=========  ==========================================================================
moment     segments (``Segment.name``; see :mod:`famhri_rt.skills.compile`)
=========  ==========================================================================
rest       ``open`` with the arm standing still (the plan's first step)
approach   ``approach``, ``descend``, and ``rise``/``turn`` while empty-handed
grasp      ``grasp``, ``close``
carry      ``lift``, ``carry``, ``move``, ``rotate``, and ``rise``/``turn`` while holding
place      ``place``, ``release``, ``retreat``
pour       ``pour-height``, ``tilt``, ``pour-tilt``, ``pour``, ``tilt-back``, ``hover``
=========  ==========================================================================

:data:`PLAN_MOMENTS` lists the moments each appendix command goes through, so
that cases are only made where the fault can be injected. Never raises.
"""

from __future__ import annotations

from famhri_rt.skills.segment import Segment

MOMENTS: tuple[str, ...] = ("rest", "approach", "grasp", "carry", "place", "pour")

_BY_NAME: dict[str, str] = {
    "open": "rest", "approach": "approach", "descend": "approach", "grasp": "grasp", "close": "grasp",
    "lift": "carry", "carry": "carry", "move": "carry", "rotate": "carry",
    "place": "place", "release": "place", "retreat": "place",
    "pour-height": "pour", "tilt": "pour", "pour-tilt": "pour", "pour": "pour", "tilt-back": "pour", "hover": "pour",
}

#: Moments each command of :mod:`famhri_rt.appendix` passes through (in order).
PLAN_MOMENTS: dict[str, tuple[str, ...]] = {
    "pick": ("rest", "approach", "grasp", "carry"),
    "put_on_plate": ("rest", "approach", "grasp", "carry", "place"),
    "put_then_pour": ("rest", "approach", "grasp", "carry", "place", "pour"),
    "put_this_there": ("rest", "approach", "grasp", "carry", "place"),
    "two_on_one_plate": ("rest", "approach", "grasp", "carry", "place"),
    "one_on_each_plate": ("rest", "approach", "grasp", "carry", "place"),
    "lift_and_turn": ("rest", "approach", "grasp", "carry"),
    "swap": ("rest", "approach", "grasp", "carry", "place"),
}


def moment_of(segment: Segment | None) -> str | None:
    """The moment of ``segment`` (``None`` between segments or for a segment of no moment).

    ``open`` is ``rest`` only at the first step (an ``open`` after a put is
    part of the place); ``rise`` and ``turn`` belong to whichever travel they
    start: the approach when empty-handed, the carry when holding.
    """
    if segment is None:
        return None
    if segment.name in ("rise", "turn"):
        return "carry" if segment.holding else "approach"
    if segment.name == "open" and segment.step > 0:
        return "place"
    return _BY_NAME.get(segment.name)
