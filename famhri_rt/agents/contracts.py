"""Typed contracts of the two language agents (SPEC.md steps 2 and 8).

The command agent reads the command as words with timestamps (seconds, as
:class:`famhri_rt.gaze.words.Word` gives them) and returns a
:class:`CommandAnalysis`: one :class:`TargetMention` per mention of a physical
target the robot must touch, in order of first mention. A mention's word
``[start, end]`` is the gaze window dt of the front end.

The planning agent reads a :class:`PlanRequest` (the command text, the
analysis, what each target is in the robot view, the scene) and returns a
:class:`PlanOutcome`: a verified plan in canonical JSON, or the typed failure
"no executable plan" with the last diagnostics.

Every model here is plain JSON on the wire (``model_dump(mode="json")``); the
DSL stays free of them.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, model_validator

from famhri_rt.dsl.primitives import Plan
from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.targets import ObjectId, TableTarget
from famhri_rt.gaze.words import Word

#: Categories a mention can have besides the scene's own: any detection (a bare
#: pronoun or "one"), or a place on the table.
STUFF = "stuff"
TABLE = "table"

#: The categories of the simulated scenes (S1-S4), used when a request names none.
DEFAULT_CATEGORIES: tuple[str, ...] = ("cup", "fruit", "plate", "pawn")

Kind = Literal["object", "position"]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class SpokenWord(_Model):
    """A word with its time span (s), the wire form of :class:`~famhri_rt.gaze.words.Word`."""

    word: str
    start: float
    end: float

    @classmethod
    def of(cls, w: Word) -> SpokenWord:
        """From a reader's :class:`Word`."""
        return cls(word=w.text, start=w.start_s, end=w.end_s)

    def to_word(self) -> Word:
        """As a reader's :class:`Word` (cleaned text)."""
        from famhri_rt.gaze.words import clean_word

        return Word(text=clean_word(self.word), start_s=self.start, end_s=self.end, raw=self.word)


class TargetMention(_Model):
    """One mention of a physical target: the gaze word, what it is, and whether it repeats an earlier one."""

    word: str
    index: int = Field(ge=0, description="0-based position of the word in the command")
    start: float = Field(description="start of the word (s): the gaze window opens")
    end: float = Field(description="end of the word (s): the gaze window closes")
    noun: str | None = Field(description="the noun as spoken, or null for a bare pronoun")
    category: str = Field(min_length=1, description="a scene category, 'stuff' (any detection) or 'table'")
    kind: Kind
    same_as: int | None = Field(default=None, ge=0, description="index in targets of the earlier entry this repeats")


class CommandAnalysis(_Model):
    """The command agent's answer: the targets in order of first mention."""

    targets: list[TargetMention] = Field(default_factory=list)

    @model_validator(mode="after")
    def _same_as_points_back(self) -> CommandAnalysis:
        for i, t in enumerate(self.targets):
            if t.same_as is not None and (t.same_as >= i or self.targets[t.same_as].same_as is not None):
                raise ValueError(f"targets[{i}].same_as = {t.same_as} must name an earlier entry that is not itself a repeat")
        return self

    def distinct(self) -> list[int]:
        """Indices of the entries without ``same_as``: one per referred object, in order."""
        return [i for i, t in enumerate(self.targets) if t.same_as is None]

    def root(self, i: int) -> int:
        """The entry that entry ``i`` repeats (itself when it repeats none)."""
        s = self.targets[i].same_as
        return i if s is None else s


class CommandRequest(_Model):
    """Command agent input: the words with timestamps and, optionally, the scene's categories."""

    words: list[SpokenWord]
    categories: tuple[str, ...] | None = None

    @property
    def text(self) -> str:
        """The command as one line of text."""
        return " ".join(w.word.strip() for w in self.words)

    def scene_categories(self) -> tuple[str, ...]:
        """The categories to ground nouns into (the simulation's when none were given)."""
        return tuple(self.categories) if self.categories else DEFAULT_CATEGORIES


#: What a target is in the robot view: an object id or a table point (m, base frame).
Referred = Annotated[Union[ObjectId, TableTarget], Field(union_mode="left_to_right")]


class PlanRequest(_Model):
    """Planning agent input: the command, the analysis, the referred objects, the scene."""

    model_config = ConfigDict(extra="forbid", frozen=True, arbitrary_types_allowed=True)
    text: str
    analysis: CommandAnalysis
    referred: list[Referred]
    scene: Scene

    @model_validator(mode="after")
    def _one_referred_per_target(self) -> PlanRequest:
        n = len(self.analysis.distinct())
        if len(self.referred) != n:
            raise ValueError(f"referred has {len(self.referred)} items; the analysis has {n} targets without same_as")
        return self

    def referred_of(self, i: int) -> Referred:
        """What target entry ``i`` (any entry, repeats included) is in the robot view."""
        root = self.analysis.root(i)
        return self.referred[self.analysis.distinct().index(root)]


class CallRecord(_Model):
    """One call to a backend: who, how long (ms), tokens, transport retries, and what went wrong."""

    backend: str
    agent: Literal["command", "plan"]
    latency_ms: float
    prompt_tokens: int | None = None
    completion_tokens: int | None = None
    retries: int = 0
    error: str | None = None


class CommandOutcome(_Model):
    """The command agent's result: the analysis, or why there is none, and the calls made."""

    analysis: CommandAnalysis | None
    attempts: int
    error: str | None = None
    calls: list[CallRecord] = Field(default_factory=list)
    latency_ms: float = 0.0

    @property
    def ok(self) -> bool:
        """True when an analysis was read."""
        return self.analysis is not None


class PlanOutcome(_Model):
    """The planning agent's result: a verified canonical plan, or "no executable plan" with the last diagnostics."""

    plan: dict[str, Any] | None
    verified: bool
    attempts: int
    diagnostics: list[dict[str, Any]] = Field(default_factory=list)
    failure: str | None = None
    calls: list[CallRecord] = Field(default_factory=list)
    latency_ms: float = 0.0
    kinematic_ms: float = 0.0
    typed: Plan | None = Field(default=None, exclude=True, description="the parsed plan, for the executor")

    def to_json(self) -> dict[str, Any]:
        """What ``famhri plan`` prints for one line."""
        out = {"plan": self.plan, "verified": self.verified, "attempts": self.attempts, "diagnostics": self.diagnostics,
               "latency_ms": round(self.latency_ms, 3)}
        if self.failure:
            out["failure"] = self.failure
        return out
