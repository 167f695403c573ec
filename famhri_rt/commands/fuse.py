"""``famhri fuse``: choose the referred object for each case read from stdin (JSON lines).

Each input line is one word window's case (see :mod:`famhri_rt.fusion.case`):
``{"gaze": [[u, v], ...], "objects": [{"id", "box", "mask"?}, ...], "px_per_cm"?: s}``.
Each output line is the decision of :func:`famhri_rt.fusion.resolve`, always with
``line`` (1-based input line number), ``id`` (the chosen object or ``null``) and
``decision`` (``select``, ``widen``, ``ask_each``, ``give_up``), plus
``candidates`` (ids in order) for ``select`` and ``ask_each``. A line that cannot
be read gives ``{"line": n, "id": null, "decision": "error", "error": "...",
"where": "objects[0].box"}`` and the following lines are still processed; blank
lines are skipped. Exit status: 0 when every line was read, 1 when some line
was malformed, 2 for a usage error.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import IO, Any

from famhri_rt.dsl import json_limits
from famhri_rt.fusion import DEFAULT_METHOD, FusionParams, InputError, method_names, resolve
from famhri_rt.fusion.case import parse_case

__all__ = ["register", "run", "fuse_line"]


def register(subparsers: Any) -> None:
    """Add the ``fuse`` subcommand to the ``famhri`` parser."""
    p = subparsers.add_parser(
        "fuse",
        help="choose the referred object from gaze points and detections (JSON lines on stdin)",
        description=__doc__.split("\n\n")[0],
    )
    p.add_argument("--method", choices=method_names(), default=DEFAULT_METHOD,
                   help=f"trajectory filter (default {DEFAULT_METHOD})")
    p.add_argument("--px-per-cm", type=float, default=None,
                   help="image scale for cases without px_per_cm (default: 16, the paper's 80 px ~ 5 cm)")
    p.add_argument("--select-px", type=float, default=None,
                   help="rule C1 threshold in px, overriding the scaled 5 cm (the paper: 80 px)")
    p.add_argument("--select-cm", type=float, default=5.0, help="rule C1 threshold in cm (default 5)")
    p.set_defaults(func=run)


def fuse_line(text: str, line_no: int, method: str, params: FusionParams) -> dict[str, Any]:
    """Decision (or error) for one input line, as a JSON-ready dict. Never raises."""
    try:
        try:
            data = json_limits.loads(text)
        except json.JSONDecodeError as err:  # bad syntax, or nested deeper than json_limits.MAX_DEPTH
            raise InputError(f"invalid JSON: {err.msg} at column {err.colno}") from None
        case = parse_case(data)
        decision = resolve(case.gaze, case.candidates, method, params.with_scale(case.px_per_cm),
                           widened=case.widened, rejected=case.rejected)
        out: dict[str, Any] = {"line": line_no}
        if case.label is not None and isinstance(case.label, (str, int, float, bool)):
            out["case"] = case.label
        out.update(decision.to_dict())
        out["method"] = method
        json.dumps(out, allow_nan=False)  # what we print must be valid JSON
        return out
    except InputError as err:
        return {"line": line_no, "id": None, "decision": "error", "error": f"line {line_no}: {err}",
                "where": err.where}
    except Exception as err:  # a bug must not end the stream with a traceback
        return {"line": line_no, "id": None, "decision": "error",
                "error": f"line {line_no}: internal error: {type(err).__name__}: {err}", "where": ""}


def run(args: argparse.Namespace, stdin: IO[bytes] | None = None, stdout: IO[str] | None = None) -> int:
    """Process stdin line by line; returns the exit status."""
    src = stdin if stdin is not None else sys.stdin.buffer
    dst = stdout if stdout is not None else sys.stdout
    try:
        params = FusionParams(select_distance_cm=args.select_cm, select_distance_px=args.select_px)
        params = params.with_scale(args.px_per_cm)
    except ValueError as err:
        print(f"famhri fuse: {err}", file=sys.stderr)
        return 2
    failed = False
    for line_no, raw in enumerate(src, start=1):
        try:
            text = raw.decode("utf-8") if isinstance(raw, bytes) else raw
        except UnicodeDecodeError as err:
            out: dict[str, Any] = {"line": line_no, "id": None, "decision": "error",
                                   "error": f"line {line_no}: not UTF-8 text ({err.reason})", "where": ""}
        else:
            if not text.strip():
                continue
            out = fuse_line(text, line_no, args.method, params)
        failed |= out["decision"] == "error"
        dst.write(json.dumps(out) + "\n")
        dst.flush()
    return 1 if failed else 0
