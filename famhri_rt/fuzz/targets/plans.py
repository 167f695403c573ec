"""Targets of the plan language: the parser and verifier, ``famhri-lint``, the scene reader.

- ``plan``: :func:`famhri_rt.dsl.analysis.analyse` on the text against the example
  scene, then all three renderings encoded as UTF-8 (what printing them does).
  It never raises: every input must be an answer.
- ``lint``: ``famhri-lint FILE [--scene S] --format F`` through its ``main``; any
  exit status 0, 1 or 2 is an answer.
- ``scene``: :func:`famhri_rt.dsl.scene_io.load_scene_text`; a
  :class:`~famhri_rt.dsl.scene_io.SceneError` is a clear error.
"""

from __future__ import annotations

import functools
import random

from .. import corpus
from ..mixes import json_inputs
from ..target import Target, mixture, register
from ..workspace import Workspace, captured, text_of


@functools.lru_cache(maxsize=1)
def _scene():  # type: ignore[no-untyped-def]
    from famhri_rt.dsl.scene_io import load_scene_text

    return load_scene_text(corpus.scene_text())


def _feed_plan(data: bytes, ws: Workspace) -> str:
    from famhri_rt.dsl.analysis import analyse
    from famhri_rt.dsl.render import to_json_lines, to_sarif, to_text

    result = analyse(data.decode("utf-8", "replace"), _scene())
    for text in (to_text(result.diagnostics, "plan.json"), to_json_lines(result.diagnostics, "plan.json"),
                 to_sarif(result.diagnostics, "plan.json", "0")):
        text.encode("utf-8")
    return "answer"


def _feed_lint(data: bytes, ws: Workspace) -> str:
    from famhri_rt.dsl.lint import main

    rng = random.Random(data[:64])
    plan = ws.write("plan.json", data)
    argv = [str(plan), "--format", rng.choice(("text", "json", "sarif"))]
    if rng.random() < 0.7:
        argv += ["--scene", str(ws.write("scene.json", corpus.scene_text().encode()))]
    with captured() as (out, err):
        code = main(argv)
    text_of(out), text_of(err)
    if code not in (0, 1, 2):
        raise AssertionError(f"famhri-lint exited {code}")
    return "answer" if code in (0, 1) else "error"


def _feed_scene(data: bytes, ws: Workspace) -> str:
    from famhri_rt.dsl.scene_io import load_scene_text

    load_scene_text(data.decode("utf-8", "replace"), "scene.json")
    return "answer"


def _scene_errors() -> tuple[type[BaseException], ...]:
    from famhri_rt.dsl.scene_io import SceneError

    return (SceneError,)


def _warm() -> None:
    """Import the linter and read the scene before the first timed input."""
    import famhri_rt.dsl.lint  # noqa: F401

    _scene()


_PLANS = json_inputs(corpus.plans(), corpus.PLAN_VOCABULARY, prose=True)

register(Target("plan", "plan parser + verifier (dsl.analyse) and the three renderings", _PLANS, _feed_plan,
                suffix=".json", setup=_warm))
register(Target("lint", "famhri-lint on a plan file, with and without --scene", _PLANS, _feed_lint, suffix=".json", setup=_warm))
register(Target("scene", "scene JSON reader (famhri-lint --scene)",
                mixture((1.0, json_inputs((corpus.scene_text(),), corpus.SCENE_VOCABULARY))), _feed_scene,
                errors=_scene_errors(), suffix=".json"))
