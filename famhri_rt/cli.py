"""``famhri``: the command-line entry point (the composition root).

Each subcommand lives in :mod:`famhri_rt.commands` as a module with
``register(subparsers)``, which adds its parser and sets ``func`` (a callable
``(args) -> int`` exit code).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

#: Subcommand modules, in the order ``famhri --help`` lists them.
COMMAND_MODULES: tuple[str, ...] = (
    "famhri_rt.commands.command",
    "famhri_rt.commands.plan",
    "famhri_rt.commands.demo",
    "famhri_rt.commands.lint",
    "famhri_rt.commands.fuse",
    "famhri_rt.commands.interact",
    "famhri_rt.commands.replay",
    "famhri_rt.commands.eval",
    "famhri_rt.commands.faults",
    "famhri_rt.commands.gaze",
    "famhri_rt.commands.run_plan",
    "famhri_rt.commands.scene",
    "famhri_rt.commands.serve",
    "famhri_rt.commands.client",
    "famhri_rt.commands.franka_sim",
)


def build_parser() -> argparse.ArgumentParser:
    """The ``famhri`` argument parser with every registered subcommand."""
    parser = argparse.ArgumentParser(prog="famhri", description="FAM-HRI runtime for the Franka Panda")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Parse ``argv`` and run the chosen subcommand; returns the exit code."""
    args = build_parser().parse_args(argv)
    return int(args.func(args))


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
