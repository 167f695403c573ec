"""Text or JSON value -> typed :class:`~.primitives.Plan`, with diagnostics.

``parse(text)`` never raises on bad input: whatever it cannot read becomes a
diagnostic with a JSON Pointer into the document as written and a 1-based line
and column. A plan with any parse error is not returned (``plan is None``), so
nothing downstream runs on half a plan.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from pydantic import TypeAdapter, ValidationError

from .diagnostics import Diagnostic, diag, has_errors
from .extract import Payload, extract
from .jsonpos import Locator, join
from .names import fold
from .normalize import StepSource, normalize_step
from .primitives import STEP_MODELS, Plan

_ROOT_KEYS = ("steps", "plan", "actions")
_CUSTOM_CODES = {"fam305": "FAM305", "fam306": "FAM306", "fam307": "FAM307", "finite_number": "FAM307"}
_TARGET_FIELDS = ("target", "a", "b")
_STEP_ADAPTERS = {name: TypeAdapter(model) for name, model in STEP_MODELS.items()}


@dataclass
class ParseResult:
    """The typed plan (``None`` on any error), where its steps came from, and the findings."""

    plan: Plan | None
    sources: list[StepSource] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    locator: Locator | None = None
    readable_prefix: Plan | None = None  # the steps before the first unreadable one


    @property
    def ok(self) -> bool:
        """True when the plan was read without errors."""
        return self.plan is not None


def _root_steps(value: Any) -> tuple[list[Any], str, list[Diagnostic]] | Diagnostic:
    """The step list of the document and the pointer it lives at."""
    if isinstance(value, list):
        return value, "", []
    if isinstance(value, dict):
        keys = [k for k in value if fold(k) in _ROOT_KEYS]
        if len(keys) == 1 and isinstance(value[keys[0]], list):
            extra = [diag("FAM009", f"unknown top-level field {k!r}; ignored", pointer=join("", k)) for k in value if k != keys[0]]
            return value[keys[0]], join("", keys[0]), extra
        if len(keys) == 1:
            return diag("FAM004", f"{keys[0]!r} must be a list of steps", pointer=join("", keys[0]))
    return diag("FAM004", "the document is not a plan", hint='expected {"steps": [...]}, {"plan": [...]} or a list of steps')


def _validation_diagnostics(exc: ValidationError, action: str, step: int, src: StepSource) -> list[Diagnostic]:
    """Pydantic errors -> diagnostics, one per field, pointing where the field was written.

    Of the errors of one field the most specific wins: a range error (FAM305-FAM307,
    e.g. a NaN inside one branch of the target union) over a plain type error.
    """
    by_field: dict[str, list[Any]] = {}
    for err in exc.errors():
        by_field.setdefault(str(err["loc"][0]) if err["loc"] else "", []).append(err)
    out: list[Diagnostic] = []
    for name, errs in by_field.items():
        err = next((e for e in errs if e["type"] in _CUSTOM_CODES or _too_large(e.get("input"))), errs[0])
        loc = list(err["loc"])
        pointer = src.of(name or None)
        if name in src.verbatim and name not in _TARGET_FIELDS:
            pointer = join(pointer, *loc[1:])
        code = _CUSTOM_CODES.get(err["type"], "FAM007" if err["type"] == "missing" else "FAM008")
        if _too_large(err.get("input")):
            code, msg, hint = "FAM307", f"{action}: {_short_number(err['input'])} is too large to be a finite number", None
        elif code == "FAM007":
            msg, hint = f"{action} needs {name}", None
        elif name in _TARGET_FIELDS and code == "FAM307":  # loc: (field, union branch, "pixel" | "table", index)
            kind = f" {loc[2]}" if len(loc) > 3 else ""
            msg, hint = f"{action}: {name}{kind} has a number that is not finite", None
        elif name in _TARGET_FIELDS:
            msg, hint = f"{action}: {name} is not a valid target", 'an object id ("cup_1"), {"pixel": [u, v]} or {"table": [x, y]}'
        else:
            msg, hint = f"{action}: {err['msg']}", None
        out.append(diag(code, msg, pointer=pointer, step=step, hint=hint))
    return out


def _too_large(x: Any) -> bool:
    """An integer beyond the float range (JSON allows any number of digits)."""
    if not isinstance(x, int) or isinstance(x, bool):
        return False
    try:
        float(x)
    except OverflowError:
        return True
    return False


def _short_number(x: int) -> str:
    digits = str(abs(x))
    return ("-" if x < 0 else "") + f"{digits[0]}.{digits[1:3]}e+{len(digits) - 1}"


def parse_value(value: Any, locator: Locator | None = None) -> ParseResult:
    """Parse an already-decoded JSON value (e.g. an LLM's structured output)."""
    root = _root_steps(value)
    if isinstance(root, Diagnostic):
        return ParseResult(None, [], [root], locator)
    raw_steps, base, diagnostics = root
    steps: list[Any] = []
    prefix: int | None = None
    sources: list[StepSource] = []
    for i, raw in enumerate(raw_steps):
        norm = normalize_step(raw, join(base, i))
        sources.append(norm.source)
        diagnostics.extend(_with_step(d, i) for d in norm.diagnostics)
        if norm.data is not None:
            action = norm.data["action"]
            try:
                steps.append(_STEP_ADAPTERS[action].validate_python(norm.data))
                continue
            except ValidationError as exc:
                diagnostics.extend(_validation_diagnostics(exc, action, i, norm.source))
        if prefix is None:
            prefix = len(steps)
    if not raw_steps:
        diagnostics.append(diag("FAM010", "the plan has no steps", pointer=base))
    plan = None if has_errors(diagnostics) else Plan(steps=steps)
    readable = plan if plan is not None else (Plan(steps=steps[:prefix]) if prefix else None)
    return ParseResult(plan, sources, diagnostics, locator, readable)


def _with_step(d: Diagnostic, step: int) -> Diagnostic:
    return replace(d, step=step)


def parse(text: str) -> ParseResult:
    """Parse plan text (bare JSON, a code fence, or JSON inside prose)."""
    found = extract(text)
    if isinstance(found, Diagnostic):
        return ParseResult(None, [], [found], Locator(text, 0))
    assert isinstance(found, Payload)
    result = parse_value(found.value, Locator(text, found.start))
    result.diagnostics = locate(result.diagnostics, result.locator)  # line and column in ``text``
    return result


def locate(diagnostics: list[Diagnostic], locator: Locator | None) -> list[Diagnostic]:
    """Fill in line and column of every diagnostic that has none yet."""
    if locator is None:
        return diagnostics
    return [d if d.line is not None else d.at(*locator.locate(d.pointer)) for d in diagnostics]
