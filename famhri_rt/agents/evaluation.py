"""Scoring one labelled command against what the two agents made of it.

A labelled set is JSONL, one :class:`LabelledCommand` a line::

    {"text": "put the mango on the plate", "words": [{"word", "start", "end"}, ...],
     "style": "rule" | "fuzzy", "scenario": "S1".."S4", "seed": 1,
     "row": "put_on_plate",                                   # optional: the paper row
     "targets": [{"words": [1, 2], "category": "fruit", "kind": "object", "same_as": null, "object": "fruit_1"},
                 {"words": [4, 5], "category": "plate", "kind": "object", "same_as": null, "object": "plate_1"}],
     "effects": [{"kind": "on", "objects": [0, 1]}]}

- ``words``: the spoken words with their times (s), as
  :func:`~.text_words.words_from_text` gives them for typed text;
- ``targets``: one per mention, in order (the conventions of the command agent,
  :mod:`.contracts`); ``words`` is the inclusive span ``[i, j]`` of word indices
  of the mention's phrase, in which the agent's ``index`` must fall; ``object``
  is what the target is in that scenario and seed (an object id or
  ``{"table": [x, y]}`` in m, base frame), ``null`` for a ``same_as`` entry;
- ``effects``: the intended effects (:mod:`famhri_rt.effects`) with target
  indices in place of ids: ``on [a, b]``, ``at [a, p]`` (object of ``a`` at the
  table point of ``p``), ``poured [cup, onto]``, ``swapped [a, b]``, ``held [a]``,
  ``tcp_at [a]``, ``moved [a]`` or ``moved []`` with ``offset`` ``{"up", "right",
  "forward"}`` (m, as the DSL's ``move``), ``turned [a]`` / ``[]`` with ``degrees``.
  A ``same_as`` target stands for its referent's object.

Scores, each ``(ok, reason)`` with ``reason`` empty when ok:

- :func:`score_targets`: as many entries as labelled, and entry by entry: the
  index inside the span, category, kind and ``same_as`` equal;
- :func:`score_effects`: the plan's pixel targets bound in the scene, its
  :func:`~famhri_rt.effects.intended_effects` equal to the labelled ones as
  multisets: ``at`` points within :data:`AT_TOL_M`, ``moved`` offsets within
  :data:`OFFSET_TOL_M` per base-frame component, ``turned`` within
  :data:`DEGREES_TOL`; ``tcp_at`` compares objects only, ``swapped`` is an
  unordered pair, every other kind compares objects exactly.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from famhri_rt.dsl.bind import bind_pixels
from famhri_rt.dsl.primitives import Offset, Plan
from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.targets import TableTarget
from famhri_rt.effects import Effect, EffectKind, intended_effects

from .contracts import TABLE, CommandAnalysis, Kind, Referred, SpokenWord

#: Largest distance (m) between a labelled and a planned ``at`` point.
AT_TOL_M = 0.01
#: Largest difference (m) per base-frame component of a ``moved`` offset.
OFFSET_TOL_M = 0.005
#: Largest difference (degrees) of a ``turned`` angle.
DEGREES_TOL = 1.0

#: How many target indices each labelled effect kind takes (``moved``/``turned``: 0 for an empty gripper, or 1).
ARITY: dict[str, tuple[int, ...]] = {"on": (2,), "at": (2,), "poured": (2,), "swapped": (2,), "held": (1,),
                                     "tcp_at": (1,), "moved": (0, 1), "turned": (0, 1)}

Style = Literal["rule", "fuzzy"]
Scenario = Literal["S1", "S2", "S3", "S4"]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class LabelTarget(_Model):
    """One labelled mention: its word span, category, kind, repeat link, and what it is in the scene."""

    words: tuple[int, int] = Field(description="inclusive span [i, j] of word indices of the mention's phrase")
    category: str = Field(min_length=1)
    kind: Kind
    same_as: int | None = Field(default=None, ge=0)
    object: Referred | None = Field(default=None, description="object id or {'table': [x, y]} (m); null for a repeat")

    @model_validator(mode="after")
    def _consistent(self) -> LabelTarget:
        if self.words[0] < 0 or self.words[0] > self.words[1]:
            raise ValueError(f"words {list(self.words)} must be an inclusive span [i, j] with 0 <= i <= j")
        if self.same_as is None and self.object is None:
            raise ValueError("a target without same_as needs its object")
        if self.same_as is not None and self.object is not None:
            raise ValueError("a same_as target takes its referent's object; give object null")
        if self.object is not None and (self.kind == "position") != isinstance(self.object, TableTarget):
            raise ValueError("a position target's object is {'table': [x, y]}, an object target's an id")
        if (self.kind == "position") != (self.category == TABLE):
            raise ValueError(f"kind 'position' goes with category 'table' (got {self.kind}, {self.category})")
        return self


class LabelEffect(_Model):
    """One intended effect, objects as target indices."""

    kind: EffectKind
    objects: list[int]
    offset: Offset | None = Field(default=None, description="moved: m, up = +z, forward = +x, right = -y")
    degrees: float | None = Field(default=None, description="turned: relative, + = counter-clockwise from above")

    @model_validator(mode="after")
    def _arguments(self) -> LabelEffect:
        if len(self.objects) not in ARITY[self.kind]:
            raise ValueError(f"{self.kind} takes {' or '.join(map(str, ARITY[self.kind]))} target indices, got {len(self.objects)}")
        if (self.kind == "moved") != (self.offset is not None):
            raise ValueError("offset goes with kind 'moved' and only with it")
        if (self.kind == "turned") != (self.degrees is not None):
            raise ValueError("degrees go with kind 'turned' and only with it")
        return self


class LabelledCommand(_Model):
    """One command with its labelled targets and intended effects (see the module docstring)."""

    text: str = Field(min_length=1)
    words: list[SpokenWord]
    style: Style
    scenario: Scenario
    seed: int = Field(ge=0)
    row: str | None = Field(default=None, description="the paper's per-command row this command follows")
    targets: list[LabelTarget]
    effects: list[LabelEffect]

    @model_validator(mode="after")
    def _consistent(self) -> LabelledCommand:
        if self.text.split() != [w.word for w in self.words]:
            raise ValueError("words must be the words of text, in order")
        n = len(self.words)
        for i, t in enumerate(self.targets):
            if t.words[1] >= n:
                raise ValueError(f"targets[{i}].words {list(t.words)} goes past the last word ({n - 1})")
            if t.same_as is not None:
                if t.same_as >= i or self.targets[t.same_as].same_as is not None:
                    raise ValueError(f"targets[{i}].same_as = {t.same_as} must name an earlier entry that is not a repeat")
        for k, e in enumerate(self.effects):
            for j in e.objects:
                if not 0 <= j < len(self.targets):
                    raise ValueError(f"effects[{k}] names target {j}; there are {len(self.targets)}")
            if e.kind == "at" and not isinstance(self.object_of(e.objects[1]), TableTarget):
                raise ValueError(f"effects[{k}]: the second target of 'at' must be a table position")
            if e.kind != "tcp_at" and any(isinstance(self.object_of(j), TableTarget) for j in e.objects[:1]):
                raise ValueError(f"effects[{k}]: the first target of {e.kind!r} must be an object")
        return self

    def root(self, i: int) -> int:
        """The target that target ``i`` repeats (itself when it repeats none)."""
        s = self.targets[i].same_as
        return i if s is None else s

    def object_of(self, i: int) -> Referred:
        """What target ``i`` is in the scene (a repeat: its referent's object)."""
        obj = self.targets[self.root(i)].object
        assert obj is not None
        return obj

    def distinct(self) -> list[int]:
        """Indices of the targets without ``same_as``."""
        return [i for i, t in enumerate(self.targets) if t.same_as is None]


class LabelError(ValueError):
    """A labelled set has a line that is not a valid :class:`LabelledCommand` (``file:line: why``)."""


def load_set(path: str | Path) -> list[LabelledCommand]:
    """The labelled commands of a JSONL file (blank lines skipped); raises :class:`LabelError` at the first bad line."""
    p = Path(path)
    out: list[LabelledCommand] = []
    with p.open(encoding="utf-8") as fh:
        for lineno, line in enumerate(fh, 1):
            if not line.strip():
                continue
            try:
                out.append(LabelledCommand.model_validate(json.loads(line)))
            except json.JSONDecodeError as exc:
                raise LabelError(f"{p}:{lineno}: not JSON: {exc.msg} (column {exc.colno})") from None
            except ValidationError as exc:
                why = "; ".join(f"{'/'.join(map(str, e['loc'])) or '(line)'}: {e['msg']}" for e in exc.errors())
                raise LabelError(f"{p}:{lineno}: {why}") from None
    return out


def referred_of(label: LabelledCommand) -> list[Referred]:
    """The objects of the targets without ``same_as``, in order: the ``referred`` of a :class:`~.contracts.PlanRequest`."""
    return [label.targets[i].object for i in label.distinct()]  # type: ignore[misc]


def score_targets(label: LabelledCommand, analysis: CommandAnalysis | None) -> tuple[bool, str]:
    """Whether ``analysis`` has the labelled targets, entry by entry (see the module docstring)."""
    if analysis is None:
        return False, "no analysis"
    got, want = analysis.targets, label.targets
    if len(got) != len(want):
        return False, f"{len(got)} targets, labelled {len(want)}: got {describe_targets(analysis)}"
    for i, (g, w) in enumerate(zip(got, want)):
        lo, hi = w.words
        if not lo <= g.index <= hi:
            return False, f"targets[{i}] word {g.word!r} at {g.index}, outside the span {lo}-{hi} ({_span(label, i)!r})"
        if g.category != w.category:
            return False, f"targets[{i}] ({g.word!r}) category {g.category!r}, labelled {w.category!r}"
        if g.kind != w.kind:
            return False, f"targets[{i}] ({g.word!r}) kind {g.kind!r}, labelled {w.kind!r}"
        if g.same_as != w.same_as:
            return False, f"targets[{i}] ({g.word!r}) same_as {g.same_as}, labelled {w.same_as}"
    return True, ""


def labelled_effects(label: LabelledCommand) -> list[Effect]:
    """The labelled effects with the scene's ids and points in place of target indices."""
    out = []
    for e in label.effects:
        objs = [label.object_of(j) for j in e.objects]
        ids = tuple(o for o in objs if isinstance(o, str))
        if e.kind == "at":
            table = objs[1]
            assert isinstance(table, TableTarget)
            out.append(Effect("at", (ids[0],), point=tuple(table.table)))
        elif e.kind == "moved":
            assert e.offset is not None
            out.append(Effect("moved", ids, offset=e.offset.base_vector()))
        elif e.kind == "turned":
            out.append(Effect("turned", ids, degrees=e.degrees))
        else:
            out.append(Effect(e.kind, ids))
    return out


def effect_matches(want: Effect, got: Effect) -> bool:
    """Whether a planned effect ``got`` is the labelled ``want`` (tolerances in the module docstring)."""
    if want.kind != got.kind:
        return False
    if want.kind == "swapped":
        return sorted(want.objects) == sorted(got.objects)
    if want.objects != got.objects:
        return False
    if want.kind == "at":
        (x0, y0), (x1, y1) = want.point[:2], got.point[:2]  # type: ignore[index]
        return ((x0 - x1) ** 2 + (y0 - y1) ** 2) ** 0.5 <= AT_TOL_M
    if want.kind == "moved":
        return all(abs(a - b) <= OFFSET_TOL_M for a, b in zip(want.offset, got.offset))  # type: ignore[arg-type]
    if want.kind == "turned":
        return abs(want.degrees - got.degrees) <= DEGREES_TOL  # type: ignore[operator]
    return True


def compare_effects(want: Sequence[Effect], got: Sequence[Effect]) -> tuple[bool, str]:
    """``want`` and ``got`` equal as multisets under :func:`effect_matches`; the reason lists what differs."""
    left = list(got)
    missing = []
    for w in want:
        k = next((k for k, g in enumerate(left) if effect_matches(w, g)), None)
        if k is None:
            missing.append(w)
        else:
            left.pop(k)
    if not missing and not left:
        return True, ""
    parts = []
    if missing:
        parts.append("missing " + "; ".join(e.describe() for e in missing))
    if left:
        parts.append("unexpected " + "; ".join(e.describe() for e in left))
    return False, ", ".join(parts)


def as_plan(plan: Plan | dict[str, Any] | str | None) -> Plan | None:
    """A typed plan from a :class:`Plan`, canonical JSON (``PlanOutcome.plan``) or its text."""
    if plan is None or isinstance(plan, Plan):
        return plan
    return Plan.model_validate_json(plan) if isinstance(plan, str) else Plan.model_validate(plan)


def score_effects(label: LabelledCommand, plan: Plan | dict[str, Any] | str | None, scene: Scene) -> tuple[bool, str]:
    """Whether ``plan`` intends in ``scene`` exactly the labelled effects (see the module docstring)."""
    typed = as_plan(plan)
    if typed is None:
        return False, "no plan"
    got = intended_effects(bind_pixels(typed, scene), scene)
    return compare_effects(labelled_effects(label), got)


def _span(label: LabelledCommand, i: int) -> str:
    lo, hi = label.targets[i].words
    return " ".join(w.word for w in label.words[lo:hi + 1])


def describe_targets(analysis: CommandAnalysis) -> str:
    """``[mango@2, plate@5, it@9=#0]``: each entry's word, index and (``=#k``) the entry it repeats."""
    return "[" + ", ".join(f"{t.word}@{t.index}" + (f"=#{t.same_as}" if t.same_as is not None else "") for t in analysis.targets) + "]"


__all__ = ["AT_TOL_M", "OFFSET_TOL_M", "DEGREES_TOL", "LabelTarget", "LabelEffect", "LabelledCommand", "LabelError",
           "load_set", "referred_of", "score_targets", "describe_targets", "labelled_effects", "effect_matches", "compare_effects",
           "as_plan", "score_effects"]
