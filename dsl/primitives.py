"""The primitives of a plan, typed (SPEC.md section 8, ARCHITECTURE.md's table).

A plan step is one of these models, discriminated by ``action``. Units are in
the field names or here: ``move.offset`` in metres along the robot base axes
(``up`` = +z, ``forward`` = +x, ``right`` = -y); ``rotate.degrees`` relative,
+ = counter-clockwise seen from above, at most 180 in size.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator
from pydantic_core import PydanticCustomError

from .targets import Target

#: Largest accepted ``move`` offset magnitude (m): more than any Panda can travel.
MAX_OFFSET_M = 2.0

#: A number as JSON writes it (int or float); ``true`` and ``"90"`` are not numbers.
Number = Annotated[float, Field(strict=True)]


class _Step(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def _finite(value: float, what: str) -> float:
    if not math.isfinite(value):
        raise PydanticCustomError("fam307", "{what} must be a finite number, got {value}", {"what": what, "value": str(value)})
    return value


class OpenGripper(_Step):
    """Open the fingers; right after a put, release and retreat to clearance."""

    action: Literal["open_gripper"] = "open_gripper"


class CloseGripper(_Step):
    """Close the fingers; right after a pick, grasp and lift to clearance."""

    action: Literal["close_gripper"] = "close_gripper"


class Pick(_Step):
    """Travel at clearance above an object and descend to its grasp pose."""

    action: Literal["pick"] = "pick"
    target: Target


class Put(_Step):
    """Carry the held object above the target and lower it onto its support."""

    action: Literal["put"] = "put"
    target: Target


class Pour(_Step):
    """Carry the held pourable object beside the target, tilt, hold, tilt back."""

    action: Literal["pour"] = "pour"
    target: Target


class Swap(_Step):
    """Exchange the places of objects ``a`` and ``b`` (via a free table spot)."""

    action: Literal["swap"] = "swap"
    a: Target
    b: Target


class MoveTo(_Step):
    """Hover the end effector above the target at clearance ("show me")."""

    action: Literal["move_to"] = "move_to"
    target: Target


class Offset(BaseModel):
    """A Cartesian displacement (m): ``up`` = +z, ``forward`` = +x, ``right`` = -y of the base."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    up: Number = 0.0
    right: Number = 0.0
    forward: Number = 0.0

    @field_validator("up", "right", "forward", mode="after")
    @classmethod
    def _finite_component(cls, v: float, info) -> float:  # type: ignore[no-untyped-def]
        return _finite(v, f"offset.{info.field_name}")

    @model_validator(mode="after")
    def _not_absurd(self) -> Offset:
        norm = math.hypot(self.up, self.right, self.forward)  # no overflow for huge components
        if norm > MAX_OFFSET_M:
            raise PydanticCustomError(
                "fam306", "offset of {norm} m is beyond any reach (at most {limit} m)", {"norm": f"{norm:.3g}", "limit": MAX_OFFSET_M}
            )
        return self

    def base_vector(self) -> tuple[float, float, float]:
        """The offset in base-frame coordinates ``(dx, dy, dz)`` (m)."""
        return (self.forward, -self.right, self.up)


class Move(_Step):
    """Straight line by ``offset`` from where the TCP is."""

    action: Literal["move"] = "move"
    offset: Offset


class Rotate(_Step):
    """Turn about the vertical approach axis by ``degrees`` (relative, + = CCW from above)."""

    action: Literal["rotate"] = "rotate"
    degrees: Number

    @field_validator("degrees", mode="after")
    @classmethod
    def _in_range(cls, v: float) -> float:
        _finite(v, "degrees")
        if abs(v) > 180.0:
            raise PydanticCustomError("fam305", "rotation of {deg} degrees is beyond 180 in size", {"deg": f"{v:g}"})
        return v


Step = Annotated[
    Union[OpenGripper, CloseGripper, Pick, Put, Pour, Swap, MoveTo, Move, Rotate],
    Field(discriminator="action"),
]

#: Canonical action name -> step model.
STEP_MODELS: dict[str, type[_Step]] = {
    m.model_fields["action"].default: m for m in (OpenGripper, CloseGripper, Pick, Put, Pour, Swap, MoveTo, Move, Rotate)
}

#: Argument fields of each action (what a step needs besides ``action``).
ARGUMENTS: dict[str, tuple[str, ...]] = {
    name: tuple(f for f in model.model_fields if f != "action") for name, model in STEP_MODELS.items()
}


class Plan(BaseModel):
    """A plan: the ordered steps the robot will run."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    steps: list[Step] = Field(default_factory=list)
