"""``famhri demo``: the main job on its embedded defaults.

For now (until the executor lands) it lints every example plan against the
example scene, printing each file's findings and a summary; it exits 0 when
the good plans pass and every ``bad_*`` plan is refused, as they should be.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.render import to_text
from famhri_rt.dsl.scene_io import SceneError, load_scene


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the ``demo`` subcommand."""
    p = sub.add_parser("demo", help="run the main job on the embedded defaults (lint the example plans)")
    p.add_argument("--examples", default="examples", help="examples folder (default: ./examples)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Lint ``examples/plans/*`` against ``examples/scene.json``; 0 when every verdict is as expected."""
    root = Path(args.examples)
    try:
        scene = load_scene(root / "scene.json")
    except SceneError as exc:
        print(f"famhri demo: {exc}")
        return 2
    plans = sorted(p for p in (root / "plans").glob("*") if p.suffix in (".json", ".txt"))
    if not plans:
        print(f"famhri demo: no plans under {root / 'plans'}")
        return 2
    unexpected = 0
    for path in plans:
        result = analyse(path.read_text(encoding="utf-8"), scene)
        expect_ok = not path.name.startswith("bad_")
        verdict = "accepted" if result.ok else "refused"
        mark = "ok" if result.ok == expect_ok else "UNEXPECTED"
        unexpected += result.ok != expect_ok
        print(f"{path.name}: {verdict} ({len(result.diagnostics)} findings) [{mark}]")
        if result.diagnostics:
            print("  " + to_text(result.diagnostics, str(path)).replace("\n", "\n  "))
    print(f"{len(plans)} plans linted, {unexpected} unexpected verdicts")
    return 0 if unexpected == 0 else 1
