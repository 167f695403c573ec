"""The diagnostic codes of the plan language: one stable table.

Every code has a fixed severity and a one-line title; ``docs/codes.md`` lists
the same table (a test keeps the two in agreement). Families:

- ``FAM0xx``: reading the document (syntax, shapes, field values);
- ``FAM1xx``: arguments (objects that exist and can take the action);
- ``FAM2xx``: the gripper-state automaton of the primitive table;
- ``FAM3xx``: geometry (workspace, clearance, ``move`` rules);
- ``FAM4xx``: kinematics (plug-in pass of the executor, added later).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class Severity(str, Enum):
    """How bad a finding is: an ``error`` refuses the plan, a ``warning`` does not."""

    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@dataclass(frozen=True)
class CodeInfo:
    """One row of the code table."""

    code: str
    severity: Severity
    title: str


_E, _W = Severity.ERROR, Severity.WARNING

_TABLE: tuple[CodeInfo, ...] = (
    CodeInfo("FAM001", _E, "the plan is not valid JSON"),
    CodeInfo("FAM002", _E, "no JSON payload found in the text"),
    CodeInfo("FAM003", _E, "more than one JSON payload in the text"),
    CodeInfo("FAM004", _E, "the document is not a plan (expected {\"steps\": [...]}, {\"plan\": [...]} or a list)"),
    CodeInfo("FAM005", _E, "a step is not an object with one action"),
    CodeInfo("FAM006", _E, "unknown action"),
    CodeInfo("FAM007", _E, "a required argument is missing"),
    CodeInfo("FAM008", _E, "an argument has the wrong type or shape"),
    CodeInfo("FAM009", _W, "unknown field, ignored"),
    CodeInfo("FAM010", _W, "the plan is empty"),
    CodeInfo("FAM101", _E, "unknown object id"),
    CodeInfo("FAM102", _E, "the pixel hits no object where an object is required"),
    CodeInfo("FAM103", _E, "the pixel hits no object and the scene has no camera to make it a table position"),
    CodeInfo("FAM104", _E, "the target is the held object itself"),
    CodeInfo("FAM105", _E, "the object is not graspable"),
    CodeInfo("FAM106", _E, "pour from an object that is not pourable"),
    CodeInfo("FAM107", _E, "pour onto something that is neither a receptacle nor resting on one"),
    CodeInfo("FAM108", _E, "swap of an object with itself"),
    CodeInfo("FAM109", _E, "the action needs an object, not a table position"),
    CodeInfo("FAM110", _E, "the pixel lies outside the robot camera image"),
    CodeInfo("FAM111", _W, "put onto an object that is not a receptacle"),
    CodeInfo("FAM112", _E, "the table position is occupied by another object"),
    CodeInfo("FAM201", _E, "pick without an open gripper (open it first)"),
    CodeInfo("FAM202", _E, "second pick before the first object is put down"),
    CodeInfo("FAM203", _E, "pick while holding an object"),
    CodeInfo("FAM204", _E, "put without a held object"),
    CodeInfo("FAM205", _E, "pour without a held object"),
    CodeInfo("FAM206", _E, "swap needs an open, empty gripper"),
    CodeInfo("FAM207", _E, "opening the gripper while holding an object in mid-air"),
    CodeInfo("FAM208", _W, "the plan ends holding an object"),
    CodeInfo("FAM209", _W, "a put is never followed by open_gripper"),
    CodeInfo("FAM210", _W, "redundant gripper command"),
    CodeInfo("FAM211", _W, "a pick is not followed by close_gripper"),
    CodeInfo("FAM301", _E, "target outside the workspace"),
    CodeInfo("FAM302", _E, "the move ends in or below the table"),
    CodeInfo("FAM303", _E, "the move ends outside the workspace"),
    CodeInfo("FAM304", _E, "horizontal move below clearance"),
    CodeInfo("FAM305", _E, "rotation beyond 180 degrees"),
    CodeInfo("FAM306", _E, "absurd move offset"),
    CodeInfo("FAM307", _E, "a number is not finite"),
    CodeInfo("FAM308", _E, "clearance height above the workspace"),
)

CODES: dict[str, CodeInfo] = {c.code: c for c in _TABLE}


def register(info: CodeInfo) -> CodeInfo:
    """Add a code of a plug-in check (e.g. the kinematic pass) to the table.

    Re-registering an identical row is a no-op; a clash raises ``ValueError``.
    """
    old = CODES.get(info.code)
    if old is not None and old != info:
        raise ValueError(f"code {info.code} is already registered as {old}")
    CODES[info.code] = info
    return info


def severity_of(code: str) -> Severity:
    """The fixed severity of ``code``."""
    return CODES[code].severity
