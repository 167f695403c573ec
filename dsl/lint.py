"""``famhri-lint``: the static verifier as a standalone linter.

``famhri-lint PLAN [--scene SCENE] [--format text|json|sarif] [--margin M]``,
PLAN a path or ``-`` (stdin); ``famhri-lint --schema`` prints the plan's JSON
Schema. Exit status: 0 when there is no error (warnings allowed), 1 when there
is an error (an unreadable plan is one), 2 for usage or I/O errors (a scene
that cannot be read or validated included).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from importlib.metadata import PackageNotFoundError, version

from .analysis import analyse
from .render import to_json_lines, to_sarif, to_text
from .scene_io import SceneError, load_scene
from .schema import plan_schema
from .verify import VerifyConfig

EXIT_OK, EXIT_ERRORS, EXIT_USAGE = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # usage errors exit 2 with a message, as argparse does
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _version() -> str:
    try:
        return version("famhri-rt")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree
        return "0"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The linter's options (shared by ``famhri-lint`` and ``famhri lint``)."""
    p.add_argument("plan", nargs="?", help="plan file, or - for standard input")
    p.add_argument("--scene", help="scene JSON to check against (without it only scene-free checks run)")
    p.add_argument("--format", choices=("text", "json", "sarif"), default="text", help="output format (default text)")
    p.add_argument("--margin", type=float, default=VerifyConfig().margin, help="clearance margin in metres (default 0.05)")
    p.add_argument("--schema", action="store_true", help="print the plan JSON Schema and exit")


def run(args: argparse.Namespace) -> int:
    """Lint as ``args`` say; print findings on stdout, problems on stderr; return the exit status."""
    if args.schema:
        print(json.dumps(plan_schema(), indent=2))
        return EXIT_OK
    if args.plan is None:
        print("famhri-lint: error: PLAN is required (a path or -)", file=sys.stderr)
        return EXIT_USAGE
    if not math.isfinite(args.margin) or args.margin < 0:
        print(f"famhri-lint: error: --margin must be a non-negative number of metres, got {args.margin}", file=sys.stderr)
        return EXIT_USAGE
    name = "<stdin>" if args.plan == "-" else args.plan
    try:
        if args.plan == "-":
            text = sys.stdin.read()
        else:
            with open(args.plan, encoding="utf-8-sig") as f:  # a byte-order mark is not part of the plan
                text = f.read()
    except (OSError, UnicodeDecodeError) as exc:
        print(f"famhri-lint: error: cannot read plan {name}: {exc}", file=sys.stderr)
        return EXIT_USAGE
    scene = None
    if args.scene:
        try:
            scene = load_scene(args.scene)
        except SceneError as exc:
            print(f"famhri-lint: error: invalid scene:\n{exc}", file=sys.stderr)
            return EXIT_USAGE
    else:
        print("famhri-lint: note: no --scene given; only scene-free checks ran (gripper automaton, shapes and ranges)", file=sys.stderr)
    result = analyse(text, scene, config=VerifyConfig(margin=args.margin))
    if args.format == "text":
        out = to_text(result.diagnostics, name)
    elif args.format == "json":
        out = to_json_lines(result.diagnostics, name)
    else:
        out = to_sarif(result.diagnostics, name, _version())
    if out:
        print(out)
    return EXIT_OK if result.ok else EXIT_ERRORS


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``famhri-lint``."""
    p = _Parser(prog="famhri-lint", description="Statically verify a famhri-rt plan (JSON) against a scene.")
    add_arguments(p)
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a usage error (2): an exit status, not an exception
        return exc.code if isinstance(exc.code, int) else EXIT_USAGE
    try:
        return run(args)
    except KeyboardInterrupt:  # pragma: no cover
        return EXIT_USAGE


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
