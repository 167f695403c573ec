"""Loose step shapes -> the canonical step dictionary, remembering where each came from.

Canonical: ``{"action": "pick", "target": "cup_1"}``. Also read:

- one-key objects as the paper's prompt asks: ``{"pick": [[u, v]]}``,
  ``{"Swap": [[[u1, v1]], [[u2, v2]]]}``, ``{"MoveXYZ": [[x, y, z]]}``,
  ``{"MoveZ": [[0.1]]}``, ``{"rotate": [[90]]}``, ``{"OpenGripper": []}``;
- a bare action name for the gripper actions (``"OpenGripper"``) and a list
  ``["pick", [[u, v]]]``;
- targets as ``"cup_1"``, ``[u, v]``, ``[[u, v]]``, ``{"pixel": [u, v]}``,
  ``{"table": [x, y]}``, ``{"id": "cup_1"}`` and the paper's
  ``["apple", [u, v]]`` (the name is a label; the pixel decides).

Each canonical field keeps the JSON Pointer of the value it was read from, so
later diagnostics point into the document as it was written.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .diagnostics import Diagnostic, diag
from .jsonpos import join
from .names import canonical_action, fold, paper_axis, suggest
from .primitives import ARGUMENTS

_TARGET_HINT = 'a target is an object id ("cup_1"), {"pixel": [u, v]} or {"table": [x, y]}'


@dataclass
class StepSource:
    """Where a step and each of its fields are in the written document."""

    pointer: str
    fields: dict[str, str] = field(default_factory=dict)
    verbatim: set[str] = field(default_factory=set)  # fields written in canonical form

    def of(self, name: str | None) -> str:
        """Pointer of field ``name``, else of the step."""
        return self.fields.get(name, self.pointer) if name else self.pointer


@dataclass
class Normalized:
    """A canonical step dictionary (``None`` when unreadable) and what was said about it."""

    data: dict[str, Any] | None
    source: StepSource
    diagnostics: list[Diagnostic] = field(default_factory=list)


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _unwrap(value: Any) -> Any:
    """Strip one-element list nesting: ``[[[u, v]]] -> [u, v]``, ``[["cup_1"]] -> "cup_1"``."""
    while isinstance(value, list) and len(value) == 1 and isinstance(value[0], (list, dict, str)):
        value = value[0]
    return value


def coerce_target(value: Any) -> Any:
    """A loose target in canonical form, or ``None`` when it cannot be read."""
    value = _unwrap(value)
    if isinstance(value, str):
        return value.strip() or None
    if isinstance(value, dict):
        keys = {fold(k): v for k, v in value.items()}
        for k in ("pixel", "table"):
            if k in keys:
                pair = _unwrap(keys[k])
                return {k: pair} if isinstance(pair, list) and len(pair) == 2 else {k: keys[k]}
        for k in ("id", "object", "objectid"):
            if k in keys and isinstance(keys[k], str):
                return keys[k]
        return None
    if isinstance(value, list):
        if len(value) == 2 and all(_is_number(x) for x in value):
            return {"pixel": value}
        if len(value) == 2 and isinstance(value[0], str) and isinstance(value[1], (list, dict)):
            return coerce_target(value[1])
    return None


def _numbers(value: Any, n: int) -> list[Any] | None:
    """``n`` numbers from ``x``, ``[x]``, ``[[x]]``, ``[x, y, z]``, ``[[x, y, z]]`` (NaN kept for the range checks)."""
    while isinstance(value, list) and len(value) == 1 and (n > 1 or not _is_number(value[0])):
        value = value[0]
    if n == 1 and isinstance(value, list) and len(value) == 1:
        value = value[0]
    if n == 1 and _is_number(value):
        return [value]
    if isinstance(value, list) and len(value) == n and all(_is_number(x) for x in value):
        return value
    return None


class _Reader:
    """Reads one step at ``pointer`` into canonical form."""

    def __init__(self, pointer: str) -> None:
        self.source = StepSource(pointer)
        self.diagnostics: list[Diagnostic] = []

    def error(self, code: str, message: str, pointer: str, hint: str | None = None) -> None:
        self.diagnostics.append(diag(code, message, pointer=pointer, hint=hint))

    def target(self, action: str, name: str, value: Any, pointer: str, verbatim: bool) -> Any:
        self.source.fields[name] = pointer
        if verbatim and (isinstance(value, str) or (isinstance(value, dict) and set(value) <= {"pixel", "table"})):
            self.source.verbatim.add(name)
            return value
        t = coerce_target(value)
        if t is None:
            self.error("FAM008", f"{action}: cannot read {name} {_short(value)}", pointer, _TARGET_HINT)
        return t

    def loose(self, written: str, action: str, args: Any, pointer: str) -> dict[str, Any] | None:
        """One-key (paper) form: ``{written: args}``."""
        out: dict[str, Any] = {"action": action}
        needs = ARGUMENTS[action]
        if action in ("open_gripper", "close_gripper"):
            if args not in (None, [], {}, [[]], ""):
                self.diagnostics.append(diag("FAM009", f"{written} takes no arguments; {_short(args)} ignored", pointer=pointer))
            return out
        if action == "swap":
            if isinstance(args, dict):  # {"Swap": {"a": ..., "b": ...}}
                keys = {fold(k): k for k in args}
                missing = [n for n in ("a", "b") if n not in keys]
                if missing:
                    self.error("FAM007", f"{written} needs {' and '.join(missing)}", pointer, _TARGET_HINT)
                    return None
                out["a"] = self.target(action, "a", args[keys["a"]], join(pointer, keys["a"]), False)
                out["b"] = self.target(action, "b", args[keys["b"]], join(pointer, keys["b"]), False)
                return out if out["a"] is not None and out["b"] is not None else None
            pair = args
            one_pixel = lambda p: isinstance(p, list) and len(p) == 2 and all(_is_number(x) for x in p)  # noqa: E731
            if isinstance(pair, list) and len(pair) == 1 and isinstance(pair[0], list) and len(pair[0]) == 2 and not one_pixel(pair[0]):
                pair = pair[0]  # [[t1, t2]]
                pointer = join(pointer, 0)
            if not isinstance(pair, list) or len(pair) != 2 or one_pixel(pair):
                self.error("FAM007" if pair in (None, [], "") else "FAM008", f"{written} needs two targets, got {_short(args)}", pointer, _TARGET_HINT)
                return None
            out["a"] = self.target(action, "a", pair[0], join(pointer, 0), False)
            out["b"] = self.target(action, "b", pair[1], join(pointer, 1), False)
            return out if out["a"] is not None and out["b"] is not None else None
        if action == "rotate":
            self.source.fields["degrees"] = pointer
            nums = _numbers(args, 1)
            if nums is None:
                self.error("FAM007" if args in (None, []) else "FAM008", f"{written} needs an angle in degrees, got {_short(args)}", pointer, 'e.g. {"rotate": [[90]]}')
                return None
            out["degrees"] = nums[0]
            return out
        if action == "move":
            self.source.fields["offset"] = pointer
            axis = paper_axis(written)
            if axis is not None:
                nums = _numbers(args, 1)
                if nums is None:
                    self.error("FAM008", f"{written} needs one distance in metres, got {_short(args)}", pointer)
                    return None
                out["offset"] = {axis: nums[0]}
                return out
            if fold(written) == "movexyz":
                if isinstance(args, dict):
                    offset = {c: args[k] for k, c in (("x", "up"), ("y", "right"), ("z", "forward")) if k in args}
                    out["offset"] = offset
                    return out
                nums = _numbers(args, 3)
                if nums is None:
                    self.error("FAM008", f"{written} needs [x, y, z] in metres (x up, y right, z forward), got {_short(args)}", pointer)
                    return None
                out["offset"] = {"up": nums[0], "right": nums[1], "forward": nums[2]}
                return out
            if isinstance(args, dict):
                out["offset"] = args
                self.source.verbatim.add("offset")
                return out
            self.error("FAM008", f"move needs an offset object {{\"up\", \"right\", \"forward\"}} in metres, got {_short(args)}", pointer, "or use MoveXYZ [[x, y, z]] (x up, y right, z forward)")
            return None
        (name,) = needs
        if args in (None, [], "", {}):
            self.error("FAM007", f"{written} needs a {name}", pointer, _TARGET_HINT)
            return None
        out[name] = self.target(action, name, args, pointer, False)
        return out if out[name] is not None else None

    def canonical(self, step: dict[str, Any]) -> dict[str, Any] | None:
        """``{"action": ..., args...}`` form, with keys in any case."""
        p = self.source.pointer
        keys = {fold(k): k for k in step}
        written = step[keys["action"]]
        if not isinstance(written, str):
            self.error("FAM005", f"action must be a string, got {_short(written)}", join(p, keys["action"]))
            return None
        action = canonical_action(written)
        if action is None:
            self._unknown(written, join(p, keys["action"]))
            return None
        args = {k: v for k, v in step.items() if k != keys["action"]}
        if fold(written) != fold(action):  # e.g. {"action": "MoveXYZ", "offset": [x, y, z]}
            (only,) = args.values() if len(args) == 1 else (None,)
            key = next(iter(args), None)
            return self.loose(written, action, only, join(p, key) if key else p)
        out: dict[str, Any] = {"action": action}
        wanted = {fold(n): n for n in ARGUMENTS[action]}
        for k, v in args.items():
            name = wanted.get(fold(k))
            if name is None:
                self.diagnostics.append(diag("FAM009", f"{action} has no field {k!r}; ignored", pointer=join(p, k), hint=f"{action} takes {', '.join(ARGUMENTS[action]) or 'no arguments'}"))
                continue
            if name in ("target", "a", "b"):
                out[name] = self.target(action, name, v, join(p, k), True)
                if out[name] is None:
                    return None
            else:
                self.source.fields[name] = join(p, k)
                self.source.verbatim.add(name)
                out[name] = v
        return out

    def _unknown(self, written: str, pointer: str) -> None:
        guess = suggest(written)
        self.error("FAM006", f"unknown action {written!r}", pointer, f"did you mean {guess}?" if guess else "actions: open_gripper, close_gripper, pick, put, pour, swap, move_to, move, rotate")


def _short(value: Any, limit: int = 40) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def normalize_step(step: Any, pointer: str) -> Normalized:
    """Read the step at ``pointer`` in any accepted shape (see the module docstring)."""
    r = _Reader(pointer)
    data: dict[str, Any] | None = None
    if isinstance(step, dict):
        folded = [fold(k) for k in step]
        if "action" in folded:
            data = r.canonical(step)
        elif len(step) == 1:
            (written, args), = step.items()
            action = canonical_action(written)
            if action is None:
                r._unknown(written, join(pointer, written))
            else:
                data = r.loose(written, action, args, join(pointer, written))
        elif not step:
            r.error("FAM005", "empty step object", pointer, 'write {"action": "...", ...}')
        else:
            acts = [k for k in step if canonical_action(k)]
            if len(acts) == 1 and all(k == acts[0] or fold(k) in ("comment", "note", "description") for k in step):
                data = r.loose(acts[0], canonical_action(acts[0]), step[acts[0]], join(pointer, acts[0]))  # type: ignore[arg-type]
            else:
                r.error("FAM005", f"a step needs exactly one action; got keys {', '.join(map(repr, step))}", pointer, 'write {"action": "...", ...} or {"Pick": [[u, v]]}')
    elif isinstance(step, str):
        action = canonical_action(step)
        if action is None:
            r._unknown(step, pointer)
        elif ARGUMENTS[action]:
            r.error("FAM007", f"{step} needs {', '.join(ARGUMENTS[action])}", pointer, _TARGET_HINT)
        else:
            data = {"action": action}
    elif isinstance(step, list) and step and isinstance(step[0], str) and canonical_action(step[0]):
        args = step[1:] if len(step) != 2 else step[1]
        data = r.loose(step[0], canonical_action(step[0]), args, join(pointer, 1) if len(step) > 1 else pointer)  # type: ignore[arg-type]
    else:
        r.error("FAM005", f"a step must be an object with an action, got {_short(step)}", pointer)
    if any(d.is_error for d in r.diagnostics):
        data = None
    return Normalized(data, r.source, r.diagnostics)
