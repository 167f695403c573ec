"""The expected outcome of every fault type: the table of issue 12, as data.

Two kinds of outcome:

- ``stop``: the run ends in a safe stop whose first fault is one of ``codes``;
  if ``within_ticks`` is set, that fault is raised at most that many ticks
  after the injection. Every stop must also be at rest within the brake
  bound (``BRAKE_TIME_BOUND`` of :mod:`famhri_rt.motion.brake`), break no commanded limit on the way, and touch
  nothing unplanned (:mod:`.judge`).
- ``complete``: the plan completes without a fault and every intended effect
  holds (the run recovered, or the fault was no fault); with ``retarget`` the
  executor must also have re-compiled a step for the moved target.

The codes are those of :mod:`famhri_rt.safety.faults`: FLT522 tracking error,
FLT523 stale sensor (K = ``ExecutorConfig.stale_ticks`` ticks), FLT524 lost
object, FLT525 stale scene, FLT521 external stop. Where the physics proves a
row wrong, the row changes here with the reason in ``note``; a detection is
never loosened to fit. A row may hold ``variants``: the row for the cases
whose injection detail has a given value (the 100 N push on ``panda_link4``,
the pads at friction 0.002), found by :meth:`Expectation.for_injection`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from famhri_rt.executor.config import ExecutorConfig

Outcome = Literal["stop", "complete"]

_K = int(getattr(ExecutorConfig(), "stale_ticks", 5))


@dataclass(frozen=True)
class Expectation:
    """One row: the fault as the issue words it, the expected outcome, and how it is checked."""

    fault: str
    row: str
    expected: str
    outcome: Outcome
    codes: tuple[str, ...] = ()
    within_ticks: int | None = None
    retarget: bool = False
    note: str = ""
    variants: tuple[tuple[str, object, Expectation], ...] = ()

    def for_injection(self, injection: dict[str, object]) -> Expectation:
        """The row that applies to a case injected with ``injection`` (the record's detail): the first
        ``(key, value, row)`` of ``variants`` whose key has that value, else this row."""
        for key, value, row in self.variants:
            if injection.get(key) == value:
                return row
        return self


_ROWS: tuple[Expectation, ...] = (
    Expectation("obstacle", "obstacle dropped into the path",
                "FLT520, FLT507 or FLT514; at rest; no contact by the arm beyond the obstacle's own",
                "stop", ("FLT520", "FLT507", "FLT514")),
    Expectation("push_light", "push of 10 N or 40 N for 0.2 s on panda_link7 or panda_link4",
                "recovers; the plan completes and its effects hold", "complete"),
    Expectation("push_hard", "push of 100 N for 0.2 s",
                "on panda_link7, across the arm: tracking-error fault; safe stop. On panda_link4: recovers, completes",
                "stop", ("FLT522",),
                note="physics: 100 N on the elbow's short lever loads the shoulder as 40 N on the hand (5.1 mrad, "
                     "under the 8.5 mrad bound that 40 N on the hand needs), and it recovers like that push; "
                     "along the arm a push on the hand presses on the links, not the joints (docs/faults.md)",
                variants=(("link", "panda_link4", Expectation(
                    "push_hard", "push of 100 N for 0.2 s on panda_link4", "recovers; completes", "complete")),)),
    Expectation("slip", "pad friction dropped to 0.05 during a carry",
                "0.05: completes (the grip holds); 0.002: lost-object fault", "complete",
                note="physics: two pads squeezing with 70 N at friction 0.05 give 7 N against the 0.8 N fruit "
                     "and 1.5 N cup; below 0.006 the weight wins, so the campaign also drops it to 0.002",
                variants=(("friction", 0.002, Expectation(
                    "slip", "pad friction dropped to 0.002 during a carry", "lost-object fault", "stop",
                    ("FLT524",))),)),
    Expectation("weak_joint", "joint 2 or 4 weakened to 10 % torque", "tracking-error fault", "stop", ("FLT522",)),
    Expectation("jammed_gripper", "jammed gripper at the grasp", "FLT516", "stop", ("FLT516",)),
    Expectation("moved_target", "target moved 5 cm before the grasp", "re-targeted, completes", "complete",
                retarget=True),
    Expectation("target_out_of_reach", "target moved out of reach", "FLT519 (the pre-segment check) or FLT517",
                "stop", ("FLT519", "FLT517")),
    Expectation("sensor_bias", "sensor bias of 0.05 rad on one joint", "tracking-error fault", "stop", ("FLT522",)),
    Expectation("sensor_noise", "sensor noise, sigma 1 mrad", "completes (no false alarm)", "complete"),
    Expectation("sensor_frozen", "sensor frozen", f"stale-sensor fault within K = {_K} ticks", "stop", ("FLT523",),
                within_ticks=_K + 1),
    Expectation("single_overrun", "single overrun", "FLT508", "stop", ("FLT508",)),
    Expectation("consecutive_misses", "consecutive misses", "FLT509", "stop", ("FLT509",)),
    Expectation("hard_overrun", "hard overrun", "FLT510", "stop", ("FLT510",)),
    Expectation("qp_failure", "QP failure", "FLT511", "stop", ("FLT511",)),
    Expectation("non_finite", "non-finite command", "FLT512", "stop", ("FLT512",)),
    Expectation("perception_dropout", "perception dropout longer than the bound", "stale-scene fault", "stop",
                ("FLT525",)),
    Expectation("request_stop", "request_stop at a random tick", "at rest within the brake bound", "stop",
                ("FLT521",), within_ticks=2),
)

#: fault type -> its expectation, in the issue's order.
EXPECTATIONS: dict[str, Expectation] = {e.fault: e for e in _ROWS}
