"""Executor fault codes (family ``FLT5xx``) and the typed fault record.

Every code has a fixed severity and a one-line title, like the DSL's
``FAM`` codes; ``docs/codes.md`` lists the same table. A fault always ends the
motion with a safe stop; ``severity`` says whether the plan may be resumed
after a re-plan (``error``) or the executor must be reset (``critical``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum


class FaultSeverity(str, Enum):
    """``critical``: reset needed; ``error``: the motion is aborted, the executor is fine."""

    CRITICAL = "critical"
    ERROR = "error"


@dataclass(frozen=True)
class FaultInfo:
    """One row of the fault table."""

    code: str
    severity: FaultSeverity
    title: str


_C, _E = FaultSeverity.CRITICAL, FaultSeverity.ERROR

FLT501_JOINT_POSITION = "FLT501"
FLT502_JOINT_VELOCITY = "FLT502"
FLT503_JOINT_ACCELERATION = "FLT503"
FLT504_JOINT_JERK = "FLT504"
FLT505_CARTESIAN_SPEED = "FLT505"
FLT506_WORKSPACE = "FLT506"
FLT507_MIN_DISTANCE = "FLT507"
FLT508_DEADLINE_INJECTED = "FLT508"
FLT509_DEADLINE_CONSECUTIVE = "FLT509"
FLT510_DEADLINE_HARD = "FLT510"
FLT511_QP_FAILED = "FLT511"
FLT512_NON_FINITE = "FLT512"
FLT513_TRAJECTORY_GENERATION = "FLT513"
FLT514_UNPLANNED_CONTACT = "FLT514"
FLT515_SEGMENT_TIMEOUT = "FLT515"
FLT516_GRASP_MISSED = "FLT516"
FLT517_STEP_NOT_EXECUTABLE = "FLT517"
FLT518_SWEPT_COLLISION = "FLT518"
FLT519_SEGMENT_UNREACHABLE = "FLT519"
FLT520_PATH_BLOCKED = "FLT520"
FLT521_EXTERNAL_STOP = "FLT521"
FLT522_TRACKING_ERROR = "FLT522"
FLT523_STALE_SENSOR = "FLT523"
FLT524_LOST_OBJECT = "FLT524"
FLT525_STALE_SCENE = "FLT525"
FLT526_ROBOT_REFLEX = "FLT526"

FAULTS: tuple[FaultInfo, ...] = (
    FaultInfo(FLT501_JOINT_POSITION, _E, "commanded joint position outside the Panda's range"),
    FaultInfo(FLT502_JOINT_VELOCITY, _E, "commanded joint velocity above the Panda's limit"),
    FaultInfo(FLT503_JOINT_ACCELERATION, _E, "commanded joint acceleration above the Panda's limit"),
    FaultInfo(FLT504_JOINT_JERK, _E, "commanded joint jerk above the Panda's limit"),
    FaultInfo(FLT505_CARTESIAN_SPEED, _E, "TCP speed above the Cartesian limit"),
    FaultInfo(FLT506_WORKSPACE, _E, "TCP outside the workspace box"),
    FaultInfo(FLT507_MIN_DISTANCE, _E, "a collision proxy closer than the minimum distance"),
    FaultInfo(FLT508_DEADLINE_INJECTED, _C, "injected tick overrun (simulated time)"),
    FaultInfo(FLT509_DEADLINE_CONSECUTIVE, _C, "too many consecutive missed deadlines (paced)"),
    FaultInfo(FLT510_DEADLINE_HARD, _C, "one tick past the hard time bound (paced)"),
    FaultInfo(FLT511_QP_FAILED, _E, "the diff-IK QP was infeasible or failed"),
    FaultInfo(FLT512_NON_FINITE, _C, "non-finite value in the joint command"),
    FaultInfo(FLT513_TRAJECTORY_GENERATION, _E, "Ruckig failed to generate the reference or the filter"),
    FaultInfo(FLT514_UNPLANNED_CONTACT, _E, "a robot link or the held object touched something it may not"),
    FaultInfo(FLT515_SEGMENT_TIMEOUT, _E, "a motion segment did not finish in its time"),
    FaultInfo(FLT516_GRASP_MISSED, _E, "the grasp missed: the fingers closed on nothing, or not onto the object"),
    FaultInfo(FLT517_STEP_NOT_EXECUTABLE, _E, "a step could not be turned into motion (target gone, no free spot)"),
    FaultInfo(FLT518_SWEPT_COLLISION, _E, "refused before moving: the exact meshes would collide along the segment"),
    FaultInfo(FLT519_SEGMENT_UNREACHABLE, _E, "refused before moving: the segment's end pose has no IK solution within the limits"),
    FaultInfo(FLT520_PATH_BLOCKED, _E, "an obstacle holds the arm back from its reference (collision dampers at the safety distance)"),
    FaultInfo(FLT521_EXTERNAL_STOP, _E, "stop requested from outside the loop (e-stop, cancel, shutdown)"),
    FaultInfo(FLT522_TRACKING_ERROR, _C, "the measured joints differ from the command by more than the tracking bound"),
    FaultInfo(FLT523_STALE_SENSOR, _C, "the measured joint state has not changed for K ticks while motion is commanded"),
    FaultInfo(FLT524_LOST_OBJECT, _E, "the held object is no longer between the fingers"),
    FaultInfo(FLT525_STALE_SCENE, _E, "perception has not delivered a scene for longer than its bound"),
    FaultInfo(FLT526_ROBOT_REFLEX, _C, "the robot aborted the motion (a libfranka reflex or error); recover before the next plan"),
)

_BY_CODE = {f.code: f for f in FAULTS}


def fault_info(code: str) -> FaultInfo:
    """The table row of ``code``; ``KeyError`` for an unknown code."""
    return _BY_CODE[code]


@dataclass(frozen=True)
class Fault:
    """A violation: ``code``, the control ``tick`` it was seen at, and the values.

    ``values`` maps names to numbers (e.g. ``{"joint": 4, "value": 2.3,
    "limit": 2.175}``); units are those of the checked quantity. ``detail`` is
    an optional line of text (the reason of an external stop, the object that
    was lost and where it was last seen).
    """

    code: str
    tick: int
    values: dict[str, float] = field(default_factory=dict)
    detail: str = ""

    @property
    def info(self) -> FaultInfo:
        """Severity and title of the code."""
        return fault_info(self.code)

    def to_json(self) -> dict[str, object]:
        """Plain JSON-ready dict (``code``, ``severity``, ``title``, ``tick``, ``values``, and ``detail`` if any)."""
        i = self.info
        out: dict[str, object] = {"code": self.code, "severity": i.severity.value, "title": i.title, "tick": self.tick,
                                  "values": dict(self.values)}
        if self.detail:
            out["detail"] = self.detail
        return out
