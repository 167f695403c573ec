"""Target of the fusion front end: ``famhri fuse`` reading cases as JSON lines on stdin.

The input is the whole stdin. Every output line must be valid JSON, and a line
reporting an ``internal error`` (a bug ``fuse_line`` caught) counts as a traceback.
"""

from __future__ import annotations

import argparse
import io

from .. import corpus
from ..mixes import lines_inputs
from ..target import InternalError, Target, first_lines, register
from ..workspace import Workspace, strict_json, strict_text, text_of


def _feed(data: bytes, ws: Workspace) -> str:
    from famhri_rt.commands.fuse import run
    from famhri_rt.fusion import DEFAULT_METHOD

    args = argparse.Namespace(method=DEFAULT_METHOD, px_per_cm=None, select_px=None, select_cm=5.0)
    out = strict_text()
    code = run(args, stdin=io.BytesIO(data), stdout=out)
    for line in text_of(out).splitlines():
        row = strict_json(line)
        if "internal error" in str(row.get("error", "")):
            raise InternalError(row["error"])
    return "answer" if code == 0 else "error"


register(Target("fuse", "famhri fuse case lines on stdin (at most 100 lines an input)",
                first_lines(lines_inputs(["\n".join(corpus.FUSE_CASES)] + list(corpus.FUSE_CASES), corpus.FUSE_VOCABULARY,
                                         max_lines=100), 100), _feed,
                suffix=".jsonl", setup=lambda: __import__("famhri_rt.commands.fuse")))
