"""Check the labelled command sets and print their statistics.

``python benchmarks/agents/validate_sets.py [FILE ...]`` (default: ``commands.jsonl``
and ``frozen.jsonl`` beside this script). Each line must load as a
:class:`~famhri_rt.agents.evaluation.LabelledCommand`, its ``words`` must be
:func:`~famhri_rt.agents.text_words.words_from_text` of its text (0.25 s words,
0.05 s gaps from 0.4 s), every object id must exist in its scenario/seed with
the labelled category (or ``stuff``), every table point must lie inside the
workspace and clear of every object's footprint, and no two lines may be the
same command in the same scene. ``frozen.jsonl`` must have exactly 20 lines.
Prints the count by style and by paper row; exit 1 on any problem.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections import Counter
from pathlib import Path

from famhri_rt.agents.evaluation import LabelError, LabelledCommand, load_set
from famhri_rt.agents.text_words import words_from_text
from famhri_rt.dsl.targets import TableTarget

HERE = Path(__file__).resolve().parent
DEFAULT_SETS = (HERE / "commands.jsonl", HERE / "frozen.jsonl")
FROZEN_LINES = 20


def problems_of(label: LabelledCommand, scene) -> list[str]:  # type: ignore[no-untyped-def]
    """What is wrong with one label in its scene (empty when nothing)."""
    out = []
    if [w.model_dump() for w in label.words] != [w.model_dump() for w in words_from_text(label.text)]:
        out.append("words are not words_from_text(text)")
    for i, t in enumerate(label.targets):
        if isinstance(t.object, str):
            o = scene.object(t.object)
            if o is None:
                out.append(f"targets[{i}]: no {t.object} in {label.scenario} seed {label.seed}")
            elif t.category not in ("stuff", o.category):
                out.append(f"targets[{i}]: category {t.category} but {t.object} is a {o.category}")
        elif isinstance(t.object, TableTarget):
            x, y = t.object.table
            if not scene.workspace.contains((x, y, scene.table_height)):
                out.append(f"targets[{i}]: table point ({x}, {y}) outside the workspace")
            for o in scene.objects:
                if math.hypot(x - o.position[0], y - o.position[1]) < o.size[0] / 2:
                    out.append(f"targets[{i}]: table point ({x}, {y}) lies on {o.id}")
    return out


def main(argv: list[str] | None = None) -> int:
    """Validate the sets; print statistics; 0 when every line is fine."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*", type=Path, default=list(DEFAULT_SETS))
    args = ap.parse_args(argv)
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.world import build_world

    scenes: dict[tuple[str, int], object] = {}
    bad = 0
    seen: set[tuple[str, str, int]] = set()
    total_style: Counter[str] = Counter()
    for path in args.files:
        try:
            labels = load_set(path)
        except LabelError as exc:
            print(exc, file=sys.stderr)
            bad += 1
            continue
        if path.name == "frozen.jsonl" and len(labels) != FROZEN_LINES:
            print(f"{path}: {len(labels)} lines, the frozen set has exactly {FROZEN_LINES}", file=sys.stderr)
            bad += 1
        for n, label in enumerate(labels, 1):
            key = (label.scenario, label.seed)
            if key not in scenes:
                scenes[key] = SimChannels(build_world(*key)).latest()
            found = problems_of(label, scenes[key])
            if (label.text.lower(), label.scenario, label.seed) in seen:
                found.append("duplicate of an earlier line")
            seen.add((label.text.lower(), label.scenario, label.seed))
            for p in found:
                print(f"{path}:{n}: {p}", file=sys.stderr)
            bad += bool(found)
        styles = Counter(label.style for label in labels)
        total_style.update(styles)
        rows = Counter((label.style, label.row or "-") for label in labels)
        print(f"{path.name}: {len(labels)} commands, rule {styles['rule']}, fuzzy {styles['fuzzy']}")
        for (style, row), k in sorted(rows.items()):
            print(f"  {style:5} {row:32} {k}")
    print(f"all: {sum(total_style.values())} commands, rule {total_style['rule']}, fuzzy {total_style['fuzzy']}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
