"""Read a scene JSON file into a :class:`~.scene.Scene`, with errors that say where."""

from __future__ import annotations

import json
from pathlib import Path

from pydantic import ValidationError

from .json_limits import loads
from .jsonpos import Locator, join, line_column
from .scene import Scene


class SceneError(ValueError):
    """A scene file that cannot be read or validated; the message names file, line and column."""


def load_scene_text(text: str, name: str = "<scene>") -> Scene:
    """Parse and validate scene JSON text; raise :class:`SceneError` saying where it is wrong."""
    try:
        value = loads(text)
    except json.JSONDecodeError as exc:
        line, col = line_column(text, exc.pos)
        raise SceneError(f"{name}:{line}:{col}: invalid JSON: {exc.msg}") from None
    try:
        return Scene.model_validate(value)
    except ValidationError as exc:
        loc = Locator(text)
        lines = []
        for err in exc.errors()[:10]:
            pointer = join("", *err["loc"]) if err["loc"] else ""
            line, col = loc.locate(pointer)
            lines.append(f"{name}:{line}:{col}: [{pointer or '/'}] {err['msg']}")
        more = exc.error_count() - len(lines)
        if more > 0:
            lines.append(f"... and {more} more")
        raise SceneError("\n".join(lines)) from None


def load_scene(path: str | Path) -> Scene:
    """Read a scene file; :class:`SceneError` when it cannot be read or validated."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SceneError(f"{p}: cannot read scene: {exc}") from None
    return load_scene_text(text, str(p))
